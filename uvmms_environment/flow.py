"""The flow field: the fluid's velocity and acceleration as functions of position and time.

A :class:`FlowField` is a sum of parts over one body of water (still-water level z = ``surface``,
water depth h, gravity g; world frame NED):

* uniform currents (the three models of :mod:`uvmms_physics.current`, unchanged),
* depth profiles (:mod:`uvmms_environment.profiles`: a table of depth -> velocity, the 1/7 power law),
* linear waves (:mod:`uvmms_environment.waves`: regular Airy waves and irregular seas, all their
  components evaluated together, stretched together).

At a point x and time t the field gives v_f = sum of the parts' velocities and the fluid
acceleration seen by a fluid particle (the material derivative)

    a_f = dv/dt + (v_f . grad) v_f = sum_p dv_p/dt + (sum_p J_p) v_f,   J = grad v (J_ab = dv_a/dx_b)

(the convective term (v_f . grad) v_f on unless ``convective`` is false; a uniform current has no
gradient, a profile only d/dz). Sampled on the communication grid t_k = t0 + k h by
:class:`FlowSampler`, which the fluid unit and the monolithic reference both use: over step k a
body at x_k receives v_f(x_k, t_k) and a_f(x_k, t_k); the uniform currents keep their own contract
(V_k and (V_{k+1} - V_k) / h, ``uvmms_physics.current``), so a flow made of one uniform current
gives the plants exactly what the current unit gives them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from uvmms_physics.current import CurrentSampler

from .waves import WaveComponents, wave_kinematics

__all__ = ["FlowField", "FlowSampler", "FlowSample", "BodyFlowSampler"]


@dataclass(frozen=True, eq=False)
class FlowField:
    """The model (parameters only; built and validated once by ``flow_spec.make_flow``).

    surface: z of the still-water level (m); water_depth: h (m, math.inf: deep water);
    gravity: g (m/s^2); waves: every wave component; stretching: 'wheeler' or 'none';
    profiles: depth profiles; currents: uniform current models; convective: add (v . grad) v."""

    surface: float = 0.0
    water_depth: float = math.inf
    gravity: float = 9.81
    waves: WaveComponents = field(default_factory=lambda: WaveComponents.concatenate([]))
    stretching: str = "wheeler"
    profiles: tuple = ()
    currents: tuple = ()
    convective: bool = True
    spec: dict | None = None  # the scenario-file form it was read from (to_dict)

    def to_dict(self) -> dict:
        if self.spec is None:
            raise ValueError("a FlowField built in code has no file form; build it with flow_spec.make_flow")
        return self.spec

    def kinematics(self, points: np.ndarray, t: float) -> "FlowSample":
        """The parts that are functions of (x, t) (waves and profiles) at n points, time t (s).

        Args: points (n, 3) m, world. Returns a FlowSample of the waves and profiles (no uniform
        current; :class:`FlowSampler` adds those)."""
        p = np.asarray(points, dtype=float).reshape(-1, 3)
        eta, v, dv_dt, J = wave_kinematics(self.waves, p, t, surface=self.surface, h=self.water_depth,
                                           stretching=self.stretching)
        d = p[:, 2] - self.surface
        for prof in self.profiles:
            vp, dvz = prof.evaluate(d)
            v = v + vp
            J[:, :, 2] += dvz
        return FlowSample(eta=eta, v=v, dv_dt=dv_dt, J=J)


@dataclass(frozen=True, eq=False)
class FlowSample:
    """The field at n points: eta (n,) m (wave elevation above the SWL at each point's x, y),
    v (n, 3) m/s, dv_dt (n, 3) m/s^2 (local), J (n, 3, 3) 1/s (grad v)."""

    eta: np.ndarray
    v: np.ndarray
    dv_dt: np.ndarray
    J: np.ndarray

    def material_acceleration(self, convective: bool = True) -> np.ndarray:
        """dv/dt + J v (n, 3) m/s^2 (without the convective term if ``convective`` is false)."""
        if not convective:
            return self.dv_dt.copy()
        return self.dv_dt + np.einsum("nab,nb->na", self.J, self.v)


class FlowSampler:
    """A flow field on the grid t_k = t0 + k h: ``inputs(points, k)`` = (v_f, a_f, eta) per point,
    the plant inputs held over step k (module docstring). The uniform currents' samples are kept
    by their CurrentSampler, so any k can be asked for again (rollback)."""

    def __init__(self, flow: FlowField, t0: float, h: float):
        if not (h > 0 and math.isfinite(h)):
            raise ValueError(f"flow sampling step must be a positive number, got {h!r}")
        self.flow, self.t0, self.h = flow, float(t0), float(h)
        self._currents = [CurrentSampler(c, t0, h) for c in flow.currents]

    def inputs(self, points: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(v_f (n, 3) m/s, a_f (n, 3) m/s^2, eta (n,) m) at n points (m, world) over step k."""
        if k < 0:
            raise ValueError(f"flow sample index must be >= 0, got {k}")
        f = self.flow
        s = f.kinematics(points, self.t0 + k * self.h)
        v, dv_dt = s.v, s.dv_dt
        for c in self._currents:
            vc, ac = c.inputs(k)
            v = v + vc
            dv_dt = dv_dt + ac
        a = dv_dt + np.einsum("nab,nb->na", s.J, v) if f.convective else dv_dt
        return v, a, s.eta

    def index(self, t: float) -> int:
        """k of a time on the grid (raises off the grid)."""
        k = int(round((t - self.t0) / self.h))
        if abs(t - (self.t0 + k * self.h)) > 1e-9 * max(1.0, abs(t)):
            raise ValueError(f"flow sampled at t = {t!r}, not on its grid t0 + k*{self.h:g}")
        return k


class BodyFlowSampler:
    """The flow as a per-body flow callable ``flow(t, p) -> (v_f, a_f)`` (``uvmms_physics.flow``'s
    BodyFlow) for the monolithic reference: t on the grid t0 + k h, p (n, 3) m the bodies' CoBs.
    The samples are kept until ``take`` hands them over (for the record's fluid columns)."""

    __name__ = "flow field"

    def __init__(self, flow: FlowField, t0: float, h: float):
        self.sampler = FlowSampler(flow, t0, h)
        self._log: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}

    def __call__(self, t: float, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        k = self.sampler.index(t)
        v, a, eta = self.sampler.inputs(points, k)
        self._log[k] = (eta, v, a)
        return v, a

    def take(self, times: np.ndarray) -> dict:
        """{"t" (m,), "eta" (m, n), "v_f" (m, n, 3), "a_f" (m, n, 3)} of the samples at ``times``
        (grid times already sampled); the samples up to the last of them are then forgotten."""
        ks = [self.sampler.index(float(t)) for t in times]
        rows = [self._log[k] for k in ks]
        out = {"t": np.asarray(times, float).copy(), "eta": np.array([r[0] for r in rows]),
               "v_f": np.array([r[1] for r in rows]), "a_f": np.array([r[2] for r in rows])}
        if ks:
            for k in [k for k in self._log if k <= max(ks)]:
                del self._log[k]
        return out
