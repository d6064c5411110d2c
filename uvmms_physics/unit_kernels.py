"""Compiled kernels of the intermediate approach's units (paper Section 5.2, Figure 8).

Vehicle unit: state [p, Q, nu] (13). It receives, per attachment port k, the arm's
articulated inertia M_a,k and bias wrench b_k (both at A_k, A_k axes), so that it solves
the exact coupled equation (M_0 + sum X_k^T M_a,k X_k) nu_dot = F - sum X_k^T b_k
("articulated" coupling), or, for demonstration only, the arms' reaction wrenches
("wrench" coupling: M_0 nu_dot = F + sum X_k^T w_k, the naive exchange that diverges).

Arm unit: state [q, qd] (2L). It receives the motion of its attachment frame: twist vA,
spatial acceleration aA (A axes) and attitude QA (quaternion, world-from-A).

Inputs that come from another unit are linear in time over a step: value at the step's
start plus rate * s (rate 0: zero-order hold); so is the fluid velocity, v_f + a_f s.
Each step runs n_sub classical RK4 steps. The model and workspace are ``layout.KModel`` /
``KData``, packed from Python (``Model.kernel``, ``Data.kernel``; see ``layout``): the vehicle unit's model has the
vehicle only (body 0) and takes its ports' transforms XA separately; an arm unit's model
has its one arm (k = 0).
"""
from __future__ import annotations

import numpy as np

from ._jit import literal_unroll, njit
from .kernels import (RK4_NODE, _bias_force, _mv, _mtv_add, _xtix_add, arm_backward_init, arm_backward_pass_ws,
                      arm_forward, arm_forward_kinematics, fluid_at, fluid_wrench, joint_passive_forces, pose_rate,
                      quat_to_rot)
from .hydro import fossen_wrench
from .layout import (HYDRO_FOSSEN, X_NU, X_Q, table_field1, table_field2, table_field3, unpack_data,
                     unpack_model)

ARTICULATED, WRENCH = 0, 1


@njit
def body_bias(m, R, nu, w_ext, v_f, a_f, fext0, bias):
    """bias = v x* (I_vp v) - f_ext of body 0 (a free body: the vehicle, a released
    payload): f_ext its fluid and restoring wrench (written to fext0) plus w_ext. The body
    then obeys I nu_dot + bias = (wrenches of its children); carried at a port, bias is
    the b of its (M_a = I, b) (the parent exerts I a + b on it)."""
    if m.hydro[0] == HYDRO_FOSSEN:
        # X_R[0], d_q[0]: the body's P quadratic damping terms (6P rows, hydro.quadratic_parts)
        fossen_wrench(m.M_A[0], m.D_l[0], m.X_R[0], m.d_q[0], R, nu, m.mass[0], m.m_f[0], m.r_g[0], m.r_b[0],
                      m.gravity, v_f, a_f, fext0)
    else:
        fluid_wrench(R, nu, m.mass[0], m.m_f[0], m.r_g[0], m.r_b[0], m.d_lin[0], m.D_ang[0], m.gravity, v_f, a_f,
                     fext0)
    for r in range(6):
        fext0[r] += w_ext[r]
    _bias_force(m.I_vp[0], nu, fext0, bias)  # v x* I v - f_ext


@njit
def body_bias_t(mt, R, nu, w_ext, v_f, a_f, fext0, bias):
    """``body_bias`` from Python."""
    body_bias(unpack_model(mt), R, nu, w_ext, v_f, a_f, fext0, bias)


@njit
def vehicle_derivative(m, XA, mode, x, w_thr, v_f, a_f, Ma, b, w_react, R, fext0, M, nu_dot, xdot):
    """xdot (13) of the vehicle unit; also writes R (world-from-vehicle), M and nu_dot."""
    Q = x[X_Q:X_Q + 4]
    nu = x[X_NU:X_NU + 6]
    quat_to_rot(Q, R)
    rhs = np.empty(6)
    body_bias(m, R, nu, w_thr, v_f, a_f, fext0, rhs)
    I0 = m.I[0]
    for r in range(6):
        rhs[r] = -rhs[r]
        for s in range(6):
            M[r, s] = I0[r, s]
    K = XA.shape[0]
    if mode == ARTICULATED:
        nb = np.zeros(6)
        T = np.empty((6, 6))
        for k in range(K):
            _xtix_add(XA[k], Ma[k], M, T)  # Schur complement: M_0 + sum X^T M_a X
            _mtv_add(XA[k], b[k], nb)
        for r in range(6):
            rhs[r] -= nb[r]
    else:
        for k in range(K):
            _mtv_add(XA[k], w_react[k], rhs)  # reactions of the arms on the vehicle
    if m.fixed_base:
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
        xdot[X_NU + r] = sol[r]


@njit
def vehicle_derivative_t(mt, XA, mode, x, w_thr, v_f, a_f, Ma, b, w_react, R, fext0, M, nu_dot, xdot):
    """``vehicle_derivative`` from Python."""
    vehicle_derivative(unpack_model(mt), XA, mode, x, w_thr, v_f, a_f, Ma, b, w_react, R, fext0, M, nu_dot, xdot)


