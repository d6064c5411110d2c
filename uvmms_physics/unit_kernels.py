"""Compiled kernels of the intermediate approach's units (paper Section 5.2, Figure 8).

Vehicle unit: state [p, Q, nu] (13). It receives, per attachment port k, the arm's
articulated inertia M_a,k and bias wrench b_k (both at A_k, A_k axes), so that it solves
the exact coupled equation (M_0 + sum X_k^T M_a,k X_k) nu_dot = F - sum X_k^T b_k
("articulated" coupling), or, for demonstration only, the arms' reaction wrenches
("wrench" coupling: M_0 nu_dot = F + sum X_k^T w_k, the naive exchange that diverges).

Arm unit: state [q, qd] (2L). It receives the motion of its attachment frame: twist vA,
spatial acceleration aA (A axes) and attitude QA (quaternion, world-from-A).

Inputs that come from another unit are linear in time over a step: value at the step's
start plus rate * s (rate 0: zero-order hold). Each step runs n_sub classical RK4 steps.
"""
from __future__ import annotations

import numpy as np

from ._jit import njit
from .kernels import (_bias_force, _mtv_add, _mv, _xtix_add, arm_backward, arm_forward,
                      arm_forward_kinematics, fluid_wrench, pose_rate, quat_to_rot)

ARTICULATED, WRENCH = 0, 1


@njit
def vehicle_derivative(I0, mass0, m_f0, r_g0, r_b0, d0, D0, g, XA, fixed, mode, x, w_thr, v_f, a_f,
                       Ma, b, w_react, R, fext0, M, nu_dot, xdot):
    """xdot (13) of the vehicle unit; also writes R (world-from-vehicle), M and nu_dot."""
    Q = x[3:7]
    nu = x[7:13]
    quat_to_rot(Q, R)
    fluid_wrench(R, nu, mass0, m_f0, r_g0, r_b0, d0, D0, g, v_f, a_f, fext0)
    for r in range(6):
        fext0[r] += w_thr[r]
    rhs = np.empty(6)
    _bias_force(I0, nu, fext0, rhs)  # v x* I v - f_ext
    for r in range(6):
        rhs[r] = -rhs[r]
        for s in range(6):
            M[r, s] = I0[r, s]
    K = XA.shape[0]
    if mode == ARTICULATED:
        nb = np.zeros(6)
        for k in range(K):
            _xtix_add(XA[k], Ma[k], M)  # Schur complement: M_0 + sum X^T M_a X
            _mtv_add(XA[k], b[k], nb)
        for r in range(6):
            rhs[r] -= nb[r]
    else:
        for k in range(K):
            _mtv_add(XA[k], w_react[k], rhs)  # reactions of the arms on the vehicle
    if fixed:
        for r in range(13):
            xdot[r] = 0.0
        for r in range(6):
            nu_dot[r] = 0.0
        return
    sol = np.linalg.solve(M, rhs)
    for r in range(6):
        nu_dot[r] = sol[r]
    pose_rate(R, Q, nu, xdot)
    for r in range(6):
        xdot[7 + r] = sol[r]


# RK4 stage times within a substep, in units of h: the inputs are interpolated to these,
# and stage k+1 is evaluated at x + node[k+1] h k_k
_RK4_NODE = np.array([0.0, 0.5, 0.5, 1.0])


@njit
def _interp(v0, rate, s, out):
    for i in range(v0.shape[0]):
        out[i] = v0[i] + rate[i] * s


