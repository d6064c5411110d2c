"""Plausibility of the fields as the user wrote them, before anything is derived from them.

``plausibility.findings`` checks the parsed system, and some of its checks are on derived
quantities: a shape's length in millimetres shows up there only as a volume ("volume in
litres?") and an added mass ("units?"), two consequences of the one mistake. This pass
reads the raw mapping and checks the written fields themselves with the same rules and
thresholds: a shape's dimensions and centre as lengths, the written lengths and angles,
the written mass and volume. It runs whether or not the file parses, so ``load_system_file``
can list every problem of a file in one pass (a sign slip elsewhere no longer hides a unit
mistake). A value that is not a number here is skipped: the parser reports it.

``root_causes(written, derived)`` then drops a derived finding whose cause is already
reported on a written field of the same body (the shape's length, not the volume it gave).
"""
from __future__ import annotations

import math
from typing import Any

from .plausibility import (DENSITY_ERROR, RHO_WATER, Finding, _angle, _length)

_SHAPE_LENGTHS = ("radius", "length", "size", "center")


def _num(x: Any) -> float | None:
    from .expressions import eval_expr as _eval_expr
    if isinstance(x, bool):
        return None
    if isinstance(x, (int, float)):
        try:
            return float(x)
        except OverflowError:  # an integer beyond the float range: the parser reports it
            return None
    if isinstance(x, str):
        try:
            return _eval_expr(x)
        except (ValueError, SyntaxError, ZeroDivisionError, OverflowError, RecursionError, MemoryError):
            return None
    return None


def _vec(x: Any, n: int | None = None):
    if isinstance(x, (list, tuple)) and (n is None or len(x) == n):
        v = [_num(e) for e in x]
        if all(e is not None and math.isfinite(e) for e in v):
            return v
    return None


def _bodies(data: dict):
    veh = data.get("vehicle") if isinstance(data, dict) else None
    if isinstance(veh, dict) and isinstance(veh.get("body"), dict):
        yield "vehicle.body", veh["body"]
    mans = data.get("manipulators") if isinstance(data, dict) else None
    for k, arm in enumerate(mans if isinstance(mans, list) else []):
        if not isinstance(arm, dict):
            continue
        for j, jt in enumerate(arm.get("joints") if isinstance(arm.get("joints"), list) else []):
            if isinstance(jt, dict) and isinstance(jt.get("link"), dict):
                yield f"manipulators[{k}].joints[{j}].link", jt["link"]


def written_findings(data: Any) -> list[Finding]:
    """Errors (only) of the written fields of a raw system mapping (module docstring)."""
    if not isinstance(data, dict):
        return []
    veh = data.get("vehicle")
    m0 = _num(veh["body"].get("mass")) if isinstance(veh, dict) and isinstance(veh.get("body"), dict) else None
    if m0 is None or not m0 > 0 or not math.isfinite(m0):
        return []  # no vehicle size to measure lengths against (the parser says why)
    L = (m0 / RHO_WATER) ** (1.0 / 3.0)
    out: list[Finding] = []
    for path, b in _bodies(data):
        shape = b.get("shape")
        if isinstance(shape, dict):
            for key in _SHAPE_LENGTHS:
                v = _num(shape.get(key)) if key in ("radius", "length") else _vec(shape.get(key), 3)
                if v is not None:
                    out += _length(f"{path}.shape.{key}", v, L)
            rpy = _vec(shape.get("rpy"), 3)
            if rpy is not None:
                out += _angle(f"{path}.shape.rpy", rpy)
        for key in ("center_of_gravity", "center_of_buoyancy"):
            v = _vec(b.get(key), 3)
            if v is not None:
                out += _length(f"{path}.{key}", v, L)
        m, V = _num(b.get("mass")), _num(b.get("volume"))
        if m is not None and V is not None and m > 0 and V > 0:
            rho = m / V
            if rho < DENSITY_ERROR[0]:
                out.append(Finding(f"{path}.volume", f"density mass/volume = {rho:.3g} kg/m^3 is {RHO_WATER / rho:.0f} "
                                                     f"times less than water's: volume in litres? {V:g} L is "
                                                     f"{V * 1e-3:g} m^3", True))
            elif rho > DENSITY_ERROR[1]:
                out.append(Finding(f"{path}.mass", f"density mass/volume = {rho:.3g} kg/m^3 is {rho / RHO_WATER:.0f} "
                                                   f"times water's, denser than any metal: mass in grams? {m:g} g is "
                                                   f"{m * 1e-3:g} kg (or the volume is too small)", True))
    mans = data.get("manipulators")
    for k, arm in enumerate(mans if isinstance(mans, list) else []):
        if not isinstance(arm, dict):
            continue
        p = f"manipulators[{k}]"
        att = arm.get("attachment") if isinstance(arm.get("attachment"), dict) else {}
        if _vec(att.get("position"), 3) is not None:
            out += _length(f"{p}.attachment.position", _vec(att.get("position"), 3), L)
        if _vec(att.get("rpy"), 3) is not None:
            out += _angle(f"{p}.attachment.rpy", _vec(att.get("rpy"), 3))
        if _vec(arm.get("end_effector"), 3) is not None:
            out += _length(f"{p}.end_effector", _vec(arm.get("end_effector"), 3), L)
        for j, jt in enumerate(arm.get("joints") if isinstance(arm.get("joints"), list) else []):
            dh = jt.get("dh") if isinstance(jt, dict) and isinstance(jt.get("dh"), dict) else {}
            for key, check in (("a", _length), ("d", _length), ("alpha", _angle), ("theta", _angle)):
                v = _num(dh.get(key))
                if v is not None and math.isfinite(v):
                    out += check(f"{p}.joints[{j}].dh.{key}", v, L) if check is _length else check(
                        f"{p}.joints[{j}].dh.{key}", v)
    return [f for f in out if f.error]


# the derived checks a body's shape feeds: its volume (density) and its added mass
_DERIVED_FROM_SHAPE = (".volume", ".mass", ".hydrodynamics.added_mass", ".hydrodynamics.reference_point")


def root_causes(written: list[Finding], derived: list[Finding]) -> list[Finding]:
    """``written`` and the ``derived`` findings not already explained by them: a derived
    finding on a body whose shape has a written error is left out, and one on the same field
    as a written finding is kept once."""
    shaped = {f.field.split(".shape.")[0] for f in written if ".shape." in f.field}
    fields = {f.field for f in written}
    out = list(written)
    for f in derived:
        body = next((b for b in shaped if f.field.startswith(b) and f.field[len(b):] in _DERIVED_FROM_SHAPE), None)
        if body is None and f.field not in fields:
            out.append(f)
    return out
