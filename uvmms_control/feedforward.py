"""Gravity and buoyancy feed-forward of one arm's joint controller, and the integrator
state that starts the arm at static equilibrium: one implementation for the monolithic
controller and the joint controller FMU, on the physics package's
``static_joint_torques`` (the inverse dynamics at rest).

``GravityFeedforward(model, k).torque(Q, q_arm)`` is the (L,) torque that holds arm k
at q_arm against gravity and buoyancy with the vehicle at attitude Q (quaternion, w x y
z) at rest in still water; the joint PID adds it before saturation:

    tau_k = sat(K_P e_k + K_I I_k + K_D e'_k + tau_g(Q_k, q_k), +-effort_limit)

It leaves out what moves: the vehicle's acceleration, the arm's own velocity terms,
damping and added-mass forces of the motion. A payload the arm carries is included from
its pick-up to its release (``carrying``, on by default; ``payload.feedforward: false``
leaves it out).

``equilibrium_integral(ki, tau_static, feedforward)``: with feed-forward the static
torque is already supplied (I_0 = 0); without it the integrator starts at
I_0 = tau_static / K_I, so that the first torque, with e_0 = 0 and e'_0 = 0, is exactly
tau_static. A joint with K_I = 0 and a nonzero static torque cannot be held that way.
"""
from __future__ import annotations

import numpy as np

from uvmms_physics import create_data, static_joint_torques

__all__ = ["GravityFeedforward", "equilibrium_integral", "FEEDFORWARDS", "STARTS"]

FEEDFORWARDS = ("none", "gravity")  # scenario file: arms.<arm>.feedforward
STARTS = ("rest", "equilibrium")  # scenario file: arms.<arm>.start


class GravityFeedforward:
    """``carrying``: the model with a carried payload merged into this arm's last link
    (``uvmms_physics.payload.merged_last_link``), used while ``carried`` is True: the
    static torques then hold the payload's weight and buoyancy too (from the pick-up on;
    ``payload_feedforward``)."""

    def __init__(self, model, arm: int, carrying=None, carried: bool = False):
        self.model = model
        self.data = create_data(model)
        self.slice = model.arm_slice(arm)
        self._q = np.zeros(model.nq)  # the other arms' joints do not enter arm k's torques
        self.carrying = carrying
        self._data_c = None if carrying is None else create_data(carrying)
        self.carried = bool(carried)

    def torque(self, Q, q_arm) -> np.ndarray:
        """(L,) N m (or N), the static joint torques of this arm (with the payload while carried)."""
        self._q[self.slice] = q_arm
        if self.carried and self.carrying is not None:
            m, d = self.carrying, self._data_c
        else:
            m, d = self.model, self.data
        return static_joint_torques(m, d, np.asarray(Q, dtype=float), self._q)[self.slice]


def payload_feedforward(model, payload) -> object:
    """The model with ``payload`` (a ``PayloadSpec``) merged into its arm's last link at its
    port: what the carrying arm's feed-forward uses while it is carried."""
    from uvmms_physics import build_model
    from uvmms_physics.payload import merged_last_link

    return build_model(merged_last_link(model.spec, payload.arm, payload.body, payload.port(model)[1:]))


def equilibrium_integral(ki, tau_static, feedforward: bool) -> tuple[np.ndarray, list[int]]:
    """(I_0 (L,), indices of joints that cannot be held: K_I = 0, tau_static != 0)."""
    ki = np.asarray(ki, dtype=float)
    tau = np.asarray(tau_static, dtype=float)
    if feedforward:
        return np.zeros_like(ki), []
    bad = [j for j in range(ki.size) if ki[j] == 0.0 and tau[j] != 0.0]
    I0 = np.divide(tau, ki, out=np.zeros_like(ki), where=ki != 0.0)
    return I0, bad