@njit
def vehicle_rk4(I0, mass0, m_f0, r_g0, r_b0, d0, D0, g, XA, fixed, mode, x, H, n_sub, w_thr, v_f, a_f,
                Ma0, Ma_rate, b0, b_rate, w0, w_rate, R, fext0, M, nu_dot):
    """Advance the vehicle state x (13) in place over H with n_sub RK4 steps."""
    K = XA.shape[0]
    Ma = np.empty((K, 6, 6))
    bb = np.empty((K, 6))
    ww = np.empty((K, 6))
    kk = np.empty((4, 13))  # the four RK4 slopes
    xs = np.empty(13)
    h = H / n_sub
    for j in range(n_sub):
        for stage in range(4):
            s = j * h + _RK4_NODE[stage] * h
            for k in range(K):
                for r in range(6):
                    bb[k, r] = b0[k, r] + b_rate[k, r] * s
                    ww[k, r] = w0[k, r] + w_rate[k, r] * s
                    for c in range(6):
                        Ma[k, r, c] = Ma0[k, r, c] + Ma_rate[k, r, c] * s
            xin = x if stage == 0 else xs
            vehicle_derivative(I0, mass0, m_f0, r_g0, r_b0, d0, D0, g, XA, fixed, mode, xin, w_thr, v_f, a_f,
                               Ma, bb, ww, R, fext0, M, nu_dot, kk[stage])
            if stage < 3:
                for i in range(13):
                    xs[i] = x[i] + _RK4_NODE[stage + 1] * h * kk[stage, i]
        for i in range(13):
            x[i] += h / 6.0 * (kk[0, i] + 2.0 * kk[1, i] + 2.0 * kk[2, i] + kk[3, i])
        nrm = np.sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6])
        for i in range(3, 7):
            x[i] /= nrm


@njit
def arm_derivative(lo, hi, jtype, Etree, rtree, I, mass, m_f, r_g, r_b, d_lin, D_ang, r_ee, x, vA, aA, QA, pAw,
                   tau, fee, g, v_f, a_f, Xup, Rw, pw, v, c, fext, IA, pA, U, Dinv, u, a, f, Ma, b, qdd, xdot):
    """xdot (2L) of one arm on its moving base (Algorithm 4, solved for qdd by the
    articulated-body passes); also writes Ma, b and the joint wrenches f."""
    L = hi - lo
    RA = np.empty((3, 3))
    Qn = np.empty(4)
    nrm = np.sqrt(QA[0] * QA[0] + QA[1] * QA[1] + QA[2] * QA[2] + QA[3] * QA[3])
    for i in range(4):
        Qn[i] = QA[i] / nrm
    quat_to_rot(Qn, RA)
    q = x[0:L]
    qd = x[L:2 * L]
    arm_forward_kinematics(lo, hi, jtype, Etree, rtree, mass, m_f, r_g, r_b, d_lin, D_ang, r_ee, q, qd, RA, pAw,
                           vA, fee, g, v_f, a_f, True, Xup, Rw, pw, v, c, fext)
    arm_backward(lo, hi, jtype, I, tau, Xup, v, c, fext, IA, pA, U, Dinv, u, Ma, b)
    arm_forward(lo, hi, jtype, aA, Xup, c, IA, pA, U, Dinv, u, a, f, qdd)
    for i in range(L):
        xdot[i] = qd[i]
        xdot[L + i] = qdd[i]


@njit
def arm_rk4(lo, hi, jtype, Etree, rtree, I, mass, m_f, r_g, r_b, d_lin, D_ang, r_ee, x, H, n_sub,
            vA0, vA_rate, aA0, aA_rate, QA0, QA_rate, pAw, tau, fee, g, v_f, a_f,
            Xup, Rw, pw, v, c, fext, IA, pA, U, Dinv, u, a, f, Ma, b, qdd):
    """Advance the arm state x (2L) in place over H with n_sub RK4 steps."""
    n = x.shape[0]
    vA = np.empty(6)
    aA = np.empty(6)
    QA = np.empty(4)
    kk = np.empty((4, n))  # the four RK4 slopes
    xs = np.empty(n)
    h = H / n_sub
    for j in range(n_sub):
        for stage in range(4):
            s = j * h + _RK4_NODE[stage] * h
            _interp(vA0, vA_rate, s, vA)
            _interp(aA0, aA_rate, s, aA)
            _interp(QA0, QA_rate, s, QA)
            xin = x if stage == 0 else xs
            arm_derivative(lo, hi, jtype, Etree, rtree, I, mass, m_f, r_g, r_b, d_lin, D_ang, r_ee, xin, vA, aA,
                           QA, pAw, tau, fee, g, v_f, a_f, Xup, Rw, pw, v, c, fext, IA, pA, U, Dinv, u, a, f,
                           Ma, b, qdd, kk[stage])
            if stage < 3:
                for i in range(n):
                    xs[i] = x[i] + _RK4_NODE[stage + 1] * h * kk[stage, i]
        for i in range(n):
            x[i] += h / 6.0 * (kk[0, i] + 2.0 * kk[1, i] + 2.0 * kk[2, i] + kk[3, i])
