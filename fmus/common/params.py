"""Mapping between system-file data (the YAML dict format of ``uvmms_physics``) and flat
FMI parameters, both ways, so that every number of the system file is an FMI parameter
with its start value, and a bad value set by another tool is reported under its FMI name."""
from __future__ import annotations

import numpy as np

from uvmms_physics.system_file import SystemFileError, parse_system

from .variables import SYM3

_IDX3 = {"11": (0, 0), "12": (0, 1), "13": (0, 2), "22": (1, 1), "23": (1, 2), "33": (2, 2)}
FULL3 = tuple(f"{i}{j}" for i in range(1, 4) for j in range(1, 4))


def _mat(x) -> np.ndarray:
    a = np.asarray(x, dtype=float)
    return np.diag(a) if a.ndim == 1 else a


def body_params(prefix_sym: str, body: dict) -> list[tuple[str, str, str, float]]:
    """(name, unit, description, value) for every number of a body (vehicle or link)."""
    s = prefix_sym
    out = [(f"m_{s}", "kg", f"dry mass of body {s}", float(body["mass"]))]
    Ig = _mat(body["inertia"])
    out += [(f"I_g{s}_{ij}", "kg.m2", f"inertia about the CoG, body axes, element {ij}", Ig[_IDX3[ij]]) for ij in SYM3]
    rg = np.asarray(body["center_of_gravity"], float)
    out += [(f"r_g{s}_{i + 1}", "m", "CoG in the body frame", rg[i]) for i in range(3)]
    out.append((f"V_{s}", "m3", "displaced volume (buoyancy; added mass rho*V at the CoG)", float(body["volume"])))
    rb = np.asarray(body.get("center_of_buoyancy", body["center_of_gravity"]), float)
    out += [(f"r_b{s}_{i + 1}", "m", "CoB in the body frame", rb[i]) for i in range(3)]
    Ia = _mat(body.get("added_inertia", [0, 0, 0]))
    out += [(f"I_a{s}_{ij}", "kg.m2", f"added inertia (eq. 35a), element {ij}", Ia[_IDX3[ij]]) for ij in SYM3]
    d = _mat(body.get("linear_damping", [0, 0, 0]))
    out += [(f"d_{s}_{ij}", "kg/s", f"linear damping (eq. 36b), element {ij}", d[int(ij[0]) - 1, int(ij[1]) - 1])
            for ij in FULL3]
    D = _mat(body.get("angular_damping", [0, 0, 0]))
    out += [(f"D_{s}_{ij}", "kg.m2/s", f"angular damping (eq. 36a), element {ij}", D[int(ij[0]) - 1, int(ij[1]) - 1])
            for ij in FULL3]
    return out


def body_from_params(s: str, p: dict) -> tuple[dict, dict]:
    """Body dict from parameter values; and the map field-name -> FMI name for errors."""
    def sym(name):
        M = np.zeros((3, 3))
        for ij in SYM3:
            i, j = _IDX3[ij]
            M[i, j] = M[j, i] = p[f"{name}_{ij}"]
        return M.tolist()

    def full(name):
        return [[p[f"{name}_{i}{j}"] for j in range(1, 4)] for i in range(1, 4)]

    body = {
        "mass": p[f"m_{s}"], "inertia": sym(f"I_g{s}"),
        "center_of_gravity": [p[f"r_g{s}_{i}"] for i in (1, 2, 3)], "volume": p[f"V_{s}"],
        "center_of_buoyancy": [p[f"r_b{s}_{i}"] for i in (1, 2, 3)], "added_inertia": sym(f"I_a{s}"),
        "linear_damping": full(f"d_{s}"), "angular_damping": full(f"D_{s}"),
    }
    names = {"mass": f"m_{s}", "inertia": f"I_g{s}_*", "center_of_gravity": f"r_g{s}_*", "volume": f"V_{s}",
             "center_of_buoyancy": f"r_b{s}_*", "added_inertia": f"I_a{s}_*", "linear_damping": f"d_{s}_*",
             "angular_damping": f"D_{s}_*"}
    return body, names


def parse_with_fmi_names(system: dict, fieldmap: dict[str, str], source: str):
    """parse_system, with problems renamed from system-file fields to FMI parameter names."""
    try:
        return parse_system(system, source)
    except SystemFileError as exc:
        lines = []
        for fld, msg in exc.problems:
            base = fld.split("[")[0] if fld.count(".") > 2 else fld
            fmi = next((v for k, v in fieldmap.items() if fld == k or fld.startswith(k + "[") or base == k), None)
            lines.append(f"parameter {fmi} ({fld}): {msg}" if fmi else f"{fld}: {msg}")
        raise ValueError("; ".join(lines)) from None
