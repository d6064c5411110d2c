"""What an ideal sensor at a point of the vehicle sees, from the vehicle's motion.

Conventions (docs/sensors.md): world frame NED (z down, gravity +g along z), vehicle axes
forward-right-down at O_0; R (3, 3) vehicle axes to world; the body twist nu = [omega; v]
(rad/s; m/s) of O_0 in vehicle axes and its time derivative nu_dot = [omega_dot; v_dot]
(the derivative of the body-axes components, as the vehicle unit outputs it). A sensor
sits at r (m, vehicle axes, from O_0) with axes R_vs (sensor to vehicle).

Specific force (what an accelerometer measures): the point's inertial acceleration minus
gravity, f = a_r - g. With a_O = v_dot + omega x v (the acceleration of O_0, vehicle axes)

    a_r = a_O + omega_dot x r + omega x (omega x r),   f = a_r - R^T [0, 0, g]

so a vehicle at rest and level reads f = (0, 0, -g): the accelerometer is pushed up
(against +z down) by the support it rests on.
Every function takes arrays with a leading sample axis N.
"""
from __future__ import annotations

import numpy as np


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(N, 3) row-wise a x b of (N, 3) arrays (numpy's cross is slow for small N)."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def rows_times(x: np.ndarray, M: np.ndarray) -> np.ndarray:
    """(..., k) x @ M for x (..., n) and M (n, k), summed term by term: each row's bits do
    not depend on how many rows there are (BLAS's products do), so a sensor measured one
    sample at a time and a whole record at once agree exactly."""
    out = x[..., 0, None] * M[0]
    for j in range(1, M.shape[0]):
        out = out + x[..., j, None] * M[j]
    return out


def specific_force(R: np.ndarray, nu: np.ndarray, nu_dot: np.ndarray, r: np.ndarray, g: float) -> np.ndarray:
    """(N, 3) m/s^2 specific force at r, vehicle axes. R (N,3,3), nu and nu_dot (N,6), r (3,)."""
    w, v = nu[:, :3], nu[:, 3:]
    wd, vd = nu_dot[:, :3], nu_dot[:, 3:]
    r = np.broadcast_to(np.asarray(r, float), w.shape)
    a = vd + cross(w, v) + cross(wd, r) + cross(w, cross(w, r))
    return a - g * R[:, 2, :]  # R^T [0, 0, g] = g * (third row of R)


def point_velocity(nu: np.ndarray, r: np.ndarray) -> np.ndarray:
    """(N, 3) m/s velocity of the point r over ground (the world), vehicle axes: v + omega x r."""
    return nu[:, 3:] + cross(nu[:, :3], np.broadcast_to(np.asarray(r, float), nu[:, :3].shape))


def point_position(p: np.ndarray, R: np.ndarray, r: np.ndarray) -> np.ndarray:
    """(N, 3) m world position of the point r: p + R r."""
    r = np.asarray(r, float)
    return p + R[..., 0] * r[0] + R[..., 1] * r[1] + R[..., 2] * r[2]  # R r, term by term (rows_times)


def to_sensor(R_vs: np.ndarray, x: np.ndarray) -> np.ndarray:
    """(N, 3) vectors in vehicle axes turned into sensor axes: R_vs^T x."""
    return rows_times(x, R_vs)


def rot_from_quat(Q: np.ndarray) -> np.ndarray:
    """(N, 3, 3) rotation matrices of unit quaternions (N, 4) (w, x, y, z), body to world."""
    Q = np.asarray(Q, float)
    w, x, y, z = Q[:, 0], Q[:, 1], Q[:, 2], Q[:, 3]
    R = np.empty((len(Q), 3, 3))
    R[:, 0, 0] = 1 - 2 * (y * y + z * z)
    R[:, 0, 1] = 2 * (x * y - w * z)
    R[:, 0, 2] = 2 * (x * z + w * y)
    R[:, 1, 0] = 2 * (x * y + w * z)
    R[:, 1, 1] = 1 - 2 * (x * x + z * z)
    R[:, 1, 2] = 2 * (y * z - w * x)
    R[:, 2, 0] = 2 * (x * z - w * y)
    R[:, 2, 1] = 2 * (y * z + w * x)
    R[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def link_motion(model, data, m) -> dict:
    """Every body's motion from the vehicle's and the joints' (``models.Motion`` m with q, qd
    and, when m.nu_dot is given, qdd): the forward recursion (eqs. 15, 22-26;
    ``dynamics.forward_kinematics``) per sample. Returns arrays over (N, nb): "p" (m, world)
    and "R" (world-from-body) of each O_l, "twist" [omega_l; v_l] (body axes, at O_l) and
    "nu_dot" [alpha_l; a_l - omega_l x v_l] (None without m.nu_dot), a_l the classical
    acceleration of O_l, so that ``specific_force`` of a body's motion is right at its points
    (the joints' motion, qdd included, in it)."""
    from uvmms_physics.dynamics import forward_kinematics
    from uvmms_physics import spatial

    N, nb, nq = len(m.p), model.nb, model.nq
    if m.q is None or m.qd is None or (m.nu_dot is not None and m.qdd is None):
        raise ValueError("a sensor on a link needs the joints' q, qd (and qdd for an IMU)")
    out = {"p": np.empty((N, nb, 3)), "R": np.empty((N, nb, 3, 3)), "twist": np.empty((N, nb, 6)),
           "nu_dot": None if m.nu_dot is None else np.empty((N, nb, 6))}
    zq = np.zeros(nq)
    for n in range(N):
        Q = spatial.rot_to_quat(m.R[n])
        acc = m.nu_dot is not None
        k = forward_kinematics(model, data, m.p[n], Q, m.nu[n], m.q[n], m.qd[n], m.nu_dot[n] if acc else None,
                               m.qdd[n] if acc else zq)
        out["p"][n], out["R"][n], out["twist"][n] = k.p, k.R, k.twist
        if acc:
            w, v = k.twist[:, :3], k.twist[:, 3:]
            out["nu_dot"][n, :, :3] = k.acceleration[:, :3]
            out["nu_dot"][n, :, 3:] = k.acceleration[:, 3:] - cross(w, v)
    return out


def joint_wrenches(model, data, m, f_ee=None, fluid_velocity=None, fluid_acceleration=None) -> np.ndarray:
    """(N, nb, 6) the wrench [n; f] through every joint onto its body, at O_l in body axes
    (eq. 30, the Newton-Euler backward recursion; ``dynamics.inverse_dynamics``) of the
    motion m (vehicle p, R, nu, nu_dot; the joints' q, qd, qdd), with the end-effector loads
    f_ee (K, 6) and the fluid's velocity and acceleration (the model's current when None)."""
    from uvmms_physics.dynamics import inverse_dynamics
    from uvmms_physics import spatial

    if m.q is None or m.qd is None or m.qdd is None or m.nu_dot is None:
        raise ValueError("a joint's force/torque sensor needs the joints' q, qd, qdd and the vehicle's nu_dot")
    out = np.empty((len(m.p), model.nb, 6))
    for n in range(len(m.p)):
        r = inverse_dynamics(model, data, m.p[n], spatial.rot_to_quat(m.R[n]), m.nu[n], m.q[n], m.qd[n],
                             m.nu_dot[n], m.qdd[n], f_ee, fluid_velocity, fluid_acceleration)
        out[n] = r.f
    return out
