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
With ``relative_time`` a sine or cosine counts its t from the window's ``start`` (the
phase is relative to the window start); without it t is absolute (the paper's files).

``Waypoints`` (``waypoints.py``: linear, cubic spline, minimum-jerk; also what a CSV
``table`` becomes) and ``Sequence`` (segments of any references on one signal, one
after the other) complete the set.
"""
from __future__ import annotations

import math
from bisect import bisect_left
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from .waypoints import INTERPOLATIONS, Waypoints

__all__ = ["Reference", "Constant", "Sine", "Cosine", "Ramp", "WrappedRamp", "Waypoints", "Sequence",
           "ReferenceSpecError", "make_reference", "wrap_angle", "angle_error", "REFERENCE_TYPES"]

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
    relative_time: bool = False  # t counted from start (phase relative to the window start)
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
        if self.relative_time:
            t = t - self.start
        return self.offset + self.amplitude * self._f(_TWO_PI * t / self.period + self.phase)

    def rate(self, t: float) -> float:
        if not _in_window(t, self.start, self.end):
            return 0.0
        if self.relative_time:
            t = t - self.start
        w = _TWO_PI / self.period
        return self.amplitude * w * self._df(w * t + self.phase)

    def breakpoints(self) -> tuple[float, ...]:
        return _edges(self.start, self.end)

    def to_dict(self) -> dict:
        d = _window_dict({"type": self.KIND, "amplitude": self.amplitude, "period": self.period,
                          "phase": self.phase, "offset": self.offset}, self.start, self.end)
        if self.relative_time:
            d["relative_time"] = True
        return d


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
class Step:
    """``value`` for start < t <= end, else 0 (the window's rule of every windowed reference):
    the step input of an open-loop test (``disturbance``, docs/scenario-file.md)."""

    level: float
    start: float = 0.0
    end: float = math.inf

    def value(self, t: float) -> float:
        return self.level if _in_window(t, self.start, self.end) else 0.0

    def rate(self, t: float) -> float:
        return 0.0

    def breakpoints(self) -> tuple[float, ...]:
        return _edges(self.start, self.end)

    def to_dict(self) -> dict:
        return _window_dict({"type": "step", "value": self.level}, self.start, self.end)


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


@dataclass(frozen=True)
class Sequence:
    """Segments of references on one signal, one after the other.

    Segment i (reference ``segments[i]``) holds for starts[i] < t <= starts[i+1]; the
    first also before starts[0], the last for ever after. With ``relative_time`` each
    segment's reference sees the local time t - starts[i] (its own windows, waypoint
    times and phases are then counted from the segment's start); otherwise t itself.
    The value may jump where segments meet (a breakpoint, on the control grid).
    """

    starts: tuple[float, ...]
    segments: tuple[Any, ...]
    relative_time: bool = False

    def _at(self, t: float):
        i = max(0, bisect_left(self.starts, t) - 1)
        return self.segments[i], (t - self.starts[i] if self.relative_time else t)

    def value(self, t: float) -> float:
        r, tl = self._at(t)
        return r.value(tl)

    def rate(self, t: float) -> float:
        r, tl = self._at(t)
        return r.rate(tl)

    def breakpoints(self) -> tuple[float, ...]:
        out = list(self.starts[1:])
        n = len(self.starts)
        for i, r in enumerate(self.segments):
            lo = self.starts[i] if i else -math.inf
            hi = self.starts[i + 1] if i + 1 < n else math.inf
            shift = self.starts[i] if self.relative_time else 0.0
            out += [b + shift for b in r.breakpoints() if lo < b + shift < hi]
        return tuple(sorted(set(out)))

    def to_dict(self) -> dict:
        d = {"type": "sequence", "segments": [{"start": s, "reference": r.to_dict()}
                                              for s, r in zip(self.starts, self.segments)]}
        if self.relative_time:
            d["relative_time"] = True
        return d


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
    "step": (Step, ("value",), {"start": 0.0, "end": math.inf}),
}


def _number(obj: Any) -> float | None:
    """A finite float from a YAML number or a small expression such as '3*pi/2'."""
    from uvmms_physics.expressions import eval_expr as _eval_expr  # same number grammar as system files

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


def _bool(spec: dict, key: str, where: str, problems: list) -> bool:
    v = spec.get(key, False)
    if not isinstance(v, bool):
        problems.append((f"{where}.{key}", f"expected true or false, got {v!r}"))
        return False
    return v


def _check_keys(spec: dict, kind: str, allowed, where: str, problems: list, required=()) -> None:
    allowed = {"type", *allowed}
    for key in spec:
        if key not in allowed:
            problems.append((f"{where}.{key}", f"unknown key for a {kind!r} reference; expected one of {sorted(allowed)}"))
    for key in required:
        if key not in spec:
            problems.append((f"{where}.{key}", f"missing required key for a {kind!r} reference"))


def _interpolation(spec: dict, where: str, problems: list) -> str:
    v = spec.get("interpolation", "linear")
    if v not in INTERPOLATIONS:
        problems.append((f"{where}.interpolation", f"unknown interpolation {v!r}; expected one of {list(INTERPOLATIONS)}"))
        return "linear"
    return v


def _increasing(times: list[float], where: str, problems: list) -> None:
    for i in range(1, len(times)):
        if times[i] <= times[i - 1]:
            problems.append((f"{where}[{i}]", f"{times[i]!r} s is not after {times[i - 1]!r} s (times must increase "
                                              "strictly)"))
            return


def _numbers(obj: Any, where: str, problems: list) -> list[float] | None:
    if not isinstance(obj, list) or not obj:
        problems.append((where, f"expected a non-empty list of numbers, got {obj!r}"))
        return None
    out = []
    for i, x in enumerate(obj):
        v = _number(x)
        if v is None:
            problems.append((f"{where}[{i}]", f"expected a finite number (or an expression like 'pi/4'), got {x!r}"))
        out.append(v)
    return None if None in out else out


def _waypoints(spec: dict, where: str, base_dir) -> Waypoints:
    problems: list = []
    _check_keys(spec, "waypoints", ("times", "values", "interpolation"), where, problems, ("times", "values"))
    interp = _interpolation(spec, where, problems)
    times = _numbers(spec["times"], f"{where}.times", problems) if "times" in spec else None
    values = _numbers(spec["values"], f"{where}.values", problems) if "values" in spec else None
    if times is not None:
        if len(times) < 2:
            problems.append((f"{where}.times", f"need at least 2 waypoints, got {len(times)}"))
        _increasing(times, f"{where}.times", problems)
        if values is not None and len(values) != len(times):
            problems.append((f"{where}.values", f"expected one value per time ({len(times)}), got {len(values)}"))
    if problems:
        raise ReferenceSpecError(problems)
    return Waypoints(tuple(times), tuple(values), interp)


def _table(spec: dict, where: str, base_dir) -> Waypoints:
    from .reference_table import read_table_column

    problems: list = []
    _check_keys(spec, "table", ("file", "column", "time", "interpolation"), where, problems, ("file", "column"))
    interp = _interpolation(spec, where, problems)
    for key in ("file", "column", "time"):
        if key in spec and not isinstance(spec[key], str):
            problems.append((f"{where}.{key}", f"expected a string, got {spec[key]!r}"))
    if problems:
        raise ReferenceSpecError(problems)
    shown = spec["file"]
    path = Path(shown)
    if not path.is_absolute():
        path = (Path(base_dir) if base_dir is not None else Path.cwd()) / path
    times, values, problems = read_table_column(path.resolve(), shown, spec.get("time", "time"), spec["column"], where)
    if problems:
        raise ReferenceSpecError(problems)
    return Waypoints(tuple(times), tuple(values), interp, source=f"{shown}, column {spec['column']}")


def _sequence(spec: dict, where: str, base_dir) -> Sequence:
    problems: list = []
    _check_keys(spec, "sequence", ("segments", "relative_time"), where, problems, ("segments",))
    relative = _bool(spec, "relative_time", where, problems)
    segs = spec.get("segments")
    starts: list[float] = []
    refs: list = []
    if "segments" in spec and (not isinstance(segs, list) or not segs):
        problems.append((f"{where}.segments", f"expected a non-empty list of {{start, reference}}, got {segs!r}"))
    for i, seg in enumerate(segs if isinstance(segs, list) else []):
        sw = f"{where}.segments[{i}]"
        if not isinstance(seg, dict):
            problems.append((sw, f"expected a mapping {{start: s, reference: ...}}, got {seg!r}"))
            continue
        for key in seg:
            if key not in ("start", "reference"):
                problems.append((f"{sw}.{key}", "unknown key for a segment; expected 'start' and 'reference'"))
        for key in ("start", "reference"):
            if key not in seg:
                problems.append((f"{sw}.{key}", "missing required key of a segment"))
        v = _number(seg.get("start")) if "start" in seg else None
        if "start" in seg and v is None:
            problems.append((f"{sw}.start", f"expected a finite number (s), got {seg['start']!r}"))
        if "reference" in seg:
            try:
                refs.append(make_reference(seg["reference"], f"{sw}.reference", base_dir))
            except ReferenceSpecError as exc:
                problems += exc.problems
        starts.append(v)
    if not problems:
        _increasing(starts, f"{where}.segments.start", problems)
    if problems:
        raise ReferenceSpecError(problems)
    return Sequence(tuple(starts), tuple(refs), relative)


# structured reference types (lists, files, nested references): type -> builder
_STRUCTURED = {"waypoints": _waypoints, "table": _table, "sequence": _sequence}
# boolean options of the scalar types
_FLAGS = {"sine": ("relative_time",), "cosine": ("relative_time",)}
ALL_TYPES = sorted([*REFERENCE_TYPES, *_STRUCTURED])


def make_reference(spec: Any, where: str = "reference", base_dir: str | Path | None = None) -> Reference:
    """Build a reference from its scenario-file form.

    ``spec`` is a number (or expression string such as ``"pi/4"``): a constant; or a
    mapping ``{type: ..., ...}``: the scalar types of ``REFERENCE_TYPES`` (numbers or
    expressions; ``relative_time`` for sine and cosine), ``waypoints`` (``times``,
    ``values``, ``interpolation``), ``table`` (a CSV file, relative to ``base_dir``) or
    ``sequence`` (``segments`` of references). ``where`` is the field path used in
    error messages. Raises :class:`ReferenceSpecError` listing every problem.
    """
    if not isinstance(spec, dict):
        v = _number(spec)
        if v is None:
            raise ReferenceSpecError([(where, "expected a number, an expression like 'pi/4', or a mapping with "
                                              f"'type' (one of {ALL_TYPES}), got {spec!r}")])
        return Constant(v)
    problems: list[tuple[str, str]] = []
    kind = spec.get("type")
    if kind in _STRUCTURED:
        return _STRUCTURED[kind](spec, where, base_dir)
    if kind not in REFERENCE_TYPES:
        what = "missing required key 'type'" if kind is None else f"unknown reference type {kind!r}"
        raise ReferenceSpecError([(f"{where}.type", f"{what}; expected one of {ALL_TYPES}")])
    cls, required, optional = REFERENCE_TYPES[kind]
    flags = _FLAGS.get(kind, ())
    _check_keys(spec, kind, (*required, *optional, *flags), where, problems, required)
    vals: dict[str, float] = {}
    for key in (*required, *optional):
        if key not in spec:
            continue
        v = _number(spec[key])
        if v is None:
            problems.append((f"{where}.{key}", f"expected a finite number (or an expression like 'pi/4'), got {spec[key]!r}"))
        else:
            vals[key] = v
    kwargs: dict[str, Any] = {("level" if k == "value" else k): v for k, v in vals.items()}
    for key in flags:
        if key in spec:
            kwargs[key] = _bool(spec, key, where, problems)
    if not problems:
        if "period" in vals and vals["period"] <= 0:
            problems.append((f"{where}.period", f"expected a positive period (s), got {vals['period']!r}"))
        s, e = vals.get("start", -math.inf), vals.get("end", math.inf)
        if s >= e:
            problems.append((f"{where}.end", f"window end ({e}) must be after its start ({s})"))
        if kwargs.get("relative_time") and not math.isfinite(s):
            problems.append((f"{where}.relative_time", "counts t from the window start: give 'start'"))
    if problems:
        raise ReferenceSpecError(problems)
    return cls(**kwargs)