@njit
def vehicle_outputs(x, nu_dot, XA, Q_att, r_att, R, rpy, vA, aA, QA, pA):
    """The vehicle unit's outputs from its state and nu_dot in one call: R, roll-pitch-yaw
    (ZYX, eq. 12), and per port k the twist vA = X_k nu, acceleration aA = X_k nu_dot,
    attitude QA = Q (x) Q_att,k (Hamilton product) and origin pA = p + R r_k."""
    quat_to_rot(x[X_Q:X_Q + 4], R)
    rpy[0] = np.arctan2(R[2, 1], R[2, 2])
    rpy[1] = -np.arcsin(min(max(R[2, 0], -1.0), 1.0))
    rpy[2] = np.arctan2(R[1, 0], R[0, 0])
    w, v0, v1, v2 = x[3], x[4], x[5], x[6]
    for k in range(XA.shape[0]):
        for r in range(6):
            sv = 0.0
            sa = 0.0
            for c in range(6):
                sv += XA[k, r, c] * x[X_NU + c]
                sa += XA[k, r, c] * nu_dot[c]
            vA[k, r] = sv
            aA[k, r] = sa
        a0, a1, a2, a3 = Q_att[k, 0], Q_att[k, 1], Q_att[k, 2], Q_att[k, 3]
        QA[k, 0] = w * a0 - (a1 * v0 + a2 * v1 + a3 * v2)
        QA[k, 1] = w * a1 + a0 * v0 + v1 * a3 - v2 * a2
        QA[k, 2] = w * a2 + a0 * v1 + v2 * a1 - v0 * a3
        QA[k, 3] = w * a3 + a0 * v2 + v0 * a2 - v1 * a1
        for r in range(3):
            pA[k, r] = x[r] + R[r, 0] * r_att[k, 0] + R[r, 1] * r_att[k, 1] + R[r, 2] * r_att[k, 2]


@njit
def take_into(r, idx, out):
    """out.flat[i] = r[idx.flat[i]] (idx and out C-contiguous, of one shape)."""
    o, ix = out.reshape(-1), idx.reshape(-1)
    for i in range(ix.shape[0]):
        o[i] = r[ix[i]]


@njit
def vehicle_inputs(r, T, u_lo, vf_lo, af_lo, ma_idx, b_idx, w_idx, w_thr, v_f, a_f, Ma, b, w):
    """The vehicle unit's inputs from an FMU buffer r: w_thr = T(alpha) u (eq. 38; T's rows
    [F; M], the wrench [n; f]) from u = r[u_lo:], the fluid's v_f and a_f, and per port the
    arm's M_a (K,6,6 from its upper triangle), b and w (K,6) gathered by index."""
    n_thr = T.shape[1]
    for i in range(6):
        s = 0.0
        for j in range(n_thr):
            s += T[i, j] * r[u_lo + j]
        w_thr[(i + 3) % 6] = s
    for i in range(3):
        v_f[i] = r[vf_lo + i]
        a_f[i] = r[af_lo + i]
    take_into(r, ma_idx, Ma)
    take_into(r, b_idx, b)
    take_into(r, w_idx, w)


@njit
def vehicle_inputs_b(r, T, lo, gather, io, rates):
    """``vehicle_inputs`` and, with ``rates``, the rate inputs Ma_rate, b_rate, w_rate
    (``take_into``), in one call from Python (four dispatches of some fifteen arguments
    were a quarter of the vehicle FMU's step): lo = the buffer offsets of u, v_f, a_f;
    gather = the buffer indices of M_a (36 K, row-major (K,6,6)), b (6 K), w (6 K), then
    of their rates in the same layout; the unit's arrays by their address table ``io``
    (VEHICLE_IO), which must have passed ``check_vehicle_table``."""
    t = io
    Ma, b, w = table_field3(t, 5), table_field2(t, 7), table_field2(t, 9)
    K = Ma.shape[0]
    n = 48 * K
    vehicle_inputs(r, T, lo[0], lo[1], lo[2], gather[0:36 * K].reshape(K, 6, 6), gather[36 * K:42 * K].reshape(K, 6),
                   gather[42 * K:n].reshape(K, 6), table_field1(t, 2), table_field1(t, 3), table_field1(t, 4), Ma, b, w)
    if rates:
        take_into(r, gather[n:n + 36 * K].reshape(K, 6, 6), table_field3(t, 6))
        take_into(r, gather[n + 36 * K:n + 42 * K].reshape(K, 6), table_field2(t, 8))
        take_into(r, gather[n + 42 * K:2 * n].reshape(K, 6), table_field2(t, 10))


