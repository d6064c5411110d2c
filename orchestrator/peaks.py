"""Observer: peaks of chosen signals over every communication point, not only the
recorded rows.

A run may record every 10 ms, say, while a unit's outputs change every 2 ms step; the
largest value of an output can fall between two recorded rows. This observer reads the
chosen variables after every step (sampled-data outputs are held over the step, so every
sample is seen exactly once) and keeps, per signal, the peak |value|, its time, the number
of samples and how many sat at a given bound.

The master does this rather than the units (a running-peak output of their own) so that
it holds for any unit in the slot, a user's replacement FMU included. A signal that a
connection carries costs nothing extra: its value after the step is already in the master's
connection vector; only the other signals are read, one transfer per unit and type.
"""
from __future__ import annotations

import numpy as np

from .recording import by_component, transfers_of
from .unit import get_all

AT_BOUND_RTOL = 1e-9  # a value within this fraction of its bound is at the bound (saturated)


def bound_thresholds(lo, hi) -> tuple[np.ndarray, np.ndarray]:
    """(lo_at, hi_at): a value <= lo_at or >= hi_at is at its bound, to AT_BOUND_RTOL
    (unbounded: +-inf; a NaN threshold is never reached)."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    with np.errstate(invalid="ignore"):
        return lo + AT_BOUND_RTOL * np.maximum(1.0, np.abs(lo)), hi - AT_BOUND_RTOL * np.maximum(1.0, np.abs(hi))


def at_bound(v, lo, hi) -> np.ndarray:
    """Elementwise: v at (or beyond) its bound lo or hi, to AT_BOUND_RTOL (unbounded: +-inf)."""
    lo_at, hi_at = bound_thresholds(lo, hi)
    return (v <= lo_at) | (v >= hi_at)


def merge_peaks(a: dict, b: dict) -> dict:
    """Peaks {signal: {"peak", "time", "samples", "at_bound"}} (PeakObserver.summary's form)
    of two consecutive stretches of one run merged into those of the whole: the larger peak
    (the earlier one on a tie, as over the whole at once), samples and at-bound counts added."""
    out = {k: dict(v) for k, v in a.items()}
    for s, p in b.items():
        q = out.get(s)
        if q is None:
            out[s] = dict(p)
            continue
        if p["peak"] > q["peak"] or (np.isnan(p["peak"]) and not np.isnan(q["peak"])):
            q["peak"], q["time"] = p["peak"], p["time"]
        q["samples"] += p["samples"]
        q["at_bound"] = None if q["at_bound"] is None or p["at_bound"] is None else q["at_bound"] + p["at_bound"]
    return out


class PeakObserver:
    """``PeakObserver({"unit.y_1": (lo, hi), "other.y_2": None, ...})``: bounds (lo, hi)
    to count saturated samples against, or None. After the run ``summary()`` gives
    ``{signal: {"peak", "time", "samples", "at_bound"}}`` (at_bound None without bounds)."""

    def __init__(self, signals: dict):
        self.bounds = dict(signals)
        self.names = list(self.bounds)

    def start(self, ex) -> None:
        self.order = order = transfers_of(ex, by_component(self.names))[1]
        n = len(order)
        # A signal that a connection carries is read from the master's connection vector
        # (after every step it holds the outputs at the new time, read by the sweep);
        # only the others cost an FMI get.
        carried = {f"{c.src}.{c.src_var}": i for i, c in enumerate(ex.system.connections)
                   if ex.units[ex.index[c.src]].variables[c.src_var].type != "String"}
        mine = [j for j, s in enumerate(order) if s in carried]
        self.from_cv = np.array(mine, dtype=np.intp)
        self.cv_idx = np.array([carried[order[j]] for j in mine], dtype=np.intp)
        rest = [s for s in order if s not in carried]
        self.transfers, rest_order = transfers_of(ex, by_component(rest))
        at = {s: j for j, s in enumerate(order)}
        self.from_get = np.array([at[s] for s in rest_order], dtype=np.intp)
        self._v = np.zeros(n)
        self.peak = np.zeros(n)
        self.time = np.full(n, ex.time)
        self.samples = 0
        lo = np.array([(self.bounds[s] or (-np.inf, np.inf))[0] for s in order], float)
        hi = np.array([(self.bounds[s] or (-np.inf, np.inf))[1] for s in order], float)
        self.lo, self.hi = lo, hi
        self._lo_at, self._hi_at = bound_thresholds(lo, hi)  # at_bound's, computed once
        self.at_bound = np.zeros(n, dtype=np.int64)

    def observe(self, ex) -> None:
        if not self.order:
            return
        v = self._v
        v[self.from_cv] = ex.cv[self.cv_idx]
        if self.transfers:
            v[self.from_get] = np.concatenate(get_all(self.transfers))
        a = np.abs(v)
        new = a > self.peak
        self.peak[new] = a[new]
        self.time[new] = ex.time
        self.at_bound += (v <= self._lo_at) | (v >= self._hi_at)  # (a NaN threshold: never)
        self.samples += 1

    def summary(self) -> dict:
        if not hasattr(self, "peak"):
            return {}
        out = {}
        for j, s in enumerate(self.order):
            out[s] = {"peak": float(self.peak[j]), "time": float(self.time[j]), "samples": int(self.samples),
                      "at_bound": int(self.at_bound[j]) if self.bounds[s] is not None else None}
        return out

    def close(self) -> None:
        pass
