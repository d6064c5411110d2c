"""Capture and release of a payload as impulsive events of the whole system.

A capture is an inelastic impact at the port frame C of arm k (the payload's body frame
while carried): in one instant the payload (spatial inertia I_p = I_RB + M_A, C axes)
takes C's twist, and the system (vehicle, arms) takes the opposite impulse at C. With
the system's generalised velocity u = [nu; qd], its mass matrix M(q) (6+nq square, wet,
``mass_matrix``) and the port Jacobian J_C(q) (v_C = J_C u, C axes):

    M u+ = M u- + J_C^T P                    (system: impulse P at C)
    I_p v_C+ = h_p - P,   v_C+ = J_C u+       (payload: momentum h_p before, at C)

so, with the inverse operational-space inertia Phi = J_C M^-1 J_C^T at C,

    (1 + Phi I_p) v_C+ = v_C- + Phi h_p,      P = h_p - I_p v_C+,    u+ = u- + M^-1 J_C^T P.

Equivalently (M + J_C^T I_p J_C) u+ = M u- + J_C^T h_p: the merged system's generalised
momentum is the sum of the parts' (``tests/test_impulse.py`` checks the two against each
other). The total spatial momentum (world) is conserved exactly; the kinetic energy
lost is

    Delta T = 1/2 (v_p - v_C-)^T (I_p^-1 + Phi)^-1 (v_p - v_C-) >= 0,   v_p = I_p^-1 h_p,

zero only when the payload already moved with C. A release is no impact: u and the
payload's twist are continuous (v_p+ = v_C), so momentum and energy are conserved.

The payload's momentum h_p is its world momentum (about the world origin) expressed at
the carried pose of C: a capture within the grasp tolerance moves the payload by that
small offset at the instant of capture and keeps the world momentum exactly.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from . import spatial
from .dynamics import create_data, forward_kinematics, kinetic_energy, mass_matrix, momentum
from .layout import SL_NU, SL_P, SL_Q, sl_q, sl_qd


@dataclasses.dataclass(frozen=True)
class Capture:
    """One capture: the whole-system state after it and its bookkeeping.

    x: (13+2nq,) whole-system state after the impact (velocities jumped, poses kept).
    v_C: (6,) the payload's (= C's) twist after it, C axes.
    impulse: (6,) P, the impulse the payload exerts on the system at C [N.m.s; N.s], C axes
        (the payload's momentum change is -P).
    energy_before, energy_after, energy_lost: J (system + payload; lost >= 0).
    du: (6+nq,) the jump of [nu; qd]."""

    x: np.ndarray
    v_C: np.ndarray
    impulse: np.ndarray
    energy_before: float
    energy_after: float
    energy_lost: float
    du: np.ndarray


def port_pose(model, x, arm: int, port, data=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(p_C (3) world, R_C (3,3) C to world, v_C (6) C axes) of port frame C = (position
    (3) m, rpy (3) rad) on arm ``arm``'s last link, at whole-system state x (eqs. 15-24)."""
    d = create_data(model) if data is None else data
    nq = model.nq
    forward_kinematics(model, d, x[SL_P], x[SL_Q], x[SL_NU], x[sl_q(nq)], x[sl_qd(nq)])
    i = int(model.arm_hi[arm]) - 1
    R = spatial.rot_from_rpy(*port[1])
    pos = np.asarray(port[0], float)
    X = spatial.motion_transform(spatial.homogeneous(R, pos))  # link -> C
    return d.pw[i] + d.Rw[i] @ pos, d.Rw[i] @ R, X @ d.v[i]


def port_jacobian(model, x, arm: int, port) -> np.ndarray:
    """(6, 6+nq) J_C with v_C = J_C [nu; qd] (C axes) at the poses of x: C's twist for
    each unit generalised velocity (the twists are linear in the velocities)."""
    nq = model.nq
    n = 6 + nq
    J = np.zeros((6, n))
    xe = x.copy()
    d = create_data(model)
    for j in range(n):
        xe[SL_NU] = 0.0
        xe[sl_qd(nq)] = 0.0
        if j < 6:
            xe[SL_NU.start + j] = 1.0
        else:
            xe[sl_qd(nq).start + j - 6] = 1.0
        J[:, j] = port_pose(model, xe, arm, port, d)[2]
    return J


def body_momentum_world(I, p, R, v) -> np.ndarray:
    """[angular about the world origin; linear] (world axes) of a body with spatial
    inertia I (6,6) and twist v (6) in its frame at (p, R)."""
    h = I @ v
    lin = R @ h[3:]
    return np.r_[R @ h[:3] + np.cross(p, lin), lin]


def world_to_frame_momentum(h_world, p, R) -> np.ndarray:
    """A world momentum (about the origin, world axes) expressed at frame (p, R) in its axes."""
    lin = h_world[3:]
    return np.r_[R.T @ (h_world[:3] - np.cross(p, lin)), R.T @ lin]


def system_energy_momentum(model, x) -> tuple[float, np.ndarray]:
    """(kinetic energy J, spatial momentum (6) world) of the system (no payload) at x."""
    d = create_data(model)
    nq = model.nq
    args = (x[SL_P], x[SL_Q], x[SL_NU], x[sl_q(nq)], x[sl_qd(nq)])
    return kinetic_energy(model, d, *args), momentum(model, d, *args)


def capture(model, x, arm: int, port, I_p, x_p) -> Capture:
    """The inelastic capture of a free payload (state x_p = [p, Q, nu] (13), spatial
    inertia I_p (6,6) in its body frame) at port ``port`` = (position, rpy) of arm
    ``arm``'s last link, the system (``model``, without the payload) at x. The payload
    ends at the carried pose of C (the offset within the grasp tolerance), its world
    momentum kept."""
    nq = model.nq
    d = create_data(model)
    I_p = np.asarray(I_p, float)
    pC, RC, vC_minus = port_pose(model, x, arm, port)
    R_p = spatial.quat_to_rot(x_p[SL_Q] / np.linalg.norm(x_p[SL_Q]))
    h_world = body_momentum_world(I_p, x_p[SL_P], R_p, x_p[SL_NU])
    h_p = world_to_frame_momentum(h_world, pC, RC)  # at the carried pose of C, C axes
    M = mass_matrix(model, d, x[SL_Q], x[sl_q(nq)])
    J = port_jacobian(model, x, arm, port)
    u = np.r_[x[SL_NU], x[sl_qd(nq)]]
    MinvJT = np.linalg.solve(M, J.T)  # (6+nq, 6)
    Phi = J @ MinvJT  # inverse operational-space inertia at C
    vC_plus = np.linalg.solve(np.eye(6) + Phi @ I_p, vC_minus + Phi @ h_p)
    P = h_p - I_p @ vC_plus
    du = MinvJT @ P
    x_plus = x.copy()
    x_plus[SL_NU] = u[:6] + du[:6]
    x_plus[sl_qd(nq)] = u[6:] + du[6:]
    E_before = kinetic_energy(model, d, x[SL_P], x[SL_Q], x[SL_NU], x[sl_q(nq)], x[sl_qd(nq)]) \
        + 0.5 * float(x_p[SL_NU] @ I_p @ x_p[SL_NU])
    E_after = kinetic_energy(model, d, x_plus[SL_P], x_plus[SL_Q], x_plus[SL_NU], x_plus[sl_q(nq)],
                             x_plus[sl_qd(nq)]) + 0.5 * float(vC_plus @ I_p @ vC_plus)
    return Capture(x=x_plus, v_C=vC_plus, impulse=P, energy_before=E_before, energy_after=E_after,
                   energy_lost=E_before - E_after, du=du)


def release_state(model, x, arm: int, port) -> np.ndarray:
    """(13,) [p, Q, nu] of a payload released from port ``port`` of arm ``arm`` at x: C's
    pose and twist (no impulse; the system's velocities are continuous)."""
    pC, RC, vC = port_pose(model, x, arm, port)
    return np.r_[pC, spatial.rot_to_quat(RC), vC]


def joint_names(model) -> list[str]:
    """``<arm>.q_<l>`` of every joint, in the order of qd in the state."""
    return [f"{a.name}.q_{l}" for a in model.spec.arms for l in range(1, len(a.joints) + 1)]