@njit
def vehicle_io(x, nu_dot, w_thr, XA, Q_att, r_att, R, rpy, vA, aA, QA, pA, out, pos):
    """``vehicle_outputs`` and then, into the FMU buffer ``out``: p, Q, nu (from x), rpy,
    nu_dot, w_thr at offsets pos[0..5] and each port's vA, aA, QA, pA at pos[6 + 4k + 0..3].
    False if nu_dot is not finite. That ``pos`` fits ``out`` is the caller's to check
    (``units.VehicleUnit`` does)."""
    vehicle_outputs(x, nu_dot, XA, Q_att, r_att, R, rpy, vA, aA, QA, pA)
    for i in range(3):
        out[pos[0] + i] = x[i]
    for i in range(4):
        out[pos[1] + i] = x[X_Q + i]
    for i in range(6):
        out[pos[2] + i] = x[X_NU + i]
    for i in range(3):
        out[pos[3] + i] = rpy[i]
    for i in range(6):
        out[pos[4] + i] = nu_dot[i]
        out[pos[5] + i] = w_thr[i]
    for k in range(XA.shape[0]):
        o = 6 + 4 * k
        for i in range(6):
            out[pos[o] + i] = vA[k, i]
            out[pos[o + 1] + i] = aA[k, i]
        for i in range(4):
            out[pos[o + 2] + i] = QA[k, i]
        for i in range(3):
            out[pos[o + 3] + i] = pA[k, i]
    return _all_finite(nu_dot)


# The arrays of the vehicle unit's address table (``layout.address_table``), in this order.
VEHICLE_IO = ("XA", "x", "w_thr", "v_f", "a_f", "Ma", "Ma_rate", "b", "b_rate", "w", "w_rate", "R", "fext", "M",
              "nu_dot", "memo", "xdot", "Q_att", "r_att", "rpy", "vA", "aA", "QA", "pA")


@njit(inline="always")
def _dims_are(t, j, a, b, c):
    return t[j, 1] == a and t[j, 2] == b and t[j, 3] == c


@njit
def check_vehicle_table(t):
    """Raise ValueError unless the address table ``t`` has the rows of VEHICLE_IO with the
    shapes of one vehicle unit (K ports, K from XA's rows): a wrongly sized array, or a
    table of another unit, is refused before anything is read through it."""
    if t.shape[0] != 24 or t.shape[1] != 4:
        raise ValueError("vehicle unit kernel: the address table must have the 24 rows of VEHICLE_IO")
    K = t[0, 1]
    ok = (_dims_are(t, 0, K, 6, 6) and _dims_are(t, 1, 13, 1, 1) and _dims_are(t, 2, 6, 1, 1)
          and _dims_are(t, 3, 3, 1, 1) and _dims_are(t, 4, 3, 1, 1) and _dims_are(t, 5, K, 6, 6)
          and _dims_are(t, 6, K, 6, 6) and _dims_are(t, 7, K, 6, 1) and _dims_are(t, 8, K, 6, 1)
          and _dims_are(t, 9, K, 6, 1) and _dims_are(t, 10, K, 6, 1) and _dims_are(t, 11, 3, 3, 1)
          and _dims_are(t, 12, 6, 1, 1) and _dims_are(t, 13, 6, 6, 1) and _dims_are(t, 14, 6, 1, 1)
          and _dims_are(t, 15, 1 + (13 + 6 + 3 + 3 + 48 * K) + 13, 1, 1) and _dims_are(t, 16, 13, 1, 1)
          and _dims_are(t, 17, K, 4, 1) and _dims_are(t, 18, K, 3, 1) and _dims_are(t, 19, 3, 1, 1)
          and _dims_are(t, 20, K, 6, 1) and _dims_are(t, 21, K, 6, 1) and _dims_are(t, 22, K, 4, 1)
          and _dims_are(t, 23, K, 3, 1))
    if not ok:
        raise ValueError("vehicle unit kernel: an array of the address table has the wrong shape (VEHICLE_IO)")


@njit
def vehicle_evaluate_io_b(mt, io, mode, out, pos):
    """``vehicle_derivative`` and ``vehicle_io`` in one call from Python, the unit's arrays given by their
    address table ``io`` (VEHICLE_IO; ``units.VehicleUnit`` checks the table it builds); the slope kept in ``memo``."""
    t = io
    return _vehicle_evaluate_io(unpack_model(mt), table_field3(t, 0), mode, table_field1(t, 1), table_field1(t, 2),
                                table_field1(t, 3), table_field1(t, 4), table_field3(t, 5), table_field2(t, 7),
                                table_field2(t, 9), table_field2(t, 11), table_field1(t, 12), table_field2(t, 13),
                                table_field1(t, 14), table_field1(t, 16), table_field2(t, 17), table_field2(t, 18),
                                table_field1(t, 19), table_field2(t, 20), table_field2(t, 21), table_field2(t, 22),
                                table_field2(t, 23), out, pos, table_field1(t, 15))


@njit
def vehicle_rk4_b(mt, io, mode, H, n_sub):
    """Advance the vehicle state x (13) in place over H with n_sub RK4 steps, the unit's arrays
    given by their address table ``io`` (VEHICLE_IO); the first slope from ``memo`` when it
    holds it (see the slope memo below), else computed and kept there. The table must have
    passed ``check_vehicle_table`` (the unit checks every table it builds)."""
    t = io
    return _vehicle_rk4(unpack_model(mt), table_field3(t, 0), mode, table_field1(t, 1), H, n_sub, table_field1(t, 2),
                        table_field1(t, 3), table_field1(t, 4), table_field3(t, 5), table_field3(t, 6),
                        table_field2(t, 7), table_field2(t, 8), table_field2(t, 9), table_field2(t, 10),
                        table_field2(t, 11), table_field1(t, 12), table_field2(t, 13), table_field1(t, 14),
                        table_field1(t, 15))


