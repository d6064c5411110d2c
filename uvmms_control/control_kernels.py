"""Compiled control laws: the joint PID's torque and integrator step (``JointPID`` calls
them, so the controller FMUs and the monolithic reference run one implementation). The
arithmetic is that of the numpy expressions they replaced, term for term (the same bits).

The vehicle PD with the pseudo-inverse allocation (``vehicle_pd_pinv``, what the
controller FMU and the monolithic reference call every sample) is compiled too, with its
matrix products as numba's ``@``: that goes through the same BLAS as numpy's, and gives
its bits (a compiled loop would not, and scenario 6.4's free-swinging arms amplify a
last-bit change over 20 s); ``VehiclePD._law`` stays the numpy reference of it
(tests/test_control.py compares the two bit for bit).
"""
from __future__ import annotations

import math

import numpy as np

from uvmms_physics._jit import njit

_TWO_PI = 2.0 * math.pi  # as uvmms_control.references


@njit(inline="always")
def _pid_torque(kp, ki, kd, integral, limit, q, qd, q_ref, qd_ref, tau_ff, with_ff, out):
    """out = sat(K_P e + K_I I + K_D (qd_ref - qd) [+ tau_ff], +-limit), e = q_ref - q."""
    for j in range(out.shape[0]):
        t = kp[j] * (q_ref[j] - q[j]) + ki[j] * integral[j] + kd[j] * (qd_ref[j] - qd[j])
        if with_ff:
            t = t + tau_ff[j]
        out[j] = min(max(t, -limit[j]), limit[j])


@njit(inline="always")
def _pid_advance(integral, q, q_ref, dt):
    """I += (q_ref - q) dt, in place."""
    for j in range(integral.shape[0]):
        integral[j] = integral[j] + (q_ref[j] - q[j]) * dt


@njit
def pid_torque(kp, ki, kd, integral, limit, q, qd, q_ref, qd_ref, tau_ff, with_ff, out):
    """``_pid_torque`` from Python."""
    _pid_torque(kp, ki, kd, integral, limit, q, qd, q_ref, qd_ref, tau_ff, with_ff, out)


@njit
def pid_advance(integral, q, q_ref, dt):
    """``_pid_advance`` from Python."""
    _pid_advance(integral, q, q_ref, dt)


@njit
def pid_step(kp, ki, kd, integral, limit, q, qd, q_ref, qd_ref, tau_ff, with_ff, dt, out):
    """One sample in one call: the torque from I_k into out, then I_{k+1} = I_k + e_k dt."""
    _pid_torque(kp, ki, kd, integral, limit, q, qd, q_ref, qd_ref, tau_ff, with_ff, out)
    _pid_advance(integral, q, q_ref, dt)


@njit
def vehicle_pd_pinv(Q, p, nu, ref, dref, kp, kd, mask, T_pinv, u_min, u_max, T, z, u, residual):
    """``VehiclePD.thrust_and_residual`` with the pseudo-inverse allocation in one call, the
    same arithmetic as its numpy (``rot_from_quat``, ``euler_rate_matrix``, ``angle_error``,
    ``_law``, ``PseudoInverseAllocation.allocate``) operation for operation; the matrix
    products go through the same BLAS as numpy's (numba's ``@``). Writes z = T^+ w_b, the
    thrust u = sat(z) and the residual T u - w_b."""
    w, x, y, zq = Q[0], Q[1], Q[2], Q[3]
    R = np.empty((3, 3))
    R[0, 0], R[0, 1], R[0, 2] = 1 - 2 * (y * y + zq * zq), 2 * (x * y - w * zq), 2 * (x * zq + w * y)
    R[1, 0], R[1, 1], R[1, 2] = 2 * (x * y + w * zq), 1 - 2 * (x * x + zq * zq), 2 * (y * zq - w * x)
    R[2, 0], R[2, 1], R[2, 2] = 2 * (x * zq - w * y), 2 * (y * zq + w * x), 1 - 2 * (x * x + y * y)
    rpy = np.empty(3)
    rpy[0] = math.atan2(R[2, 1], R[2, 2])
    rpy[1] = -math.asin(min(1.0, max(-1.0, R[2, 0])))
    rpy[2] = math.atan2(R[1, 0], R[0, 0])
    sf, cf = math.sin(rpy[0]), math.cos(rpy[0])
    ct, tt = math.cos(rpy[1]), math.tan(rpy[1])
    Tt = np.empty((3, 3))
    Tt[0, 0], Tt[0, 1], Tt[0, 2] = 1.0, sf * tt, cf * tt
    Tt[1, 0], Tt[1, 1], Tt[1, 2] = 0.0, cf, -sf
    Tt[2, 0], Tt[2, 1], Tt[2, 2] = 0.0, sf / ct, cf / ct
    e = np.empty(6)
    ed = np.empty(6)
    for i in range(3):
        e[i] = ref[i] - p[i]
        a = np.fmod(ref[3 + i] - rpy[i] + math.pi, _TWO_PI)  # angle_error: wrapped to (-pi, pi]
        if a <= 0.0:
            a += _TWO_PI
        e[3 + i] = a - math.pi
    Rv = R @ nu[3:]
    Tw = Tt @ nu[:3]
    for i in range(3):
        ed[i] = dref[i] - Rv[i]
        ed[3 + i] = dref[3 + i] - Tw[i]
    wn = np.empty(6)
    for i in range(6):
        wn[i] = mask[i] * (kp[i] * e[i] + kd[i] * ed[i])
    wb = np.empty(6)
    wb[:3] = R.T @ wn[:3]
    wb[3:] = Tt.T @ wn[3:]
    z[:] = T_pinv @ wb
    u[:] = np.minimum(np.maximum(z, u_min), u_max)
    Tu = T @ u
    for i in range(6):
        residual[i] = Tu[i] - wb[i]
