"""Mapping between system-file data (the YAML dict format of ``uvmms_physics``) and flat
FMI parameters, both ways, so that every number of the system file is an FMI parameter
with its start value, and a bad value set by another tool is reported under its FMI name;
and the start values of a per-system copy of an FMU (``with_start_values``)."""
from __future__ import annotations

import dataclasses
import json
import os

import numpy as np

from uvmms_physics.system_file import SystemFileError, parse_system

from .variables import SYM3

_IDX3 = {"11": (0, 0), "12": (0, 1), "13": (0, 2), "22": (1, 1), "23": (1, 2), "33": (2, 2)}
FULL3 = tuple(f"{i}{j}" for i in range(1, 4) for j in range(1, 4))
# Fossen's DOF order (surge, sway, heave, roll, pitch, yaw) = [linear; angular]
SYM6_F = tuple(f"{i}{j}" for i in range(1, 7) for j in range(i, 7))  # 21 upper-triangle entries
FULL6_F = tuple(f"{i}{j}" for i in range(1, 7) for j in range(1, 7))
_DOF = ("surge", "sway", "heave", "roll", "pitch", "yaw")


def _mat(x) -> np.ndarray:
    a = np.asarray(x, dtype=float)
    return np.diag(a) if a.ndim == 1 else a


def _pair_unit(ij: str, base: str) -> str:
    """SI unit of element ij of a 6x6 Fossen matrix (DOF 1-3 linear, 4-6 angular) whose
    linear-linear block has unit ``base``: one 'm' more per angular index (rad is 1)."""
    n = sum(int(c) > 3 for c in ij)
    if n == 0:
        return base
    head, _, tail = base.partition("/")
    head = f"{head}.m" if n == 1 else f"{head}.m2"
    return f"{head}/{tail}" if tail else head


def _fossen_params(s: str, h: dict) -> list[tuple[str, str, str, float]]:
    """(name, unit, description, value) of a Fossen hydrodynamics block (about frame R)."""
    MA, DL = _mat(h["added_mass"]), _mat(h["linear_damping"])
    dq = np.asarray(h["quadratic_damping"], float)
    out = [(f"M_A{s}_{ij}", _pair_unit(ij, "kg"), f"added mass M_A about R, Fossen order, element {ij} "
            f"({_DOF[int(ij[0]) - 1]}, {_DOF[int(ij[1]) - 1]}; symmetric: upper triangle)",
            MA[int(ij[0]) - 1, int(ij[1]) - 1]) for ij in SYM6_F]
    out += [(f"D_l{s}_{ij}", _pair_unit(ij, "kg/s"), f"linear damping D_l about R, Fossen order, element {ij} "
             f"({_DOF[int(ij[0]) - 1]}, {_DOF[int(ij[1]) - 1]}); wrench -D_l nu_r", DL[int(ij[0]) - 1, int(ij[1]) - 1])
            for ij in FULL6_F]
    out += [(f"d_q{s}_{i + 1}", "kg/m" if i < 3 else "kg.m2",
             f"quadratic damping d_q about R, {_DOF[i]}: wrench component -d_q |nu_r| nu_r", dq[i]) for i in range(6)]
    rp = np.asarray(h.get("reference_point", [0, 0, 0]), float)
    rr = np.asarray(h.get("reference_rpy", [0, 0, 0]), float)
    out += [(f"r_R{s}_{i + 1}", "m", "origin of the hydrodynamic reference frame R in the body frame", rp[i])
            for i in range(3)]
    out += [(f"rpy_R{s}_{i + 1}", "rad", "roll, pitch, yaw of R's axes relative to the body axes", rr[i])
            for i in range(3)]
    return out


def _fossen_from_params(s: str, p: dict) -> dict:
    MA = np.zeros((6, 6))
    for ij in SYM6_F:
        i, j = int(ij[0]) - 1, int(ij[1]) - 1
        MA[i, j] = MA[j, i] = p[f"M_A{s}_{ij}"]
    return {"model": "fossen", "added_mass": MA.tolist(),
            "linear_damping": [[p[f"D_l{s}_{i}{j}"] for j in range(1, 7)] for i in range(1, 7)],
            "quadratic_damping": [p[f"d_q{s}_{i}"] for i in range(1, 7)],
            "reference_point": [p[f"r_R{s}_{i}"] for i in (1, 2, 3)],
            "reference_rpy": [p[f"rpy_R{s}_{i}"] for i in (1, 2, 3)]}


def _is_fossen(body: dict) -> bool:
    h = body.get("hydrodynamics")
    return isinstance(h, dict) and h.get("model", "fossen") == "fossen"


