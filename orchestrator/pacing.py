"""Real-time pacing: an observer that holds the master to the wall clock.

Communication point k (simulated time t_k = t0 + k H) has the wall-clock deadline

    d_k = w0 + (t_k - t1) / factor

where t1 = t0 + H is the end of the first step and w0 the wall time at which it was
reached: start-up (loading and initialising the units) and the first step (where
compiled kernels are first called and compile or load from their cache) are not paced,
``warmup_steps`` (default 1) says how many steps. ``factor`` is the real-time factor asked for (1: real time; 2:
twice as fast as real time; 0.5: half as fast). After each step the pacer reads the wall
clock w_k:

* w_k < d_k: the step was early; the pacer sleeps until d_k (the master releases the
  point at the deadline);
* w_k >= d_k: an *overrun*: the step's work itself ended after its deadline; no sleep,
  and the next deadlines are kept (absolute deadlines: a late step is caught up, the run
  does not drift).

The *lateness* of point k is the wall time at which it was released (after any sleep)
minus d_k: the sleep's overshoot when the step was early, the overrun when it was late;
never negative. The run keeps every lateness (one float per step) and reports p50, p99
and max, the number of overruns, and the wall time of the paced span against the
simulated span. A run *cannot keep pace* when a point was released more than
``CANNOT_KEEP_PACE_LATENESS_STEPS`` steps (of wall time) after its deadline, i.e. the
master fell a whole step behind the wall clock: the report says so in one line
(``Pacer.warning``). Overruns that were caught up within the step are counted, not
warned about (on a loaded machine a few are usual).
"""
from __future__ import annotations

import time

import numpy as np

from .observer import Observer

CANNOT_KEEP_PACE_LATENESS_STEPS = 1.0  # a point released more than one (wall) step late


def parse_factor(text) -> float:
    """The real-time factor of ``--realtime [FACTOR]``: a positive finite number.
    ValueError naming the argument otherwise."""
    try:
        f = float(text)
    except (TypeError, ValueError):
        raise ValueError(f"--realtime {text!r}: expected a positive number (the real-time factor)") from None
    if not (f > 0 and np.isfinite(f)):
        raise ValueError(f"--realtime {text!r}: expected a positive finite real-time factor")
    return f


class Pacer(Observer):
    """Paces an Execution against the wall clock (module docstring). ``clock`` and
    ``sleep`` (s): ``time.perf_counter`` and ``time.sleep`` unless a caller gives its own."""

    def __init__(self, factor: float = 1.0, *, warmup_steps: int = 1, clock=time.perf_counter, sleep=time.sleep):
        if not (factor > 0 and np.isfinite(factor)):
            raise ValueError(f"real-time factor must be positive and finite, got {factor!r}")
        self.factor = float(factor)
        self.warmup_steps = int(warmup_steps)
        self._clock, self._sleep = clock, sleep
        self.lateness: list[float] = []
        self.overruns = 0
        self.w0 = None
        self.wall_end = None

    def start(self, ex) -> None:
        self.t0 = ex.time
        self.H = ex.H
        self.w0 = None  # set when the warm-up steps are done

    def observe(self, ex) -> None:
        now = self._clock()
        if ex.k <= self.warmup_steps:  # start point and warm-up: the paced span begins after them
            self.w0 = self.wall_end = now
            self.t1 = ex.time
            return
        deadline = self.w0 + (ex.time - self.t1) / self.factor
        if now < deadline:
            self._sleep(deadline - now)
            now = self._clock()
        else:
            self.overruns += 1
        self.lateness.append(max(0.0, now - deadline))
        self.wall_end = now

    # -- the report ---------------------------------------------------------------------------
    @property
    def steps(self) -> int:
        return len(self.lateness)

    def summary(self) -> dict:
        """{"factor", "steps", "overruns", "lateness_p50_s", "lateness_p99_s",
        "lateness_max_s", "paced_wall_s", "paced_sim_s", "kept_pace", "warning"} (the
        metadata's ``"realtime"``)."""
        lat = np.asarray(self.lateness, float)
        sim = self.steps * self.H if self.w0 is not None else 0.0
        out = {"factor": self.factor, "steps": self.steps, "overruns": self.overruns,
               "lateness_p50_s": float(np.percentile(lat, 50)) if lat.size else 0.0,
               "lateness_p99_s": float(np.percentile(lat, 99)) if lat.size else 0.0,
               "lateness_max_s": float(lat.max()) if lat.size else 0.0,
               "paced_wall_s": (self.wall_end - self.w0) if self.w0 is not None else 0.0,
               "paced_sim_s": sim}
        out["warning"] = self.warning(out)
        out["kept_pace"] = out["warning"] is None
        return out

    def warning(self, s: dict | None = None) -> str | None:
        """One line when the run could not keep pace, else None."""
        s = s or self.summary()
        step_wall = self.H / self.factor
        if not s["steps"]:
            return None
        if s["lateness_max_s"] > CANNOT_KEEP_PACE_LATENESS_STEPS * step_wall:
            return (f"real time x{self.factor:g}: could not keep pace: {s['overruns']} of {s['steps']} steps "
                    f"overran their deadline (max lateness {s['lateness_max_s'] * 1e3:.3g} ms, step "
                    f"{step_wall * 1e3:.3g} ms of wall time); {s['paced_sim_s']:.6g} s simulated in "
                    f"{s['paced_wall_s']:.6g} s")
        return None

    def lines(self) -> list[str]:
        """The summary's lines."""
        s = self.summary()
        return [f"real time x{self.factor:g}: {s['paced_sim_s']:.6g} s simulated in {s['paced_wall_s']:.6g} s "
                f"of wall time; lateness per step p50 {s['lateness_p50_s'] * 1e3:.3f} ms, p99 "
                f"{s['lateness_p99_s'] * 1e3:.3f} ms, max {s['lateness_max_s'] * 1e3:.3f} ms; overruns "
                f"{s['overruns']} of {s['steps']} steps"] + ([s["warning"]] if s["warning"] else [])