@njit
def _vehicle_evaluate_io(m, XA, mode, x, w_thr, v_f, a_f, Ma, b, w_react, R, fext0, M, nu_dot, xdot,
                         Q_att, r_att, rpy, vA, aA, QA, pA, out, pos, memo):
    """``vehicle_evaluate_io_b`` on the model (named tuple) and the unit's arrays."""
    vehicle_derivative(m, XA, mode, x, w_thr, v_f, a_f, Ma, b, w_react, R, fext0, M, nu_dot, xdot)
    key = np.empty(memo.shape[0])
    _memo_put(memo, key, _vehicle_key(key, x, w_thr, v_f, a_f, Ma, b, w_react), xdot)
    return vehicle_io(x, nu_dot, w_thr, XA, Q_att, r_att, R, rpy, vA, aA, QA, pA, out, pos)


@njit
def _interp(v0, rate, s, out):
    for i in range(v0.shape[0]):
        out[i] = v0[i] + rate[i] * s


# ----------------------------------------------------------------------------- slope memo
# A unit's RK4 step starts with the slope at its state and the inputs at the step's start
# (s = 0). The predictor-corrector steps every coupled unit twice from the same state with
# the same input values (only the rates differ: nothing at s = 0), and the evaluation of a
# sweep is often at that very state and those inputs: ``memo`` keeps the last such slope
# with the bits of everything it was computed from (the key), and stage 0 of the first
# substep takes it when the key matches bit for bit (so the result is the same to the
# last bit; -0.0 and 0.0 count as different, a NaN never matches). memo = [valid (1.0),
# key (n_key), slope (n_x)]; ``arm_memo_size`` / ``vehicle_memo_size`` give its length.


@njit  # not inline="always": numba's untyped inlining cannot take literal_unroll
def _key_put(key, arrays):
    """key[:n] = the arrays of the tuple ``arrays``, flattened one after the other (each
    C-contiguous); returns n."""
    o = 0
    for a in literal_unroll(arrays):
        f = a.reshape(-1)
        for i in range(f.shape[0]):
            key[o + i] = f[i]
        o += f.shape[0]
    return o


@njit(inline="always")
def _same_bits(a, b):
    return a == b and (a != 0.0 or np.copysign(1.0, a) == np.copysign(1.0, b))


@njit(inline="always")
def _memo_get(memo, key, n_key, slope):
    """True, and slope = the memo's, if the memo is valid for the bits of key[:n_key]."""
    if memo[0] != 1.0:
        return False
    for i in range(n_key):
        if not _same_bits(memo[1 + i], key[i]):
            return False
    for i in range(slope.shape[0]):
        slope[i] = memo[1 + n_key + i]
    return True


@njit(inline="always")
def _memo_put(memo, key, n_key, slope):
    for i in range(n_key):
        memo[1 + i] = key[i]
    for i in range(slope.shape[0]):
        memo[1 + n_key + i] = slope[i]
    memo[0] = 1.0


def arm_memo_size(L: int, P: int) -> int:
    """Length of an arm unit's slope memo (L joints, P ports): the key of ``_arm_key`` and the slope (2L)."""
    return 1 + (2 * L + 6 + 6 + 4 + 3 + L + 6 + 6 * L + 42 * P) + 2 * L


def vehicle_memo_size(K: int) -> int:
    """Length of the vehicle unit's slope memo (K ports): the key of ``_vehicle_key`` and the slope (13)."""
    return 1 + (13 + 6 + 3 + 3 + 48 * K) + 13


@njit(inline="always")
def _arm_key(key, x, vA, aA, QA, pAw, tau, fee, v_f, a_f, pMa, pb):
    """Everything ``arm_derivative`` reads besides the model (and the ports' fixed frames)
    into key, x first, then vA and aA (``arm_forward_io_t`` relies on it); its length."""
    return _key_put(key, (x, vA, aA, QA, pAw, tau, fee, v_f, a_f, pMa, pb))


@njit(inline="always")
def _vehicle_key(key, x, w_thr, v_f, a_f, Ma, b, w_react):
    """Everything ``vehicle_derivative`` reads besides the model, XA and the mode into key; its length."""
    return _key_put(key, (x, w_thr, v_f, a_f, Ma, b, w_react))