def body_params(prefix_sym: str, body: dict) -> list[tuple[str, str, str, float]]:
    """(name, unit, description, value) for every number of a body (vehicle or link)."""
    s = prefix_sym
    out = [(f"m_{s}", "kg", f"dry mass of body {s}", float(body["mass"]))]
    Ig = _mat(body["inertia"])
    out += [(f"I_g{s}_{ij}", "kg.m2", f"inertia about the CoG, body axes, element {ij}", Ig[_IDX3[ij]]) for ij in SYM3]
    rg = np.asarray(body["center_of_gravity"], float)
    out += [(f"r_g{s}_{i + 1}", "m", "CoG in the body frame", rg[i]) for i in range(3)]
    fossen = _is_fossen(body)
    out.append((f"V_{s}", "m3", "displaced volume (buoyancy rho*V at the CoB)" if fossen else
                "displaced volume (buoyancy; added mass rho*V at the CoG)", float(body["volume"])))
    rb = np.asarray(body.get("center_of_buoyancy", body["center_of_gravity"]), float)
    out += [(f"r_b{s}_{i + 1}", "m", "CoB in the body frame", rb[i]) for i in range(3)]
    if fossen:  # Fossen's model replaces the paper's added inertia and damping (they are absent)
        return out + _fossen_params(s, body["hydrodynamics"])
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
        "center_of_buoyancy": [p[f"r_b{s}_{i}"] for i in (1, 2, 3)],
    }
    names = {"mass": f"m_{s}", "inertia": f"I_g{s}_*", "center_of_gravity": f"r_g{s}_*", "volume": f"V_{s}",
             "center_of_buoyancy": f"r_b{s}_*"}
    if f"M_A{s}_11" in p:  # a Fossen body (structural: fixed when the FMU was built)
        body["hydrodynamics"] = _fossen_from_params(s, p)
        names.update({"hydrodynamics.added_mass": f"M_A{s}_*", "hydrodynamics.linear_damping": f"D_l{s}_*",
                      "hydrodynamics.quadratic_damping": f"d_q{s}_*", "hydrodynamics.reference_point": f"r_R{s}_*",
                      "hydrodynamics.reference_rpy": f"rpy_R{s}_*", "hydrodynamics": f"M_A{s}_* / D_l{s}_* / d_q{s}_*"})
    else:
        body.update({"added_inertia": sym(f"I_a{s}"), "linear_damping": full(f"d_{s}"),
                     "angular_damping": full(f"D_{s}")})
        names.update({"added_inertia": f"I_a{s}_*", "linear_damping": f"d_{s}_*", "angular_damping": f"D_{s}_*"})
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


# A per-system copy of an FMU (fmus/build.py standalone_fmu) differs from the FMU of its
# structure only in its modelDescription's start values and this file, which holds the same
# values for the slave: its class (one per structure and process) cannot carry them.
START_VALUES_FILE = "uvmms_start_values.json"


def with_start_values(table, resources):
    """``table`` with the start values of ``<resources>/START_VALUES_FILE`` (name -> value)
    in place of its own, if the FMU has that file (else ``table`` itself)."""
    path = os.path.join(resources, START_VALUES_FILE) if isinstance(resources, str) else None
    if path is None or not os.path.isfile(path):
        return table
    with open(path) as fh:
        values = json.load(fh)
    out = type(table)()
    out.groups = dict(table.groups)
    out.vars = [v if v.name not in values else
                dataclasses.replace(v, start=float(values[v.name]) if v.type == "Real" else int(values[v.name]))
                for v in table.vars]
    return out


def nested_numbers(obj: dict, skip: tuple = ()) -> list[tuple[str, str, float]]:
    """(FMI name, key, value) of every number of a flat data dict whose values are numbers,
    lists of numbers or lists of such lists (strings and the keys in ``skip`` are left
    out): ``velocity: [a, b, c]`` gives velocity_1 .. velocity_3, a list of rows
    ``velocity_<row>_<column>`` (1-based)."""
    out = []

    def walk(name, key, v):
        if isinstance(v, bool) or isinstance(v, str) or v is None:
            return
        if isinstance(v, (int, float)):
            out.append((name, key, float(v)))
        elif isinstance(v, (list, tuple)):
            for i, x in enumerate(v, 1):
                walk(f"{name}_{i}", key, x)

    for k, v in obj.items():
        if k not in skip:
            walk(k, k, v)
    return out


def with_nested_numbers(obj: dict, values: dict, skip: tuple = ()) -> dict:
    """``obj`` with each number that ``nested_numbers`` names replaced by ``values[name]``."""
    def walk(name, v):
        if isinstance(v, bool) or isinstance(v, str) or v is None:
            return v
        if isinstance(v, (int, float)):
            return values[name]
        if isinstance(v, (list, tuple)):
            return [walk(f"{name}_{i}", x) for i, x in enumerate(v, 1)]
        return v

    return {k: (v if k in skip else walk(k, v)) for k, v in obj.items()}
