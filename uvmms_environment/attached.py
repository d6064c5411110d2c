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
feedthrough but the attitude's: every master algorithm gives it the same inputs."""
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

    def __init__(self, spec: TetherSpec, start_time: float):
        self.spec = spec
        self.model = spec.model
        self.t0 = float(start_time)
        self.data = tt.create_data(self.model)
        self.force_world = np.zeros(3)

    def anchor(self, t: float) -> np.ndarray:
        return np.asarray(self.spec.anchor, float) + (t - self.t0) * np.asarray(self.spec.anchor_velocity, float)

    def start(self, pA, v_f) -> None:
        """Nodes at rest in the static shape between the anchor and pA (3,) in the flow v_f (3,)."""
        self.data.x[:] = tt.static_shape(self.model, self.anchor(self.t0), pA, v_f)
        self.data.v[:] = 0.0
        tt.evaluate(self.model, self.data, v_f)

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
        in port axes, QA its attitude), the anchor on its path, the flow v_f (3,)."""
        _, p, v, _ = port_kinematics(pA, QA, vA)
        tt.advance(self.model, self.data, h, anchor=self.anchor(t), anchor_velocity=self.spec.anchor_velocity,
                   attachment=p, attachment_velocity=v, v_f=v_f)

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