@njit
def _vehicle_rk4(m, XA, mode, x, H, n_sub, w_thr, v_f, a_f, Ma0, Ma_rate, b0, b_rate, w0, w_rate,
                 R, fext0, M, nu_dot, memo):
    """``vehicle_rk4_b`` on the model (named tuple) and the unit's arrays."""
    K = XA.shape[0]
    key = np.empty(memo.shape[0])
    Ma = np.empty((K, 6, 6))
    bb = np.empty((K, 6))
    ww = np.empty((K, 6))
    kk = np.empty((4, 13))  # the four RK4 slopes
    xs = np.empty(13)
    vfs = np.empty(3)
    h = H / n_sub
    for j in range(n_sub):
        for stage in range(4):
            s = j * h + RK4_NODE[stage] * h
            for k in range(K):
                for r in range(6):
                    bb[k, r] = b0[k, r] + b_rate[k, r] * s
                    ww[k, r] = w0[k, r] + w_rate[k, r] * s
                    for c in range(6):
                        Ma[k, r, c] = Ma0[k, r, c] + Ma_rate[k, r, c] * s
            fluid_at(v_f, a_f, s, vfs)
            xin = x if stage == 0 else xs
            if j == 0 and stage == 0:
                n_key = _vehicle_key(key, x, w_thr, vfs, a_f, Ma, bb, ww)
                if not _memo_get(memo, key, n_key, kk[0]):
                    vehicle_derivative(m, XA, mode, x, w_thr, vfs, a_f, Ma, bb, ww, R, fext0, M, nu_dot, kk[0])
                    _memo_put(memo, key, n_key, kk[0])
            else:
                vehicle_derivative(m, XA, mode, xin, w_thr, vfs, a_f, Ma, bb, ww, R, fext0, M, nu_dot, kk[stage])
            if stage < 3:
                for i in range(13):
                    xs[i] = x[i] + RK4_NODE[stage + 1] * h * kk[stage, i]
        for i in range(13):
            x[i] += h / 6.0 * (kk[0, i] + 2.0 * kk[1, i] + 2.0 * kk[2, i] + kk[3, i])
        nrm = np.sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6])
        for i in range(X_Q, X_Q + 4):
            x[i] /= nrm
    return _all_finite(x)


@njit
def fold_ports(d, pbody, pX, pMa, pb):
    """Fold the children hanging from ports into their bodies' articulated inertia and
    bias before the backward pass: IA_i += X^T M_a X, pA_i += X^T b, X the motion
    transform from body i to the port frame C (a child's wrench at C is M_a a_C + b,
    a_C = X a_i; its reaction on body i is X^T of it)."""
    fold_ports_ws(d, pbody, pX, pMa, pb, np.empty((6, 6)))


@njit(inline="always")
def fold_ports_ws(d, pbody, pX, pMa, pb, T):
    """``fold_ports`` with a caller-owned (6,6) scratch T."""
    for p in range(pbody.shape[0]):
        i = pbody[p]
        _xtix_add(pX[p], pMa[p], d.IA[i], T)
        _mtv_add(pX[p], pb[p], d.pA[i])


@njit
def arm_derivative(m, d, x, vA, aA, QA, pAw, tau, fee, v_f, a_f, pbody, pX, pMa, pb, xdot):
    """xdot (2L) of the arm unit on its moving base (Algorithm 4, solved for qdd by the
    articulated-body passes); also writes d.Ma[0], d.b[0], d.qdd and the joint wrenches d.f.
    Ports: children with articulated inertia pMa[p] and bias pb[p] at frame X = pX[p] of
    body pbody[p] (none: zero-length arrays). v_f, a_f (L,3): each link's fluid velocity
    and acceleration at its CoB, world axes (row l - 1: link l)."""
    arm_derivative_ws(m, d, x, vA, aA, QA, pAw, tau, fee, v_f, a_f, pbody, pX, pMa, pb, xdot, np.empty(ARM_WS))


ARM_WS = 9 + 4 + 36 + 36 + 6  # arm_derivative_ws's scratch: RA (3,3), Qn (4), Ia (6,6), T (6,6), pa (6)


@njit
def arm_derivative_ws(m, d, x, vA, aA, QA, pAw, tau, fee, v_f, a_f, pbody, pX, pMa, pb, xdot, ws):
    """``arm_derivative`` with a caller-owned scratch ``ws`` (ARM_WS): an RK4 step
    allocates it once for its 4 n_sub evaluations, not six small arrays per evaluation
    (numba's allocations were about a tenth of an evaluation). The same arithmetic: every
    scratch element is written before it is read."""
    L = x.shape[0] // 2
    RA = ws[0:9].reshape(3, 3)
    Qn = ws[9:13]
    Ia = ws[13:49].reshape(6, 6)
    T = ws[49:85].reshape(6, 6)
    pa = ws[85:91]
    nrm = np.sqrt(QA[0] * QA[0] + QA[1] * QA[1] + QA[2] * QA[2] + QA[3] * QA[3])
    for i in range(4):
        Qn[i] = QA[i] / nrm
    quat_to_rot(Qn, RA)
    q = x[0:L]
    qd = x[L:2 * L]
    arm_forward_kinematics(m, d, 0, q, qd, RA, pAw, vA, fee, v_f, a_f, m.arm_lo[0], True)
    if m.joint_passive:
        joint_passive_forces(m.joint_hw, m.arm_lo[0], m.arm_hi[0], q, qd, True, d.tau_p)
    arm_backward_init(m, d, 0)
    fold_ports_ws(d, pbody, pX, pMa, pb, T)
    arm_backward_pass_ws(m, d, 0, tau, Ia, T, pa)
    arm_forward(m, d, 0, aA)
    qdd = d.qdd
    for i in range(L):
        xdot[i] = qd[i]
        xdot[L + i] = qdd[i]


