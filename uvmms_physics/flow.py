"""The per-body flow interface: every body feels the fluid at its own centre of buoyancy.

Each body i (0 = the vehicle, then every link of every arm in model order, as
``Model.body_names``) receives its own fluid velocity v_f[i] (m/s) and acceleration a_f[i]
(m/s^2), world (NED) axes, evaluated at its CoB ``body_points(...)[i]``
(``body_names(model)`` names the rows: "vehicle", "<arm>.link<l>"). Over a step the
units and the monolithic simulator use v_f + a_f s (s the time since the step's start),
and a_f also as the fluid's acceleration in the fluid-acceleration (Froude-Krylov) and
added-mass terms (docs/hydrodynamics.md, "Fluid acceleration"). So a_f should be the
material (particle) acceleration Dv_f/Dt = dv_f/dt + (v_f . grad) v_f of the field there.

A flow field plugs in as a ``BodyFlow``: a callable ``flow(t, p) -> (v_f, a_f)`` with
p (n,3) m world points and v_f, a_f (n,3) the fluid there at time t s. The monolithic
reference samples it once per control step at the bodies' CoBs
(``coarse.simulate(..., flow=...)``, ``run_monolithic(..., flow=...)``), as the fluid unit
of the co-simulation does once per communication step with the CoB positions the plant
FMUs output (vehicle ``p_b_*``, arm ``p_b_<l>_*``) and feeds back into their per-body
inputs (vehicle ``v_f_*``, ``a_f_*``; arm ``v_f_<l>_*``, ``a_f_<l>_*``: docs/hydrodynamics.md).
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from .bodies import body_names, per_body  # noqa: F401 (part of this module's interface)
from .dynamics import forward_kinematics
from .model import Data, Model

BodyFlow = Callable[[float, np.ndarray], "tuple[np.ndarray, np.ndarray]"]


def body_points(model: Model, data: Data, x: np.ndarray) -> np.ndarray:
    """(nb,3) m: every body's CoB in the world (NED) at the whole-system state x (nx,)
    (``coarse.initial_state``), the points at which the flow is evaluated."""
    nq = model.nq
    x = np.asarray(x, dtype=float)
    forward_kinematics(model, data, x[0:3], x[3:7], x[7:13], x[13:13 + nq], x[13 + nq:13 + 2 * nq])
    return data.pw + np.einsum("nij,nj->ni", data.Rw, model.r_b)


def sample(flow: BodyFlow, t: float, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(v_f, a_f) (n,3) of ``flow`` at time t and the n points (n,3); ValueError naming the
    flow, the time and what was expected if it returns other shapes or non-finite values."""
    points = np.ascontiguousarray(points, dtype=float)
    out = flow(float(t), points)
    who = getattr(flow, "__name__", type(flow).__name__)
    if not (isinstance(out, tuple) and len(out) == 2):
        raise ValueError(f"flow {who} at t = {t:.6g} s: expected a pair (v_f, a_f), got {type(out).__name__}")
    v_f, a_f = (np.ascontiguousarray(a, dtype=float) for a in out)
    for name, a in (("v_f", v_f), ("a_f", a_f)):
        if a.shape != points.shape:
            raise ValueError(f"flow {who} at t = {t:.6g} s: {name} must have shape {points.shape} "
                             f"(one row per point), got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"flow {who} at t = {t:.6g} s: {name} is not finite")
    return v_f, a_f


class UniformFlow:
    """The same fluid motion everywhere, v_f(t) = v0 + a (t - t0) (m/s, world axes): a
    ``BodyFlow`` for a uniform current linear in time (and the tests' reference)."""

    def __init__(self, v0=(0.0, 0.0, 0.0), a=(0.0, 0.0, 0.0), t0: float = 0.0):
        self.v0, self.a, self.t0 = np.array(v0, float).reshape(3), np.array(a, float).reshape(3), float(t0)

    def __call__(self, t: float, points: np.ndarray):
        n = points.shape[0]
        v = self.v0 + self.a * (t - self.t0)
        return np.tile(v, (n, 1)), np.tile(self.a, (n, 1))


__all__ = ["BodyFlow", "UniformFlow", "body_names", "body_points", "per_body", "sample"]
