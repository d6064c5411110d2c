"""Imported once by the fork server that starts each run's process (see runner.py): the
modules a run needs, and the compiled kernels of the intermediate approach's units loaded
from numba's cache (the signatures do not depend on the system, so the repository's two
systems load all of them). A run's process is forked from there: about 4 s less per run
than a fresh interpreter (measured on scenario 6.5, docs/studies.md)."""
from pathlib import Path

import fmpy  # noqa: F401
import uvmms_cosim.scenario_run  # noqa: F401
import uvmms.summary  # noqa: F401
import uvmms_control  # noqa: F401
from uvmms_physics.system_file import load_system_file
from uvmms_physics.units import ArmUnit, VehicleUnit

_SYSTEMS = Path(__file__).resolve().parents[1] / "systems"


def _warm() -> None:
    for name in ("paper_uvmms.yaml", "bluerov2_heavy.yaml"):
        try:
            spec = load_system_file(_SYSTEMS / name)
        except (OSError, ValueError):  # an installed copy without the systems: runs load them themselves
            continue
        units = [VehicleUnit(spec)] + [ArmUnit(spec, k) for k in range(len(spec.arms))]
        for u in units:
            u.evaluate()
            u.step(1e-3)


_warm()