@njit
def arm_derivative_t(mt, dt, x, vA, aA, QA, pAw, tau, fee, v_f, a_f, pbody, pX, pMa, pb, xdot):
    """``arm_derivative`` from Python."""
    arm_derivative(unpack_model(mt), unpack_data(dt), x, vA, aA, QA, pAw, tau, fee, v_f, a_f, pbody, pX, pMa, pb, xdot)


@njit
def arm_forward_t(mt, dt, aA):
    """The forward pass alone (qdd, body accelerations, joint wrenches d.f) at a new aA,
    on the workspace of the last ``arm_derivative`` (same state and other inputs)."""
    arm_forward(unpack_model(mt), unpack_data(dt), 0, aA)


# The arrays of an arm unit's address table (``layout.address_table``), in this order.
ARM_IO = ("x", "vA", "vA_rate", "aA", "aA_rate", "QA", "QA_rate", "pA", "tau", "f_ee", "v_f", "a_f", "XC", "Ma_c",
          "Ma_c_rate", "b_c", "b_c_rate", "memo", "xdot")


@njit
def check_arm_table(m, t, pbody):
    """Raise ValueError unless the address table ``t`` has the rows of ARM_IO with the
    shapes of one arm unit of model ``m`` (L joints) with P = len(pbody) ports: a wrongly
    sized array, or a table of another unit, is refused before anything is read through
    it (one sum of the mismatches, one branch: a few ns a call)."""
    if t.shape[0] != 19 or t.shape[1] != 4:
        raise ValueError("arm unit kernel: the address table must have the 19 rows of ARM_IO")
    L = m.jtype.shape[0] - 1
    P = pbody.shape[0]
    bad = 0
    for j in (0, 18):  # x, xdot
        bad += (t[j, 1] != 2 * L) + (t[j, 2] != 1) + (t[j, 3] != 1)
    for j in (1, 2, 3, 4, 9):  # vA, vA_rate, aA, aA_rate, f_ee
        bad += (t[j, 1] != 6) + (t[j, 2] != 1) + (t[j, 3] != 1)
    for j in (5, 6):  # QA, QA_rate
        bad += (t[j, 1] != 4) + (t[j, 2] != 1) + (t[j, 3] != 1)
    bad += (t[7, 1] != 3) + (t[7, 2] != 1) + (t[7, 3] != 1)  # pA
    for j in (10, 11):  # v_f, a_f: one row per link
        bad += (t[j, 1] != L) + (t[j, 2] != 3) + (t[j, 3] != 1)
    bad += (t[8, 1] != L) + (t[8, 2] != 1) + (t[8, 3] != 1)  # tau
    for j in (12, 13, 14):  # XC, Ma_c, Ma_c_rate
        bad += (t[j, 1] != P) + (t[j, 2] != 6) + (t[j, 3] != 6)
    for j in (15, 16):  # b_c, b_c_rate
        bad += (t[j, 1] != P) + (t[j, 2] != 6) + (t[j, 3] != 1)
    bad += (t[17, 1] != 1 + (2 * L + 6 + 6 + 4 + 3 + L + 6 + 6 * L + 42 * P) + 2 * L) + (t[17, 2] != 1) + (t[17, 3] != 1)
    for k in range(P):
        bad += (pbody[k] < 1) + (pbody[k] > L)
    if bad:
        raise ValueError("arm unit kernel: an array of the address table has the wrong shape (ARM_IO), "
                         "or a port is not on a link of this arm")


@njit
def check_arm_table_py(mt, t, pbody):
    """``check_arm_table`` from Python (the packed model ``mt``)."""
    check_arm_table(unpack_model(mt), t, pbody)


@njit
def arm_rk4_b(mt, dt, io, pbody, H, n_sub):
    """Advance the arm state x (2L) in place over H with n_sub RK4 steps, the unit's arrays given
    by their address table ``io`` (ARM_IO); the ports' (M_a, b) are linear in time like the
    base motion. The first slope comes from ``memo`` when it holds it (see the slope memo),
    else it is computed and kept there. The table must have passed ``check_arm_table`` (the
    unit checks every table it builds: once per build, not on every call of a hot kernel)."""
    t = io
    return _arm_rk4(unpack_model(mt), unpack_data(dt), table_field1(t, 0), H, n_sub, table_field1(t, 1),
                    table_field1(t, 2), table_field1(t, 3), table_field1(t, 4), table_field1(t, 5),
                    table_field1(t, 6), table_field1(t, 7), table_field1(t, 8), table_field1(t, 9),
                    table_field2(t, 10), table_field2(t, 11), pbody, table_field3(t, 12), table_field3(t, 13),
                    table_field3(t, 14), table_field2(t, 15), table_field2(t, 16), table_field1(t, 17))


