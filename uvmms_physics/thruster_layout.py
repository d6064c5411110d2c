"""Thrusters given by position and direction (``vehicle.thrusters`` as a list), turned into
the columns of T(alpha), eq. (38).

A thruster at point r (in O_0, vehicle axes) whose thrust of 1 N acts along the direction
d puts the wrench [d; r x d] on the vehicle at O_0: that is column i of T, rows
Fx Fy Fz Mx My Mz (docs/system-file.md). Every datasheet and ROS description gives
thrusters this way; the column form stays for published allocation matrices.

    thrusters:
      - {name: front_right, position: [0.156, 0.111, 0.0], direction: [0.7071, -0.7071, 0], min_force: -40, max_force: 40}
      - ...

``direction`` must be of unit length to within ``DIRECTION_TOL`` and is used as given, not
rescaled: published directions are rounded (0.7071 for cos 45 deg), and rescaling would
move every column off the published matrix by that rounding.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

DIRECTION_TOL = 1e-3  # | |d| - 1 | allowed (four-digit rounding of a unit vector is within 1e-4)
KEYS_REQUIRED = ("position", "direction")
KEYS_OPTIONAL = ("name", "min_force", "max_force")


def thruster_column(position, direction) -> np.ndarray:
    """Column of T for one thruster: [d; r x d] (6,), force rows in 1, moment rows in m."""
    r = np.asarray(position, dtype=float)
    d = np.asarray(direction, dtype=float)
    return np.concatenate([d, np.cross(r, d)])


def thruster_positions(T: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """A (position, direction) per column of T: the direction is the force rows, the
    position the point of the thrust line nearest O_0, r = d x m / |d|^2 (then r x d = m
    whenever d . m = 0, which holds for every physical column). Used by the URDF export."""
    out = []
    for col in np.asarray(T, dtype=float).T:
        d, m = col[:3], col[3:]
        out.append((np.cross(d, m) / float(d @ d), d.copy()))
    return out


def read_thruster_list(rd, obj: list, path: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(T (6, n), min_force (n,), max_force (n,)) from a list of thruster mappings; problems
    go to ``rd`` (a system-file FieldReader) with their field, e.g. ``vehicle.thrusters[2].direction``."""
    cols, lo, hi, names = [], [], [], set()
    if len(obj) == 0:
        rd.bad(path, "expected at least one thruster (or leave thrusters out)")
    for i, entry in enumerate(obj):
        p = f"{path}[{i}]"
        m = rd.mapping(entry, p, KEYS_REQUIRED, KEYS_OPTIONAL)
        if m is None:
            cols.append(np.full(6, np.nan))
            lo.append(-math.inf)
            hi.append(math.inf)
            continue
        name = m.get("name")
        if name is not None:
            if not isinstance(name, str) or not name:
                rd.bad(f"{p}.name", f"expected a non-empty string, got {name!r}")
            elif name in names:
                rd.bad(f"{p}.name", f"duplicate thruster name {name!r}")
            names.add(name)
        r = rd.vector(m.get("position"), f"{p}.position", 3)
        d = rd.vector(m.get("direction"), f"{p}.direction", 3)
        if np.all(np.isfinite(d)):
            norm = float(np.linalg.norm(d))
            if abs(norm - 1.0) > DIRECTION_TOL:
                rd.bad(f"{p}.direction", f"expected a unit vector (the direction of 1 N of thrust), "
                                         f"got length {norm:.6g}; divide it by its length")
        cols.append(thruster_column(r, d))
        lo.append(rd.number(m.get("min_force"), f"{p}.min_force", default=-math.inf))
        hi.append(rd.number(m.get("max_force"), f"{p}.max_force", default=math.inf))
        if lo[-1] > hi[-1]:
            rd.bad(f"{p}.min_force", f"min_force {lo[-1]:g} N exceeds max_force {hi[-1]:g} N")
    T = np.array(cols, dtype=float).T.reshape(6, len(cols))
    return T, np.array(lo, dtype=float), np.array(hi, dtype=float)


def is_thruster_list(obj: Any) -> bool:
    return isinstance(obj, list)
