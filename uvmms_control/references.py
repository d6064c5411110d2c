"""Reference signals r(t) with their analytic rates dr/dt (paper Section 6, eqs. 41-44).

Every reference is a small frozen object with

* ``value(t) -> float`` and ``rate(t) -> float`` (t in s; SI units of the signal),
* ``breakpoints() -> tuple[float, ...]``: the times where the formula switches (window
  edges); a sampled controller must sample exactly there (see ``scenario.py``),
* ``to_dict() -> dict``: the scenario-file form it was made from (round trip).

The derivative terms of the controllers use ``rate`` (the reference's analytic
derivative), never a numerically differentiated signal (paper notes, Control).

Windows follow the paper's "si ... ow" ("if ... otherwise"): a windowed signal takes its
formula for ``start < t <= end`` and ``offset`` otherwise. Its rate is the formula's
derivative on the same half-open interval and 0 outside. The paper's windows start and
end at zeros of the sine, so the values are continuous; the rates jump at the edges.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Protocol

__all__ = ["Reference", "Constant", "Sine", "Cosine", "Ramp", "WrappedRamp", "ReferenceSpecError",
           "make_reference", "wrap_angle", "angle_error", "REFERENCE_TYPES"]

_TWO_PI = 2.0 * math.pi


def wrap_angle(a: float) -> float:
    """Angle wrapped to (-pi, pi] (rad)."""
    w = math.fmod(a + math.pi, _TWO_PI)
    if w <= 0.0:
        w += _TWO_PI
    return w - math.pi


def angle_error(ref: float, actual: float) -> float:
    """Shortest signed difference ``ref - actual`` wrapped to (-pi, pi] (rad).

    Replaces the paper's MOD block (Figure 10), whose map to [0, 2 pi] jumps at 0 / 2 pi.
    """
    return wrap_angle(ref - actual)


class Reference(Protocol):
    def value(self, t: float) -> float: ...

    def rate(self, t: float) -> float: ...

    def breakpoints(self) -> tuple[float, ...]: ...

    def to_dict(self) -> dict: ...


def _in_window(t: float, start: float, end: float) -> bool:
    return start < t <= end


def _edges(start: float, end: float) -> tuple[float, ...]:
    return tuple(x for x in (start, end) if math.isfinite(x))


@dataclass(frozen=True)
class Constant:
    """r(t) = value."""

    level: float = 0.0

    def value(self, t: float) -> float:
        return self.level

    def rate(self, t: float) -> float:
        return 0.0

    def breakpoints(self) -> tuple[float, ...]:
        return ()

    def to_dict(self) -> dict:
        return {"type": "constant", "value": self.level}


@dataclass(frozen=True)
class _Harmonic:
    """offset + amplitude f(2 pi t / period + phase) for start < t <= end, else offset."""

    amplitude: float
    period: float
    phase: float = 0.0
    offset: float = 0.0
    start: float = -math.inf
    end: float = math.inf
    KIND = ""

    @staticmethod
    def _f(x: float) -> float:
        raise NotImplementedError

    @staticmethod
    def _df(x: float) -> float:
        raise NotImplementedError

    def value(self, t: float) -> float:
        if not _in_window(t, self.start, self.end):
            return self.offset
        return self.offset + self.amplitude * self._f(_TWO_PI * t / self.period + self.phase)

    def rate(self, t: float) -> float:
        if not _in_window(t, self.start, self.end):
            return 0.0
        w = _TWO_PI / self.period
        return self.amplitude * w * self._df(w * t + self.phase)

    def breakpoints(self) -> tuple[float, ...]:
        return _edges(self.start, self.end)

    def to_dict(self) -> dict:
        return _window_dict({"type": self.KIND, "amplitude": self.amplitude, "period": self.period,
                             "phase": self.phase, "offset": self.offset}, self.start, self.end)


@dataclass(frozen=True)
class Sine(_Harmonic):
    """r(t) = offset + amplitude sin(2 pi t / period + phase) for start < t <= end, else offset."""

    KIND = "sine"
    _f = staticmethod(math.sin)
    _df = staticmethod(math.cos)


@dataclass(frozen=True)
class Cosine(_Harmonic):
    """r(t) = offset + amplitude cos(2 pi t / period + phase) for start < t <= end, else offset."""

    KIND = "cosine"
    _f = staticmethod(math.cos)

    @staticmethod
    def _df(x: float) -> float:
        return -math.sin(x)


@dataclass(frozen=True)
class Ramp:
    """r(t) = offset + slope (t - t0), held at its end values outside start <= t <= end.

    Eq. (43)'s z_d = h / (t2 - t1) (t - t1) is ``Ramp(slope=h/(t2-t1), t0=t1)``; with
    ``start=t1, end=t2`` it stays at 0 before t1 and at h after t2 (rate 0 there). The
    default window is unbounded (a plain ramp).
    """

    slope: float
    t0: float = 0.0
    offset: float = 0.0
    start: float = -math.inf
    end: float = math.inf

    def value(self, t: float) -> float:
        tc = min(max(t, self.start), self.end)
        return self.offset + self.slope * (tc - self.t0)

    def rate(self, t: float) -> float:
        return self.slope if self.start < t <= self.end else 0.0

    def breakpoints(self) -> tuple[float, ...]:
        return _edges(self.start, self.end)

    def to_dict(self) -> dict:
        return _window_dict({"type": "ramp", "slope": self.slope, "t0": self.t0, "offset": self.offset},
                            self.start, self.end)


@dataclass(frozen=True)
class WrappedRamp:
    """An angle r(t) = wrap(offset + slope (t - t0)) in (-pi, pi]; rate = slope.

    Eq. (43)'s heading psi_d = wrap(3 pi/2 - 2 pi t / 10) (paper notes: the printed
    absolute value is a garbled modulo) is ``WrappedRamp(offset=3*pi/2, slope=-2*pi/10)``.
    The jumps of 2 pi are harmless because the controller uses ``angle_error``.
    """

    slope: float
    offset: float = 0.0
    t0: float = 0.0

    def value(self, t: float) -> float:
        return wrap_angle(self.offset + self.slope * (t - self.t0))

    def rate(self, t: float) -> float:
        return self.slope

    def breakpoints(self) -> tuple[float, ...]:
        return ()

    def to_dict(self) -> dict:
        return {"type": "wrapped_ramp", "slope": self.slope, "offset": self.offset, "t0": self.t0}


def _window_dict(d: dict, start: float, end: float) -> dict:
    if math.isfinite(start):
        d["start"] = start
    if math.isfinite(end):
        d["end"] = end
    return d


# --------------------------------------------------------------------------- factory
class ReferenceSpecError(ValueError):
    """A reference description is malformed. ``problems`` lists ``(field, message)`` pairs;
    ``str()`` has one line ``field: message`` per problem."""

    def __init__(self, problems: list[tuple[str, str]]):
        self.problems = problems
        super().__init__("\n".join(f"{f}: {m}" for f, m in problems))


# type -> (class, required keys, optional keys with defaults)
REFERENCE_TYPES: dict[str, tuple[type, tuple[str, ...], dict[str, float]]] = {
    "constant": (Constant, ("value",), {}),
    "sine": (Sine, ("amplitude", "period"),
             {"phase": 0.0, "offset": 0.0, "start": -math.inf, "end": math.inf}),
    "cosine": (Cosine, ("amplitude", "period"),
               {"phase": 0.0, "offset": 0.0, "start": -math.inf, "end": math.inf}),
    "ramp": (Ramp, ("slope",), {"t0": 0.0, "offset": 0.0, "start": -math.inf, "end": math.inf}),
    "wrapped_ramp": (WrappedRamp, ("slope",), {"offset": 0.0, "t0": 0.0}),
}


def _number(obj: Any) -> float | None:
    """A finite float from a YAML number or a small expression such as '3*pi/2'."""
    from uvmms_physics.system_file import _eval_expr  # same number grammar as system files

    if isinstance(obj, bool):
        return None
    if isinstance(obj, (int, float)):
        val = float(obj)
    elif isinstance(obj, str):
        try:
            val = _eval_expr(obj)
        except (ValueError, SyntaxError, ZeroDivisionError, OverflowError, RecursionError, MemoryError):
            return None
    else:
        return None
    return val if math.isfinite(val) else None


def make_reference(spec: Any, where: str = "reference") -> Reference:
    """Build a reference from its scenario-file form.

    ``spec`` is a number (or expression string such as ``"pi/4"``): a constant; or a
    mapping ``{type: sine|cosine|ramp|wrapped_ramp|constant, ...}`` with the keys of
    ``REFERENCE_TYPES`` (numbers or expressions). ``where`` is the field path used in
    error messages. Raises :class:`ReferenceSpecError` listing every problem.
    """
    if not isinstance(spec, dict):
        v = _number(spec)
        if v is None:
            raise ReferenceSpecError([(where, "expected a number, an expression like 'pi/4', or a mapping with "
                                              f"'type' (one of {sorted(REFERENCE_TYPES)}), got {spec!r}")])
        return Constant(v)
    problems: list[tuple[str, str]] = []
    kind = spec.get("type")
    if kind not in REFERENCE_TYPES:
        what = "missing required key 'type'" if kind is None else f"unknown reference type {kind!r}"
        raise ReferenceSpecError([(f"{where}.type", f"{what}; expected one of {sorted(REFERENCE_TYPES)}")])
    cls, required, optional = REFERENCE_TYPES[kind]
    allowed = {"type", *required, *optional}
    for key in spec:
        if key not in allowed:
            problems.append((f"{where}.{key}", f"unknown key for a {kind!r} reference; expected one of {sorted(allowed)}"))
    vals: dict[str, float] = {}
    for key in required:
        if key not in spec:
            problems.append((f"{where}.{key}", f"missing required key for a {kind!r} reference"))
    for key in (*required, *optional):
        if key not in spec:
            continue
        v = _number(spec[key])
        if v is None:
            problems.append((f"{where}.{key}", f"expected a finite number (or an expression like 'pi/4'), got {spec[key]!r}"))
        else:
            vals[key] = v
    if not problems:
        if "period" in vals and vals["period"] <= 0:
            problems.append((f"{where}.period", f"expected a positive period (s), got {vals['period']!r}"))
        s, e = vals.get("start", -math.inf), vals.get("end", math.inf)
        if s >= e:
            problems.append((f"{where}.end", f"window end ({e}) must be after its start ({s})"))
    if problems:
        raise ReferenceSpecError(problems)
    kwargs = {("level" if k == "value" else k): v for k, v in vals.items()}
    return cls(**kwargs)
