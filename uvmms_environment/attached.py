"""The tether and the seabed contact as sampled units hanging at a port of the vehicle: one
implementation for their FMUs (``fmus/environment/tether.py``, ``seabed.py``) and the
monolithic reference (``uvmms_control.sampled_controller``).

At each communication point t_k a unit returns the wrench on the vehicle at the port
[n (N.m); f (N)] in port axes (held over the step) and reads the port's pose (origin pA
(3,) world, attitude QA unit quaternion w x y z, to world) and twist vA = [omega; v] (6,)
in port axes. The seabed's wrench is a function of them (it has no state). The tether's
wrench is the force of its nodes' state at t_k (and the attitude QA): it then advances
its nodes over [t_k, t_k + h] from the attachment at pA moving at the port's velocity
(linear over the step) and the anchor on its prescribed path. So the tether has no direct
feedthrough but the attitude's: every master algorithm gives it the same inputs.

The tether's flow: the uniform current v_f (3,) it is given (the current unit's output at
t_k), or, with the scenario's flow field (``flow``: ``uvmms_environment.flow.FlowField``),
the field's v_f and a_f at each node at t_k (the nodes where the last step took them, the
ends at the anchor and at pA), sampled by the same ``FlowSampler`` as the fluid unit's and
held over the step. Its starting static shape sits in the field's steady part at t0 (the
field without its waves: a wave's orbital velocity is no steady load), the nodes' flow
found by fixed-point iteration on the shape (``start_shape``)."""
from __future__ import annotations

import numpy as np

from uvmms_physics.spatial import quat_to_rot

from . import contact, tether as tt
from .scenario_keys import SeabedSpec, TetherSpec


