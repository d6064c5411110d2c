"""Ocean current models V(t) (world frame, m/s) and their sampling on the control grid.

Three models, each built from the scenario-file form by :func:`make_current` and written
back by ``to_dict()``:

* ``ConstantCurrent``: V(t) = velocity.
* ``TableCurrent``: a table of (t_i, V_i), linearly interpolated per component, held at its
  end values outside [t_0, t_n].
* ``GaussMarkovCurrent``: V = mean + X per world component, X a first-order Gauss-Markov
  process (Fossen 2011, Section 8.1: X_dot + mu X = w, w zero-mean Gaussian white noise),
  optionally held within [min, max] (Fossen's bounded integrator). It is defined on the
  step grid only, by the exact discretisation of the linear SDE over one step h:

      X_{k+1} = phi X_k + sigma_d w_k,   phi = exp(-mu h),   w_k ~ N(0, 1) per component,
      sigma_d^2 = sigma^2 (1 - phi^2),                                           (exact)

  so the stationary variance is sigma^2 (``std`` = sigma) at every step size, and the
  white-noise intensity of the continuous process is q = 2 mu sigma^2. The w_k come from
  ``numpy.random.Generator(PCG64(seed))``, drawn in fixed blocks of ``_BLOCK`` rows of
  three: a run is reproducible bit for bit whatever order the samples are asked for in.

The contract with the plant units (vehicle and arms): over each control step
[t_k, t_k + h] they receive v_f = V_k and a_f = (V_{k+1} - V_k) / h (world frame), i.e. the
current is linear over the step (exact for a table whose breakpoints lie on the grid).
:class:`CurrentSampler` gives exactly these two vectors for step k; the monolithic runner
and the current FMU both use it, so both approaches see the same current.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .system_file import MAX_MAGNITUDE, FieldReader

__all__ = ["ConstantCurrent", "TableCurrent", "GaussMarkovCurrent", "CurrentSampler", "CurrentSpecError",
           "make_current", "CURRENT_TYPES"]

CURRENT_TYPES = ("constant", "table", "gauss_markov")
_BLOCK = 1024  # samples per generator draw (fixed: the draws do not depend on access order)

SEED_MAX = 2 ** 31 - 1  # the seed reaches the current FMU as an FMI 2.0 Integer (fmi2Integer: int32)


class CurrentSpecError(ValueError):
    """A malformed ``current`` section; ``problems`` lists ``(field, message)``."""

    def __init__(self, problems: list[tuple[str, str]]):
        self.problems = problems
        super().__init__("; ".join(f"{f}: {m}" for f, m in problems))


@dataclass(frozen=True, eq=False)
class ConstantCurrent:
    """V(t) = velocity (m/s, world)."""

    velocity: np.ndarray

    def velocity_at(self, t: float) -> np.ndarray:
        return self.velocity.copy()

    def breakpoints(self) -> tuple[float, ...]:
        return ()

    def to_dict(self) -> dict:
        return {"type": "constant", "velocity": self.velocity.tolist()}


@dataclass(frozen=True, eq=False)
class TableCurrent:
    """V(t) linear between the rows (t_i, V_i); held at the first / last row outside."""

    times: np.ndarray  # (n,) s, strictly increasing
    velocities: np.ndarray  # (n, 3) m/s, world

    def velocity_at(self, t: float) -> np.ndarray:
        return np.array([np.interp(t, self.times, self.velocities[:, i]) for i in range(3)])

    def breakpoints(self) -> tuple[float, ...]:
        return tuple(float(t) for t in self.times)

    def to_dict(self) -> dict:
        return {"type": "table", "times": self.times.tolist(), "velocity": self.velocities.tolist()}


@dataclass(frozen=True, eq=False)
class GaussMarkovCurrent:
    """V = mean + X, X_dot + mu X = w per component (Fossen 2011, eq. 8.4), sampled on the
    step grid (exact discretisation, see the module docstring)."""

    mean: np.ndarray  # (3,) m/s
    std: np.ndarray  # (3,) m/s, stationary standard deviation sigma of X
    mu: np.ndarray  # (3,) 1/s, > 0
    seed: int
    initial: str | np.ndarray = "mean"  # "mean" (X_0 = 0), "stationary" (X_0 ~ N(0, sigma^2)) or V_0 (3,)
    v_min: np.ndarray = field(default_factory=lambda: np.full(3, -np.inf))
    v_max: np.ndarray = field(default_factory=lambda: np.full(3, np.inf))

    def breakpoints(self) -> tuple[float, ...]:
        return ()

    def to_dict(self) -> dict:
        d = {"type": "gauss_markov", "mean": self.mean.tolist(), "std": self.std.tolist(), "mu": self.mu.tolist(),
             "seed": int(self.seed),
             "initial": self.initial if isinstance(self.initial, str) else np.asarray(self.initial).tolist()}
        # an open side as the largest number the reader takes (system_file.MAX_MAGNITUDE): a
        # bound no current reaches, so that the dict reads back (1e300 was refused)
        if np.any(np.isfinite(self.v_min)):
            d["min"] = [float(x) if math.isfinite(x) else -MAX_MAGNITUDE for x in self.v_min]
        if np.any(np.isfinite(self.v_max)):
            d["max"] = [float(x) if math.isfinite(x) else MAX_MAGNITUDE for x in self.v_max]
        return d

    def discretisation(self, h: float) -> tuple[np.ndarray, np.ndarray]:
        """(phi, sigma_d) per component for the step h (exact)."""
        phi = np.exp(-self.mu * h)
        return phi, self.std * np.sqrt(1.0 - phi * phi)


class CurrentSampler:
    """A current on the grid t_k = t0 + k h: ``velocity(k)`` = V_k, and ``inputs(k)`` =
    (v_f, a_f) = (V_k, (V_{k+1} - V_k) / h), the plant inputs held over step k.

    For the Gauss-Markov model the samples are generated once, in order, and kept (the
    process is a function of (seed, h) only), so any k can be asked for again (rollback)."""

    def __init__(self, model, t0: float, h: float):
        if not (h > 0 and math.isfinite(h)):
            raise ValueError(f"current sampling step must be a positive number, got {h!r}")
        self.model, self.t0, self.h = model, float(t0), float(h)
        if isinstance(model, GaussMarkovCurrent):
            self._rng = np.random.Generator(np.random.PCG64(int(model.seed)))
            self._phi, self._sigma_d = model.discretisation(self.h)
            if isinstance(model.initial, str) and model.initial == "stationary":
                x0 = model.std * self._rng.standard_normal(3)
                v0 = model.mean + x0
            elif isinstance(model.initial, str):
                v0 = model.mean.copy()
            else:
                v0 = np.asarray(model.initial, float).copy()
            self._v = [np.clip(v0, model.v_min, model.v_max)]
            self._w, self._w0 = np.zeros((0, 3)), 0  # the current block of noise samples, from w_{_w0}
        self._next: tuple[int, np.ndarray] | None = None  # (k + 1, V_{k+1}) of the last inputs(k)

    def velocity(self, k: int) -> np.ndarray:
        """V_k (m/s, world)."""
        if k < 0:
            raise ValueError(f"current sample index must be >= 0, got {k}")
        m = self.model
        if not isinstance(m, GaussMarkovCurrent):
            return m.velocity_at(self.t0 + k * self.h)
        v = self._v
        while len(v) <= k:
            n = len(v) - 1  # w_n drives V_n -> V_{n+1}
            if n >= self._w0 + self._w.shape[0]:  # each w_n is used once (V is kept): a new block
                self._w0 += self._w.shape[0]
                self._w = self._rng.standard_normal((_BLOCK, 3))
            x = self._phi * (v[-1] - m.mean) + self._sigma_d * self._w[n - self._w0]
            v.append(np.clip(m.mean + x, m.v_min, m.v_max))
        return v[k].copy()

    def inputs(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """(v_f, a_f) over step k: V_k and (V_{k+1} - V_k) / h."""
        nxt = self._next
        v0 = nxt[1].copy() if nxt is not None and nxt[0] == k else self.velocity(k)
        v1 = self.velocity(k + 1)
        self._next = (k + 1, v1.copy())
        return v0, (v1 - v0) / self.h

    def index(self, t: float) -> int:
        """k of a time on the grid (raises off the grid)."""
        k = int(round((t - self.t0) / self.h))
        if abs(t - (self.t0 + k * self.h)) > 1e-9 * max(1.0, abs(t)):
            raise ValueError(f"current sampled at t = {t!r}, not on its grid t0 + k*{self.h:g}")
        return k


# ------------------------------------------------------------------------------ reader
_KEYS = {"constant": (("type", "velocity"), ()),
         "table": (("type", "times", "velocity"), ()),
         "gauss_markov": (("type", "std", "mu", "seed"), ("mean", "initial", "min", "max"))}


def _per_component(rd: FieldReader, obj, path: str, **kw) -> np.ndarray:
    """A number for all three components, or a list of 3."""
    if isinstance(obj, (list, tuple)):
        return rd.vector(obj, path, 3, **kw)
    return np.full(3, rd.number(obj, path, **kw))


def make_current(obj: Any, path: str = "current"):
    """A current model from its scenario-file form (``docs/scenario-file.md``, ``current``).
    Raises :class:`CurrentSpecError` listing every problem, fields named under ``path``."""
    rd = FieldReader("<current>")
    if not isinstance(obj, dict) or obj.get("type") not in CURRENT_TYPES:
        got = obj.get("type") if isinstance(obj, dict) else obj
        where = f"{path}.type" if isinstance(obj, dict) else path
        raise CurrentSpecError([(where, f"expected a mapping with 'type' one of {list(CURRENT_TYPES)}, got {got!r}")])
    kind = obj["type"]
    req, opt = _KEYS[kind]
    rd.mapping(obj, path, req, opt)
    model = None
    if kind == "constant":
        model = ConstantCurrent(rd.vector(obj.get("velocity"), f"{path}.velocity", 3))
    elif kind == "table":
        times, vel = obj.get("times"), obj.get("velocity")
        if not isinstance(times, list) or len(times) < 1:
            rd.bad(f"{path}.times", f"expected a list of one or more times (s), got {times!r}")
        elif not isinstance(vel, list) or len(vel) != len(times):
            n = len(vel) if isinstance(vel, list) else vel
            rd.bad(f"{path}.velocity", f"expected a list of {len(times)} velocities [vx, vy, vz] (one per time), got {n!r}")
        else:
            t = np.array([rd.number(x, f"{path}.times[{i}]") for i, x in enumerate(times)])
            v = np.array([rd.vector(x, f"{path}.velocity[{i}]", 3) for i, x in enumerate(vel)])
            if np.all(np.isfinite(t)) and np.any(np.diff(t) <= 0):
                i = int(np.argmax(np.diff(t) <= 0)) + 1
                rd.bad(f"{path}.times[{i}]", f"times must increase strictly, got {t[i]:g} s after {t[i - 1]:g} s")
            model = TableCurrent(t, v.reshape(-1, 3))
    else:
        seed = obj.get("seed")
        if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= SEED_MAX:
            rd.bad(f"{path}.seed", f"expected a non-negative integer up to {SEED_MAX} (the current FMU's seed is "
                                   f"an FMI Integer, 32 bits), got {seed!r}")
            seed = 0
        init = obj.get("initial", "mean")
        if isinstance(init, str):
            if init not in ("mean", "stationary"):
                rd.bad(f"{path}.initial", f"expected 'mean', 'stationary' or a velocity [vx, vy, vz], got {init!r}")
        else:
            init = rd.vector(init, f"{path}.initial", 3)
        lo = _per_component(rd, obj["min"], f"{path}.min") if "min" in obj else np.full(3, -np.inf)
        hi = _per_component(rd, obj["max"], f"{path}.max") if "max" in obj else np.full(3, np.inf)
        mean = rd.vector(obj.get("mean"), f"{path}.mean", 3, default=[0, 0, 0])
        if np.any(lo > hi):
            rd.bad(f"{path}.min", f"a lower bound exceeds its upper bound (min {lo.tolist()}, max {hi.tolist()})")
        elif np.any((mean < lo) | (mean > hi)):
            rd.bad(f"{path}.mean", f"the mean {mean.tolist()} lies outside [min, max]")
        elif not isinstance(init, str) and np.any((init < lo) | (init > hi)):  # would be clipped silently
            rd.bad(f"{path}.initial", f"the initial velocity {init.tolist()} lies outside [min, max] "
                                      f"(min {lo.tolist()}, max {hi.tolist()})")
        model = GaussMarkovCurrent(mean=mean, std=_per_component(rd, obj.get("std"), f"{path}.std", nonneg=True),
                                   mu=_per_component(rd, obj.get("mu"), f"{path}.mu", positive=True),
                                   seed=int(seed), initial=init, v_min=lo, v_max=hi)
    if rd.problems:
        raise CurrentSpecError(rd.problems)
    return model