@njit
def _arm_rk4(m, d, x, H, n_sub, vA0, vA_rate, aA0, aA_rate, QA0, QA_rate, pAw, tau, fee, v_f, a_f,
             pbody, pX, pMa0, pMa_rate, pb0, pb_rate, memo):
    """``arm_rk4_b`` on the model and workspace (named tuples) and the unit's arrays."""
    key = np.empty(memo.shape[0])
    n = x.shape[0]
    P = pbody.shape[0]
    vA = np.empty(6)
    aA = np.empty(6)
    QA = np.empty(4)
    vfs = np.empty_like(v_f)
    pMa = np.empty((P, 6, 6))
    pb = np.empty((P, 6))
    kk = np.empty((4, n))  # the four RK4 slopes
    xs = np.empty(n)
    ws = np.empty(ARM_WS)
    h = H / n_sub
    for j in range(n_sub):
        for stage in range(4):
            s = j * h + RK4_NODE[stage] * h
            _interp(vA0, vA_rate, s, vA)
            _interp(aA0, aA_rate, s, aA)
            _interp(QA0, QA_rate, s, QA)
            for p in range(P):
                _interp(pb0[p], pb_rate[p], s, pb[p])
                for r in range(6):
                    _interp(pMa0[p, r], pMa_rate[p, r], s, pMa[p, r])
            fluid_at(v_f, a_f, s, vfs)
            xin = x if stage == 0 else xs
            if j == 0 and stage == 0:
                n_key = _arm_key(key, x, vA, aA, QA, pAw, tau, fee, vfs, a_f, pMa, pb)
                if not _memo_get(memo, key, n_key, kk[0]):
                    arm_derivative_ws(m, d, x, vA, aA, QA, pAw, tau, fee, vfs, a_f, pbody, pX, pMa, pb, kk[0], ws)
                    _memo_put(memo, key, n_key, kk[0])
            else:
                arm_derivative_ws(m, d, xin, vA, aA, QA, pAw, tau, fee, vfs, a_f, pbody, pX, pMa, pb, kk[stage], ws)
            if stage < 3:
                for i in range(n):
                    xs[i] = x[i] + RK4_NODE[stage + 1] * h * kk[stage, i]
        for i in range(n):
            x[i] += h / 6.0 * (kk[0, i] + 2.0 * kk[1, i] + 2.0 * kk[2, i] + kk[3, i])
    return _all_finite(x)


@njit
def _all_finite(a):
    """True if every element of the 1-D array a is finite (x - x is 0 only for finite x)."""
    for i in range(a.shape[0]):
        if not a[i] - a[i] == 0.0:
            return False
    return True


@njit
def arm_io(d, x, aA, iu, ju, out):
    """The arm unit's plant outputs after an evaluation, into one array:
    out = [q (L), qd (L), qdd (L), M_a at A upper triangle (21: M_a[iu[n], ju[n]]), b (6),
    w (6)], w = -(M_a aA + b) the reaction on the vehicle (eq. 32). False if qdd is not finite.
    The sizes of ``out``, ``iu`` and ``ju`` are the caller's to check (``units.ArmUnit``
    does: ``check_arm_outputs``)."""
    n = x.shape[0]
    L = n // 2
    for i in range(n):
        out[i] = x[i]
    o = n
    for i in range(L):
        out[o + i] = d.qdd[i]
    o += L
    Ma, b = d.Ma[0], d.b[0]
    for k in range(iu.shape[0]):
        out[o + k] = Ma[iu[k], ju[k]]
    o += iu.shape[0]
    for r in range(6):
        out[o + r] = b[r]
        s = 0.0
        for c in range(6):
            s += Ma[r, c] * aA[c]
        out[o + 6 + r] = -(s + b[r])
    return _all_finite(d.qdd)


ARM_OK, ARM_BAD_QA, ARM_NOT_FINITE = 0, 1, 2  # arm_evaluate_io_b's status


@njit
def arm_evaluate_io_b(mt, dt, io, pbody, iu, ju, out):
    """``arm_derivative`` and ``arm_io`` in one call from Python, the unit's arrays given by their
    address table ``io`` (ARM_IO), the slope kept in ``memo``; ARM_BAD_QA (nothing evaluated)
    if QA is not near a unit quaternion (|QA|^2 <= 0.25), ARM_NOT_FINITE if qdd is not finite.
    The table must have passed ``check_arm_table`` (the unit checks every table it builds)."""
    t = io
    m = unpack_model(mt)
    return _arm_evaluate_io(m, unpack_data(dt), table_field1(t, 0), table_field1(t, 1),
                            table_field1(t, 3), table_field1(t, 5), table_field1(t, 7), table_field1(t, 8),
                            table_field1(t, 9), table_field2(t, 10), table_field2(t, 11), pbody, table_field3(t, 12),
                            table_field3(t, 13), table_field2(t, 15), table_field1(t, 18), iu, ju, out,
                            table_field1(t, 17))