def port_kinematics(pA, QA, vA) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(R (3, 3) port to world, p (3,), v (3,) world velocity of the origin, omega (3,) world)."""
    Q = np.asarray(QA, float)
    R = quat_to_rot(Q / np.linalg.norm(Q))
    vA = np.asarray(vA, float)
    return R, np.asarray(pA, float), R @ vA[3:6], R @ vA[0:3]


class TetherRun:
    """A tether (``TetherSpec``) from its anchor to a port: ``start`` puts the nodes in their
    static shape, ``wrench`` evaluates at t_k, ``advance`` moves them to t_k + h."""

    def __init__(self, spec: TetherSpec, start_time: float, flow=None, step_size: float | None = None):
        self.spec = spec
        self.model = spec.model
        self.t0 = float(start_time)
        self.data = tt.create_data(self.model)
        self.force_world = np.zeros(3)
        self.flow = flow
        self.sampler = None
        if flow is not None:  # the scenario's flow field at the nodes (module docstring)
            from .flow import FlowSampler
            if step_size is None:
                raise ValueError("a tether in a flow field needs the communication step size (its sampling grid)")
            self.sampler = FlowSampler(flow, self.t0, step_size)

    def anchor(self, t: float) -> np.ndarray:
        return np.asarray(self.spec.anchor, float) + (t - self.t0) * np.asarray(self.spec.anchor_velocity, float)

    def start(self, pA, v_f) -> None:
        """Nodes at rest in the static shape between the anchor and pA (3,) in the flow v_f (3,)
        (or in the flow field's steady part, v_f then unused)."""
        if self.flow is None:
            self.data.x[:] = tt.static_shape(self.model, self.anchor(self.t0), pA, v_f)
        else:
            self.data.x[:] = start_shape(self.model, self.anchor(self.t0), pA, steady_flow(self.flow, self.t0))
        self.data.v[:] = 0.0
        if self.flow is None:
            tt.evaluate(self.model, self.data, v_f)
        else:
            tt.evaluate(self.model, self.data, *self.node_flow(self.t0, self.data.x[0], pA))

    def node_flow(self, t: float, anchor, attachment) -> tuple[np.ndarray, np.ndarray]:
        """The flow field's (v_f, a_f) (N+1, 3) at the nodes at t (on the sampling grid), the
        free nodes where they are, node 0 at ``anchor``, node N at ``attachment``."""
        pts = self.data.x.copy()
        pts[0], pts[-1] = anchor, attachment
        v, a, _ = self.sampler.inputs(pts, self.sampler.index(t))
        return v, a

    def wrench(self, QA) -> np.ndarray:
        """The cable's wrench on the vehicle at the port (6,), port axes: [0; R^T F], F the
        force of the nodes' state (the attachment node where the last step took it: the
        output depends on the state and the port's attitude only, no algebraic loop)."""
        Q = np.asarray(QA, float)
        R = quat_to_rot(Q / np.linalg.norm(Q))
        self.force_world = tt.end_force(self.data)
        return np.concatenate([np.zeros(3), R.T @ self.force_world])

    def advance(self, t: float, h: float, pA, QA, vA, v_f) -> None:
        """Over [t, t + h]: the attachment node from pA (3,) at the port's velocity (vA (6,)
        in port axes, QA its attitude), the anchor on its path, the flow v_f (3,) (with a
        flow field: the field at the nodes at t, v_f unused)."""
        _, p, v, _ = port_kinematics(pA, QA, vA)
        a_f = None
        if self.flow is not None:
            v_f, a_f = self.node_flow(t, self.anchor(t), p)
        tt.advance(self.model, self.data, h, anchor=self.anchor(t), anchor_velocity=self.spec.anchor_velocity,
                   attachment=p, attachment_velocity=v, v_f=v_f, a_f=a_f)

    def record(self) -> dict:
        """Tension at the anchor and at the vehicle (N), the force on the vehicle (3,) N world."""
        return {"T_anchor": float(self.data.T[0]), "T_vehicle": float(np.linalg.norm(self.force_world)),
                "F": self.force_world.copy()}

    def get_state(self) -> np.ndarray:
        return np.concatenate([self.data.x.ravel(), self.data.v.ravel()])

    def set_state(self, s) -> None:
        s = np.asarray(s, float)
        n = self.data.x.size
        self.data.x[:] = s[:n].reshape(self.data.x.shape)
        self.data.v[:] = s[n:2 * n].reshape(self.data.v.shape)


def steady_flow(flow, t0: float):
    """flow_fn(points (n, 3)) -> v_f (n, 3): the field's steady part (its currents at t0 and
    its depth profiles; no waves)."""
    import dataclasses

    from .flow import FlowSampler
    from .waves import WaveComponents

    s = FlowSampler(dataclasses.replace(flow, waves=WaveComponents.concatenate([])), t0, 1.0)
    return lambda pts: s.inputs(pts, 0)[0]


def start_shape(model: tt.TetherModel, anchor, attachment, flow_fn, tol: float = 1e-10,
                max_iter: int = 50) -> np.ndarray:
    """The static shape (N+1, 3) between ``anchor`` and ``attachment`` in a steady flow that
    varies in space, flow_fn(points (N+1, 3)) -> v_f (N+1, 3): ``tether.static_shape`` with
    the nodes' flow held, re-evaluated at the new nodes until the shape moves less than
    tol * L (a fixed point: the shear's effect on the drag is small beside the cable's
    stiffness). ValueError when it does not settle."""
    x = np.array(tt.static_shape(model, anchor, attachment, flow_fn(_straight(model, anchor, attachment))))
    for _ in range(max_iter):
        xn = tt.static_shape(model, anchor, attachment, flow_fn(x), x_guess=x)
        step = float(np.max(np.abs(xn - x)))
        x = xn
        if step < tol * model.length:
            return x
    raise ValueError(f"tether: the static shape in the flow field did not settle ({step:.3g} m last change)")


def _straight(model, anchor, attachment) -> np.ndarray:
    return np.linspace(np.asarray(anchor, float), np.asarray(attachment, float), model.n_segments + 1)


class SeabedRun:
    """The seabed's contact on the vehicle's contact spheres (``SeabedSpec``), at the port at
    O_0 in vehicle axes: no state."""

    def __init__(self, spec: SeabedSpec):
        self.spec = spec
        self.fn = np.zeros(len(spec.radii))
        self.slip = np.zeros(len(spec.radii))

    def wrench(self, pA, QA, vA) -> np.ndarray:
        """The contact wrench on the vehicle at O_0 (6,), vehicle axes."""
        R, p, v, w = port_kinematics(pA, QA, vA)
        if not len(self.spec.radii):
            return np.zeros(6)
        W, self.fn, self.slip = contact.body_wrench(self.spec.contact, self.spec.seabed, p, R, v, w,
                                                    self.spec.points, self.spec.radii)
        return W
