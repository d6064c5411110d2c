"""The bodies of a model in the order of the per-body arrays (vehicle, then every arm's
links), and a per-body value read from a uniform (3,) or a per-body (nb,3) one.

Its own module because both the dynamics (which takes per-body fluid inputs) and the flow
sampling (which evaluates the field at the bodies, through the dynamics' kinematics)
stand on it.
"""
from __future__ import annotations

import numpy as np

from .model import Model


def body_names(model: Model) -> list[str]:
    """Names of the bodies in row order: "vehicle", then "<arm>.link<l>" (l from 1)."""
    names = ["vehicle"]
    for k, arm in enumerate(model.arm_names):
        names += [f"{arm}.link{l}" for l in range(1, int(model.arm_hi[k] - model.arm_lo[k]) + 1)]
    return names


def per_body(model: Model, value, name: str) -> np.ndarray:
    """value (3,) (the same for every body) or (nb,3) (one row per body) -> a C-contiguous
    (nb,3) float array; ValueError naming ``name`` and the shapes expected otherwise."""
    a = np.asarray(value, dtype=float)
    nb = model.nb
    if a.shape == (3,):
        return np.ascontiguousarray(np.broadcast_to(a, (nb, 3)))
    if a.shape != (nb, 3):
        raise ValueError(f"{name}: expected shape (3,) (uniform) or ({nb}, 3) (one row per body: "
                         f"{', '.join(body_names(model))}), got {a.shape}")
    return np.ascontiguousarray(a)
