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
    return p + R @ np.asarray(r, float)


def to_sensor(R_vs: np.ndarray, x: np.ndarray) -> np.ndarray:
    """(N, 3) vectors in vehicle axes turned into sensor axes: R_vs^T x."""
    return x @ R_vs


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