@njit
def _arm_evaluate_io(m, d, x, vA, aA, QA, pAw, tau, fee, v_f, a_f, pbody, pX, pMa, pb, xdot, iu, ju, out, memo):
    """``arm_evaluate_io_b`` on the model and workspace (named tuples) and the unit's arrays."""
    if not QA[0] * QA[0] + QA[1] * QA[1] + QA[2] * QA[2] + QA[3] * QA[3] > 0.25:
        return ARM_BAD_QA
    arm_derivative(m, d, x, vA, aA, QA, pAw, tau, fee, v_f, a_f, pbody, pX, pMa, pb, xdot)
    key = np.empty(memo.shape[0])
    _memo_put(memo, key, _arm_key(key, x, vA, aA, QA, pAw, tau, fee, v_f, a_f, pMa, pb), xdot)
    return ARM_OK if arm_io(d, x, aA, iu, ju, out) else ARM_NOT_FINITE


@njit
def arm_forward_io_t(mt, dt, x, aA, iu, ju, out, memo):
    """``arm_forward_t`` and ``arm_io`` in one call (only aA changed since the last
    evaluation); False if qdd is not finite. The memo (that evaluation's, if its key has
    this state) takes the new aA into its key and the new qdd into its slope: the forward
    pass gives the bits of a whole evaluation; any other memo is dropped."""
    d = unpack_data(dt)
    arm_forward(unpack_model(mt), d, 0, aA)
    n = x.shape[0]
    for i in range(n):
        if not _same_bits(memo[1 + i], x[i]):
            memo[0] = 0.0
    if memo[0] == 1.0:
        o = 1 + n + 6  # key: x, vA, then aA
        for i in range(6):
            memo[o + i] = aA[i]
        slope = memo.shape[0] - n
        for i in range(n // 2):
            memo[slope + n // 2 + i] = d.qdd[i]
    return arm_io(d, x, aA, iu, ju, out)


@njit
def rot_to_quat_into(R, Q):
    """Q (4,) = ``spatial.rot_to_quat(R)`` (Shepperd; unit, w >= 0) in one compiled call,
    the same operations in the same order, hence the same bits (tests/test_unit_monitors.py):
    the trace summed left to right, the norm the square root of the left-to-right sum of
    squares (as numpy's for four elements)."""
    t = R[0, 0] + R[1, 1] + R[2, 2]
    if t > 0:
        s = 2.0 * np.sqrt(1.0 + t)
        Q[0], Q[1], Q[2], Q[3] = 0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = 2.0 * np.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2])
        Q[0], Q[1], Q[2], Q[3] = (R[2, 1] - R[1, 2]) / s, 0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s
    elif R[1, 1] > R[2, 2]:
        s = 2.0 * np.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2])
        Q[0], Q[1], Q[2], Q[3] = (R[0, 2] - R[2, 0]) / s, (R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s
    else:
        s = 2.0 * np.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1])
        Q[0], Q[1], Q[2], Q[3] = (R[1, 0] - R[0, 1]) / s, (R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s
    nrm = np.sqrt(Q[0] * Q[0] + Q[1] * Q[1] + Q[2] * Q[2] + Q[3] * Q[3])
    for i in range(4):
        Q[i] /= nrm
    if not Q[0] >= 0:
        for i in range(4):
            Q[i] = -Q[i]


@njit
def _qmul(a, b, out):
    """out = a (x) b (Hamilton product, w x y z); out may not alias a or b."""
    out[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3]
    out[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2]
    out[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1]
    out[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]


@njit
def port_motion_t(XC, rC, pbody, lo, Q_tree, Q_port, jtype, QA, q, v, a, Rw, pw, vC, aC, QC, pC):
    """Motion of every port frame C after an arm unit's evaluation: vC = X v_i, aC = X a_i
    (C axes), pC = p_i + R_i r_C, and QC = QA (x) prod_l [quat(Etree_l^T) (x) qz(q_l)] (x)
    quat(C) as quaternion products (continuous in QA and q: the master interpolates QC)."""
    Q = np.empty(4)
    T = np.empty(4)
    for p in range(pbody.shape[0]):
        i = pbody[p]
        _mv(XC[p], v[i], vC[p])
        _mv(XC[p], a[i], aC[p])
        for r in range(3):
            pC[p, r] = pw[i, r] + Rw[i, r, 0] * rC[p, 0] + Rw[i, r, 1] * rC[p, 1] + Rw[i, r, 2] * rC[p, 2]
        nrm = np.sqrt(QA[0] * QA[0] + QA[1] * QA[1] + QA[2] * QA[2] + QA[3] * QA[3])
        for r in range(4):
            Q[r] = QA[r] / nrm
        for l in range(i - lo + 1):
            _qmul(Q, Q_tree[l], T)
            if jtype[lo + l] == 0:  # revolute about z: (cos q/2, 0, 0, sin q/2)
                c, s = np.cos(0.5 * q[l]), np.sin(0.5 * q[l])
                Q[0], Q[1], Q[2], Q[3] = c * T[0] - s * T[3], c * T[1] + s * T[2], c * T[2] - s * T[1], \
                    c * T[3] + s * T[0]
            else:
                Q[:] = T
        _qmul(Q, Q_port[p], QC[p])
