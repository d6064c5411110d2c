"""Inputs no physical state can have, refused with the input's name and the likely cause.

The usual cause of an impossible input is a host that never set it: an FMU input keeps its
start value until a host writes it, and some hosts start every connector at 0 and write the
connected values only after the first step (fmpy's ``fmpy.ssp.simulation.simulate_ssp``
does: docs/fmi-tools.md). A quaternion of zeros is then no attitude at all.
"""
from __future__ import annotations

import numpy as np

def bad_quaternion(group: str, Q, what: str, source: str) -> str:
    """The one-line reason an attitude input ``<group>_1..4`` was refused (the unit's own
    test decides; this says why): ``what`` it is, and ``source``, the output it should come from."""
    Q = np.asarray(Q, dtype=float)
    names = f"{group}_1..{group}_4"
    if np.all(Q == 0.0):
        return (f"input {names} ({what}) is (0, 0, 0, 0), not a unit quaternion: the host never set it (an FMU "
                f"input keeps its start value until written, and some hosts start every connector at 0, e.g. "
                f"fmpy's simulate_ssp); connect it to {source} and set it before the first doStep")
    if not np.all(np.isfinite(Q)):
        return f"input {names} ({what}) is not finite: {Q.tolist()}; it should come from {source}"
    return (f"input {names} ({what}) has norm {float(np.linalg.norm(Q)):.6g}, not a unit quaternion: {Q.tolist()}; "
            f"it should come from {source}")
