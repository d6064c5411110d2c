"""Compiled kernels: forward recursion, fluid forces, articulated-body and Newton-Euler passes.

Spatial vectors are [angular; linear] (twists) and [moment; force] (wrenches), body axes
at the body origin. The articulated-body algorithm (Featherstone, RBDA ch. 7) is split at
the attachment frames A_k: each arm's backward pass yields its articulated inertia M_a and
bias wrench b at A_k, the vehicle solves (M_0 + sum X^T M_a X) a_0 = F - sum X^T b, and
each arm's forward pass then gives its joint accelerations. The same arm passes serve the
whole-system dynamics and the manipulator units of the intermediate approach.

Every kernel takes the model ``m`` (``layout.KModel``) and the workspace ``d``
(``layout.KData``) by name. Joint arrays (q, qd, tau, d.qdd, d.tau) are always full
length nq, joint j belonging to body j + 1. Python calls the ``*_t`` variants, which take
``Model.kernel`` / ``Data.kernel`` (the packed buffers, see ``layout``) and rebuild the
named tuples over them. Without numba everything runs as ordinary Python.

Fluid motion is per body: v_f, a_f (nb, 3) hold each body's own fluid velocity and
acceleration (world axes) at its CoB, row i for body i (an arm unit's kernels take only
its links' rows: the row of body i is i - fo, fo the first link's body index); a uniform
current is the same row everywhere. See docs/hydrodynamics.md.

A body's fluid model is chosen per body by ``m.hydro[i]``: the paper's (``fluid_wrench``,
wet inertia) or Fossen's (``hydro.fossen_wrench``, I_RB + M_A; the velocity product uses
``m.I_vp``, which is I for the paper's bodies); the paper's bodies run exactly the
arithmetic they always ran.
"""
from __future__ import annotations

import numpy as np

from ._jit import njit
from .hydro import fossen_wrench, froude_krylov_add
from .layout import (HYDRO_FOSSEN, JH_ARM, JH_B, JH_C, JH_K, JH_LO, JH_TC, JH_UP, JH_VS, X_JOINTS, X_NU, X_P, X_Q,
                     unpack_data, unpack_model)

# ----------------------------------------------------------------------------- helpers


@njit(inline="always")
def _cross(a0, a1, a2, b0, b1, b2):
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@njit(inline="always")
def quat_to_rot(Q, R):
    w, x, y, z = Q[0], Q[1], Q[2], Q[3]
    R[0, 0] = 1 - 2 * (y * y + z * z)
    R[0, 1] = 2 * (x * y - w * z)
    R[0, 2] = 2 * (x * z + w * y)
    R[1, 0] = 2 * (x * y + w * z)
    R[1, 1] = 1 - 2 * (x * x + z * z)
    R[1, 2] = 2 * (y * z - w * x)
    R[2, 0] = 2 * (x * z - w * y)
    R[2, 1] = 2 * (y * z + w * x)
    R[2, 2] = 1 - 2 * (x * x + y * y)


@njit(inline="always")
def _joint_X(Et, rt, jtype, q, X):
    """X = XJ(q) Xtree: motion transform parent -> child for one joint (eq. 19, 22).
    E is written straight into X's upper-left block (no temporary arrays)."""
    if jtype == 0:  # revolute about z: child-from-fixed rotation Rz(q)^T
        c, s = np.cos(q), np.sin(q)
        for j in range(3):
            X[0, j] = c * Et[0, j] + s * Et[1, j]
            X[1, j] = -s * Et[0, j] + c * Et[1, j]
            X[2, j] = Et[2, j]
        r0, r1, r2 = rt[0], rt[1], rt[2]
    else:  # prismatic along z: origin moves by q along the fixed frame's z
        for i in range(3):
            for j in range(3):
                X[i, j] = Et[i, j]
        r0, r1, r2 = rt[0] + Et[2, 0] * q, rt[1] + Et[2, 1] * q, rt[2] + Et[2, 2] * q
    # X = [[E, 0], [-E skew(r), E]]
    for i in range(3):
        for j in range(3):
            X[i + 3, j + 3] = X[i, j]
            X[i, j + 3] = 0.0
        # row i of -E skew(r): -(E[i,:] x r) ... (E skew(r))[i,:] = cross(r, E[i,:]) reversed sign
        e0, e1, e2 = X[i, 0], X[i, 1], X[i, 2]
        # (E skew(r))_{ij} = sum_k E_ik skew(r)_kj ; skew(r) rows: [0,-r2,r1],[r2,0,-r0],[-r1,r0,0]
        X[i + 3, 0] = -(e1 * r2 - e2 * r1)
        X[i + 3, 1] = -(-e0 * r2 + e2 * r0)
        X[i + 3, 2] = -(e0 * r1 - e1 * r0)


@njit(inline="always")
def _mv(X, m, out):
    for i in range(6):
        s = 0.0
        for j in range(6):
            s += X[i, j] * m[j]
        out[i] = s


@njit(inline="always")
def _mtv_add(X, f, out):
    """out += X^T f"""
    for j in range(6):
        s = 0.0
        for i in range(6):
            s += X[i, j] * f[i]
        out[j] += s


# Motion transforms X = [[E, 0], [B, E]] (``_joint_X``, ``m.XA``): the products below skip
# the zero block. Each sum runs over the same nonzero terms in the same order as the
# general ``_mv`` / ``_mtv_add`` (and the general X^T Ia X they replaced), which add the
# zero terms as +0.0, so they return the same bits with a quarter fewer multiplications.


@njit(inline="always")
def _xmv(X, m, out):
    """out = X m for a motion transform X."""
    for i in range(3):
        out[i] = X[i, 0] * m[0] + X[i, 1] * m[1] + X[i, 2] * m[2]
    for i in range(3, 6):
        out[i] = X[i, 0] * m[0] + X[i, 1] * m[1] + X[i, 2] * m[2] + X[i, 3] * m[3] + X[i, 4] * m[4] + X[i, 5] * m[5]


@njit(inline="always")
def _xtmv_add(X, f, out):
    """out += X^T f for a motion transform X."""
    for j in range(3):
        out[j] += X[0, j] * f[0] + X[1, j] * f[1] + X[2, j] * f[2] + X[3, j] * f[3] + X[4, j] * f[4] + X[5, j] * f[5]
    for j in range(3, 6):
        out[j] += X[3, j] * f[3] + X[4, j] * f[4] + X[5, j] * f[5]


@njit(inline="always")
def _xtix_add(X, Ia, out, T):
    """out += X^T Ia X (6x6) for a motion transform X (every caller's X is one: ``Xup``,
    ``XA``, the units' port transforms); T is a (6,6) scratch array."""
    for i in range(6):
        for j in range(3):
            s = 0.0
            for k in range(6):
                s += Ia[i, k] * X[k, j]
            T[i, j] = s
        for j in range(3, 6):  # X[k, j] = 0 for k < 3 <= j
            T[i, j] = Ia[i, 3] * X[3, j] + Ia[i, 4] * X[4, j] + Ia[i, 5] * X[5, j]
    for i in range(3):
        for j in range(6):
            s = 0.0
            for k in range(6):
                s += X[k, i] * T[k, j]
            out[i, j] += s
    for i in range(3, 6):  # X[k, i] = 0 for k < 3 <= i
        for j in range(6):
            out[i, j] += X[3, i] * T[3, j] + X[4, i] * T[4, j] + X[5, i] * T[5, j]


@njit(inline="always")
def _row_dot(X, i, m):
    """X[i, :] @ m, summed left to right from 0.0 (as ``_mv``)."""
    s = 0.0
    for j in range(6):
        s += X[i, j] * m[j]
    return s


@njit(inline="always")
def _bias_force(I, v, fext, out):
    """out = v x* (I v) - fext (Featherstone's velocity-product force minus external)."""
    h0, h1, h2 = _row_dot(I, 0, v), _row_dot(I, 1, v), _row_dot(I, 2, v)
    h3, h4, h5 = _row_dot(I, 3, v), _row_dot(I, 4, v), _row_dot(I, 5, v)
    w0, w1, w2, u0, u1, u2 = v[0], v[1], v[2], v[3], v[4], v[5]
    a0, a1, a2 = _cross(w0, w1, w2, h0, h1, h2)
    b0, b1, b2 = _cross(u0, u1, u2, h3, h4, h5)
    c0, c1, c2 = _cross(w0, w1, w2, h3, h4, h5)
    out[0] = a0 + b0 - fext[0]
    out[1] = a1 + b1 - fext[1]
    out[2] = a2 + b2 - fext[2]
    out[3] = c0 - fext[3]
    out[4] = c1 - fext[4]
    out[5] = c2 - fext[5]


@njit(inline="always")
def _rt_dot(R, i, u):
    """(R^T u)[i]: a world vector in body axes."""
    return R[0, i] * u[0] + R[1, i] * u[1] + R[2, i] * u[2]


@njit(inline="always")
def fluid_wrench(R, v, mass, m_f, r_g, r_b, d_lin, D_ang, g, v_f, a_f, out):
    """Gravity, buoyancy, damping and fluid-acceleration wrench at the body origin (eqs. 33-37).

    Added mass is part of the body's wet inertia (the notes' reading of eq. 35); what is
    left of eq. (35b) is the added-mass reaction m_f R^T a_f at the CoG. Damping acts
    on the CoG velocity relative to the fluid (eq. 36b), n_d = -D omega (eq. 36a). Beyond
    the paper: the Froude-Krylov force m_f R^T a_f at the CoB (the pressure gradient of an
    accelerating fluid, rho V Dv_f/Dt; docs/hydrodynamics.md), skipped when a_f = 0 (the
    paper's constant current: its arithmetic unchanged, bit for bit).
    R: (3,3) world-from-body; v: (6,) body twist; v_f, a_f: (3,) the body's fluid motion, world axes.
    """
    w0, w1, w2 = v[0], v[1], v[2]
    zb0, zb1, zb2 = R[2, 0], R[2, 1], R[2, 2]  # world z (down) in body axes = R^T e_z
    c0, c1, c2 = _cross(w0, w1, w2, r_g[0], r_g[1], r_g[2])
    vr0 = v[3] + c0 - _rt_dot(R, 0, v_f)  # CoG velocity relative to the fluid, body axes
    vr1 = v[4] + c1 - _rt_dot(R, 1, v_f)
    vr2 = v[5] + c2 - _rt_dot(R, 2, v_f)
    Fg0 = mass * g * zb0 + m_f * _rt_dot(R, 0, a_f) - (d_lin[0, 0] * vr0 + d_lin[0, 1] * vr1 + d_lin[0, 2] * vr2)
    Fg1 = mass * g * zb1 + m_f * _rt_dot(R, 1, a_f) - (d_lin[1, 0] * vr0 + d_lin[1, 1] * vr1 + d_lin[1, 2] * vr2)
    Fg2 = mass * g * zb2 + m_f * _rt_dot(R, 2, a_f) - (d_lin[2, 0] * vr0 + d_lin[2, 1] * vr1 + d_lin[2, 2] * vr2)
    Fb0, Fb1, Fb2 = -m_f * g * zb0, -m_f * g * zb1, -m_f * g * zb2  # eq. (34b)
    n0, n1, n2 = _cross(r_g[0], r_g[1], r_g[2], Fg0, Fg1, Fg2)
    m0, m1, m2 = _cross(r_b[0], r_b[1], r_b[2], Fb0, Fb1, Fb2)
    out[0] = n0 + m0 - (D_ang[0, 0] * w0 + D_ang[0, 1] * w1 + D_ang[0, 2] * w2)
    out[1] = n1 + m1 - (D_ang[1, 0] * w0 + D_ang[1, 1] * w1 + D_ang[1, 2] * w2)
    out[2] = n2 + m2 - (D_ang[2, 0] * w0 + D_ang[2, 1] * w1 + D_ang[2, 2] * w2)
    out[3] = Fg0 + Fb0
    out[4] = Fg1 + Fb1
    out[5] = Fg2 + Fb2
    if a_f[0] != 0.0 or a_f[1] != 0.0 or a_f[2] != 0.0:
        froude_krylov_add(R, m_f, r_b, a_f, out)


@njit
def fossen_wrenches(m, lo, hi, Rw, v, v_f, a_f, fo, fext):
    """fext[i] of the Fossen bodies lo..hi-1 (``hydro.fossen_wrench``). Kept out of the
    body loops, which run the paper's ``fluid_wrench`` only: the paper's bodies then run
    the loop they always ran, at the same speed. v_f, a_f (n, 3): body i's row i - fo.
    A body's X_R, d_q hold its P quadratic damping terms (6P rows; ``hydro.quadratic_parts``)."""
    hydro = m.hydro
    for i in range(lo, hi):
        if hydro[i] == HYDRO_FOSSEN:
            fossen_wrench(m.M_A[i], m.D_l[i], m.X_R[i], m.d_q[i], Rw[i], v[i], m.mass[i], m.m_f[i], m.r_g[i],
                          m.r_b[i], m.gravity, v_f[i - fo], a_f[i - fo], fext[i])


# ----------------------------------------------------------------------------- joint hardware


@njit(inline="always")
def joint_passive_forces(hw, lo, hi, q, qd, with_ext, tau_p):
    """tau_p[j] for the joints of bodies lo..hi-1 (hw = KModel.joint_hw): friction on the
    joint rate plus the stop (zero without external forces: dropped as fext is),

        tau_p = -b qd - tau_c tanh(qd / v_s) + tau_stop,
        upper stop, delta = q - q_up > 0:  tau_stop = min(0, -k delta - c qd)
        lower stop, delta = q_lo - q > 0:  tau_stop = max(0,  k delta - c qd)

    a spring-damper acting only in contact (delta > 0); the min / max drop the adhesive
    pull the damper would exert while the joint leaves the stop fast, so the stop only
    pushes. Its work plus the spring energy 1/2 k delta^2 never increases, nor does the
    friction's (both dissipate). The ABA adds tau_p to tau, the RNEA subtracts it.

    Callers test ``m.joint_passive`` first and pass arrays, not the model: a call that
    takes (m, d) costs every field a reference count, measured +7-20 % on the paper
    system's forward dynamics even when it returns at once."""
    for i in range(lo, hi):
        j = i - 1
        if not with_ext:
            tau_p[j] = 0.0
            continue
        w = qd[j]
        k, c = hw[j, JH_K], hw[j, JH_C]
        t = -hw[j, JH_B] * w
        if hw[j, JH_TC] != 0.0:
            t -= hw[j, JH_TC] * np.tanh(w / hw[j, JH_VS])
        delta = q[j] - hw[j, JH_UP]
        if delta > 0.0:
            t += min(0.0, -k * delta - c * w)
        delta = hw[j, JH_LO] - q[j]
        if delta > 0.0:
            t += max(0.0, k * delta - c * w)
        tau_p[j] = t


# ----------------------------------------------------------------------------- arm passes


@njit(inline="always")
def arm_forward_kinematics(m, d, k, q, qd, RA, pA_w, vA, fee, v_f, a_f, fo, with_ext):
    """Forward recursion of arm k (eqs. 15, 22, 25) from its attachment frame A.

    q, qd (nq,); RA (3,3) world-from-A; pA_w (3,) A's origin in the world; vA (6,) twist
    of A in A axes; fee (6,) [n_ee, f_ee] the end effector exerts on the environment,
    last-link axes, at the end-effector point; v_f, a_f (n, 3) fluid velocity and
    acceleration per body, world axes, body i's in row i - fo. Writes d.Xup, Rw, pw, v, c,
    fext of the arm.
    """
    lo, hi = m.arm_lo[k], m.arm_hi[k]
    Xup, Rw, pw, v, c, fext = d.Xup, d.Rw, d.pw, d.v, d.c, d.fext
    jtype, Etree, rtree, hydro = m.jtype, m.Etree, m.rtree, m.hydro
    mass, m_f, r_g, r_b, d_lin, D_ang, g = m.mass, m.m_f, m.r_g, m.r_b, m.d_lin, m.D_ang, m.gravity
    for i in range(lo, hi):
        j = i - 1
        _joint_X(Etree[i], rtree[i], jtype[i], q[j], Xup[i])
        if i == lo:
            vp = vA
            Rp = RA
            pp = pA_w
        else:
            vp = v[i - 1]
            Rp = Rw[i - 1]
            pp = pw[i - 1]
        _xmv(Xup[i], vp, v[i])
        # world pose: R_i = R_p E^T, p_i = p_p + R_p r  (eq. 15); E = Xup[i][:3,:3]
        for a in range(3):
            for b in range(3):
                Rw[i, a, b] = Rp[a, 0] * Xup[i, b, 0] + Rp[a, 1] * Xup[i, b, 1] + Rp[a, 2] * Xup[i, b, 2]
        rt = rtree[i]
        if jtype[i] == 0:
            r0, r1, r2 = rt[0], rt[1], rt[2]
        else:
            Et = Etree[i]
            r0, r1, r2 = rt[0] + Et[2, 0] * q[j], rt[1] + Et[2, 1] * q[j], rt[2] + Et[2, 2] * q[j]
        for a in range(3):
            pw[i, a] = pp[a] + Rp[a, 0] * r0 + Rp[a, 1] * r1 + Rp[a, 2] * r2
        qdj = qd[j]
        if jtype[i] == 0:  # S = [z; 0]  (eq. 21a)
            v[i, 2] += qdj
            # c = v x (S qd) = [w x z qd; vo x z qd]
            c[i, 0] = v[i, 1] * qdj
            c[i, 1] = -v[i, 0] * qdj
            c[i, 2] = 0.0
            c[i, 3] = v[i, 4] * qdj
            c[i, 4] = -v[i, 3] * qdj
            c[i, 5] = 0.0
        else:  # S = [0; z]  (eq. 21b)
            v[i, 5] += qdj
            c[i, 0] = 0.0
            c[i, 1] = 0.0
            c[i, 2] = 0.0
            c[i, 3] = v[i, 1] * qdj
            c[i, 4] = -v[i, 0] * qdj
            c[i, 5] = 0.0
        if not with_ext:
            for a in range(6):
                fext[i, a] = 0.0
        elif hydro[i] != HYDRO_FOSSEN:
            fluid_wrench(Rw[i], v[i], mass[i], m_f[i], r_g[i], r_b[i], d_lin[i], D_ang[i], g, v_f[i - fo],
                         a_f[i - fo], fext[i])
    if with_ext:
        if m.any_fossen:
            fossen_wrenches(m, lo, hi, Rw, v, v_f, a_f, fo, fext)
        # the environment acts on the last link with -f_ee at r_ee and -n_ee (eq. 30 at l = L)
        if d.n_held[0] != 0.0:  # a wrench held on the links (seabed contact: model.Data.w_held)
            w_held = d.w_held
            for i in range(lo, hi):
                for a in range(6):
                    fext[i, a] += w_held[i, a]
        L = hi - 1
        r_ee = m.r_ee[k]
        fx, fy, fz = -fee[3], -fee[4], -fee[5]
        m0, m1, m2 = _cross(r_ee[0], r_ee[1], r_ee[2], fx, fy, fz)
        fext[L, 0] += m0 - fee[0]
        fext[L, 1] += m1 - fee[1]
        fext[L, 2] += m2 - fee[2]
        fext[L, 3] += fx
        fext[L, 4] += fy
        fext[L, 5] += fz


@njit
def arm_backward(m, d, k, tau):
    """Articulated-body backward pass of arm k; writes M_a = d.Ma[k] (6x6) and b = d.b[k]
    (6,) at A. tau (nq,); the joint force is tau + d.tau_p (stops and friction, written
    by ``joint_passive_forces`` after the kinematics pass; zeros for the paper's joints),
    and the joint's D = S^T IA S + armature.

    The wrench the base must exert on the arm at A is then  w_A = M_a a_A + b  for any
    spatial acceleration a_A of A: the arm's reaction on the vehicle is -w_A.
    """
    arm_backward_init(m, d, k)
    arm_backward_pass(m, d, k, tau)


@njit(inline="always")  # inlined into arm_backward: the whole system's pass runs as one loop nest
def arm_backward_init(m, d, k):
    """Seed of the backward pass of arm k: IA_i = I_i, pA_i = v_i x* I v_i - fext_i. A unit
    with ports folds its children's (M_a, b) into IA / pA after this (``fold_ports``)."""
    I, I_vp, v, fext, IA, pA = m.I, m.I_vp, d.v, d.fext, d.IA, d.pA
    for i in range(m.arm_lo[k], m.arm_hi[k]):
        for r in range(6):
            for s in range(6):
                IA[i, r, s] = I[i, r, s]
        _bias_force(I_vp[i], v[i], fext[i], pA[i])


@njit(inline="always")
def arm_backward_pass(m, d, k, tau):
    """The backward recursion of arm k from the seeded IA / pA (``arm_backward``)."""
    arm_backward_pass_ws(m, d, k, tau, np.empty((6, 6)), np.empty((6, 6)), np.empty(6))


@njit(inline="always")
def arm_backward_pass_ws(m, d, k, tau, Ia, T, pa):
    """``arm_backward_pass`` with caller-owned scratch Ia, T (6,6) and pa (6,): the whole
    system's pass allocates them once, not once per arm."""
    lo, hi = m.arm_lo[k], m.arm_hi[k]
    jtype = m.jtype
    Xup, c, IA, pA, U, Dinv, u = d.Xup, d.c, d.IA, d.pA, d.U, d.Dinv, d.u
    hw, tau_p = m.joint_hw, d.tau_p
    for i in range(hi - 1, lo - 1, -1):
        col = 2 if jtype[i] == 0 else 5
        for r in range(6):
            U[i, r] = IA[i, r, col]
        Dinv[i] = 1.0 / (U[i, col] + hw[i - 1, JH_ARM])  # + 0.0 for the paper's joints: same bits
        u[i] = tau[i - 1] - pA[i, col] + tau_p[i - 1]  # + 0.0 for the paper: same bits
        for r in range(6):
            for s in range(6):
                Ia[r, s] = IA[i, r, s] - U[i, r] * U[i, s] * Dinv[i]
        for r in range(6):
            s_ = pA[i, r] + U[i, r] * u[i] * Dinv[i]
            for s in range(6):
                s_ += Ia[r, s] * c[i, s]
            pa[r] = s_
        if i > lo:
            _xtix_add(Xup[i], Ia, IA[i - 1], T)
            _xtmv_add(Xup[i], pa, pA[i - 1])
        else:
            Ma, b = d.Ma[k], d.b[k]
            for r in range(6):
                b[r] = 0.0
                for s in range(6):
                    Ma[r, s] = 0.0
            _xtix_add(Xup[i], Ia, Ma, T)
            _xtmv_add(Xup[i], pa, b)


@njit(inline="always")
def arm_forward(m, d, k, aA):
    """Articulated-body forward pass of arm k given A's spatial acceleration aA (6,).

    Writes the arm's joint accelerations into d.qdd, body accelerations d.a and the wrench
    d.f[i] on each link through its joint, f_i = IA_i a_i + pA_i ([n_l, f_l] of eq. 30).
    """
    lo, hi = m.arm_lo[k], m.arm_hi[k]
    jtype = m.jtype
    Xup, c, IA, pA, U, Dinv, u, a, f, qdd = d.Xup, d.c, d.IA, d.pA, d.U, d.Dinv, d.u, d.a, d.f, d.qdd
    for i in range(lo, hi):
        ap = aA if i == lo else a[i - 1]
        _xmv(Xup[i], ap, a[i])
        for r in range(6):
            a[i, r] += c[i, r]
        s_ = 0.0
        for r in range(6):
            s_ += U[i, r] * a[i, r]
        qj = (u[i] - s_) * Dinv[i]
        qdd[i - 1] = qj
        a[i, 2 if jtype[i] == 0 else 5] += qj
        _mv(IA[i], a[i], f[i])
        for r in range(6):
            f[i, r] += pA[i, r]


@njit(inline="always")
def arm_rnea(m, d, k, qdd, aA):
    """Newton-Euler inverse dynamics of arm k (eqs. 23, 26, 29-31) given A's acceleration
    aA and qdd (nq,). Writes the arm's joint forces into d.tau (the actuator's: S^T f +
    armature qdd - tau_p, so that the ABA given them returns qdd), link wrenches d.f and
    the wrench the base exerts on the arm at A, d.wA[k]."""
    lo, hi = m.arm_lo[k], m.arm_hi[k]
    I, I_vp, jtype = m.I, m.I_vp, m.jtype
    Xup, v, c, fext, a, f, tau = d.Xup, d.v, d.c, d.fext, d.a, d.f, d.tau
    h = np.empty(6)
    for i in range(lo, hi):
        ap = aA if i == lo else a[i - 1]
        _xmv(Xup[i], ap, a[i])
        for r in range(6):
            a[i, r] += c[i, r]
        a[i, 2 if jtype[i] == 0 else 5] += qdd[i - 1]
        _mv(I[i], a[i], h)
        _bias_force(I_vp[i], v[i], fext[i], f[i])
        for r in range(6):
            f[i, r] += h[r]
    wA = d.wA[k]
    for r in range(6):
        wA[r] = 0.0
    extra = m.joint_passive or m.any_armature
    hw, tau_p = m.joint_hw, d.tau_p
    for i in range(hi - 1, lo - 1, -1):
        tau[i - 1] = f[i, 2 if jtype[i] == 0 else 5]  # eq. (31)
        if extra:
            tau[i - 1] += hw[i - 1, JH_ARM] * qdd[i - 1] - tau_p[i - 1]
        if i > lo:
            _xtmv_add(Xup[i], f[i], f[i - 1])  # eq. (30): pass -f_{l+1} back as +f on l
        else:
            _xtmv_add(Xup[i], f[i], wA)


@njit
def arm_on_base_t(mt, dt, k, q, qd, tau, RA, pA_w, vA, fee, v_f, a_f, aA, with_aA):
    """Arm k on a moving base (Algorithm 4), from Python: forward kinematics and the
    backward pass (d.Ma[k], d.b[k]); with_aA also the forward pass for aA."""
    m, d = unpack_model(mt), unpack_data(dt)
    arm_forward_kinematics(m, d, k, q, qd, RA, pA_w, vA, fee, v_f, a_f, 0, True)
    if m.joint_passive:
        joint_passive_forces(m.joint_hw, m.arm_lo[k], m.arm_hi[k], q, qd, True, d.tau_p)
    arm_backward(m, d, k, tau)
    if with_aA:
        arm_forward(m, d, k, aA)


@njit
def arm_rnea_t(mt, dt, k, qdd, aA):
    """``arm_rnea`` from Python (after a kinematics pass of arm k)."""
    arm_rnea(unpack_model(mt), unpack_data(dt), k, qdd, aA)


# ----------------------------------------------------------------------------- whole system


@njit(inline="always")
def _vehicle_and_arms_kinematics(m, d, p0, Q, nu, q, qd, fee, v_f, a_f, with_ext):
    Rw, pw, v, fext, vA = d.Rw, d.pw, d.v, d.fext, d.vA
    quat_to_rot(Q, Rw[0])
    for r in range(3):
        pw[0, r] = p0[r]
    for r in range(6):
        v[0, r] = nu[r]
    if not with_ext:
        for r in range(6):
            fext[0, r] = 0.0
    elif m.hydro[0] == HYDRO_FOSSEN:
        fossen_wrenches(m, 0, 1, Rw, v, v_f, a_f, 0, fext)
    else:
        fluid_wrench(Rw[0], v[0], m.mass[0], m.m_f[0], m.r_g[0], m.r_b[0], m.d_lin[0], m.D_ang[0], m.gravity,
                     v_f[0], a_f[0], fext[0])
    RA = np.empty((3, 3))
    pAw = np.empty(3)
    oTA, XA = m.oTA, m.XA
    for k in range(m.arm_lo.shape[0]):
        _xmv(XA[k], nu, vA[k])
        for a in range(3):
            for b_ in range(3):
                RA[a, b_] = Rw[0, a, 0] * oTA[k, 0, b_] + Rw[0, a, 1] * oTA[k, 1, b_] + Rw[0, a, 2] * oTA[k, 2, b_]
            pAw[a] = p0[a] + Rw[0, a, 0] * oTA[k, 0, 3] + Rw[0, a, 1] * oTA[k, 1, 3] + Rw[0, a, 2] * oTA[k, 2, 3]
        arm_forward_kinematics(m, d, k, q, qd, RA, pAw, vA[k], fee[k], v_f, a_f, 0, with_ext)
        if m.joint_passive:
            joint_passive_forces(m.joint_hw, m.arm_lo[k], m.arm_hi[k], q, qd, with_ext, d.tau_p)


@njit
def aba(m, d, p0, Q, nu, q, qd, tau, w_thr, fee, v_f, a_f):
    """Whole-system forward dynamics (articulated-body algorithm, floating vehicle).

    p0 (3,) m, Q (4,) unit quaternion, nu (6,) body twist; q, qd, tau (nq,); w_thr (6,)
    thruster wrench at O_0, vehicle axes; fee (K,6) end-effector wrenches; v_f, a_f (nb,3)
    fluid velocity and acceleration of every body (row i: body i, at its CoB), world axes.
    Writes the vehicle's spatial acceleration d.a0 = d(nu)/dt, d.qdd, and the coupling quantities (d.Ma, d.b, d.wA, d.aA).
    """
    _vehicle_and_arms_kinematics(m, d, p0, Q, nu, q, qd, fee, v_f, a_f, True)
    XA, I0 = m.XA, m.I[0]
    fext0, pA, a0, IA, Ma, b, aA, wA, w0, a, f = d.fext[0], d.pA, d.a0, d.IA, d.Ma, d.b, d.aA, d.wA, d.w0, d.a, d.f
    for r in range(6):
        fext0[r] += w_thr[r]
    M0 = IA[0]  # the vehicle's articulated inertia, accumulated in place
    T = np.empty((6, 6))  # scratch of every pass below (allocated once per evaluation)
    Ia = np.empty((6, 6))
    pa = np.empty(6)
    for r in range(6):
        for s in range(6):
            M0[r, s] = I0[r, s]
    _bias_force(m.I_vp[0], nu, fext0, pA[0])
    for k in range(m.arm_lo.shape[0]):
        arm_backward_init(m, d, k)
        arm_backward_pass_ws(m, d, k, tau, Ia, T, pa)
        _xtix_add(XA[k], Ma[k], M0, T)  # Schur complement: M_0 + sum X^T M_a X
        _xtmv_add(XA[k], b[k], pA[0])
    if m.fixed_base:
        for r in range(6):
            a0[r] = 0.0
    else:
        for r in range(6):
            pa[r] = -pA[0, r]
        # LAPACK (as always): a hand-written 6x6 Cholesky saved ~0.5 us but changed the last
        # bit, and scenario 6.4's free-swinging arms amplify that to 0.3 m over 20 s
        sol = np.linalg.solve(M0, pa)
        for r in range(6):
            a0[r] = sol[r]
    for r in range(6):
        a[0, r] = a0[r]
        s_ = pA[0, r]
        for s in range(6):
            s_ += M0[r, s] * a0[s]
        w0[r] = s_  # zero for a free vehicle; the holding wrench for a fixed one
        f[0, r] = s_
    for k in range(m.arm_lo.shape[0]):
        _xmv(XA[k], a0, aA[k])
        arm_forward(m, d, k, aA[k])
        for r in range(6):
            s_ = b[k, r]
            for s in range(6):
                s_ += Ma[k, r, s] * aA[k, s]
            wA[k, r] = s_


@njit
def aba_t(mt, dt, p0, Q, nu, q, qd, tau, w_thr, fee, v_f, a_f):
    """``aba`` from Python."""
    aba(unpack_model(mt), unpack_data(dt), p0, Q, nu, q, qd, tau, w_thr, fee, v_f, a_f)


@njit
def rnea(m, d, p0, Q, nu, q, qd, a0_in, qdd_in, fee, v_f, a_f, with_ext):
    """Whole-system Newton-Euler inverse dynamics (eqs. 22-32).

    Given the vehicle's spatial acceleration a0_in and qdd_in, writes the joint forces
    d.tau, every joint wrench d.f, each arm's base wrench d.wA and the vehicle wrench d.w0
    that must be applied at O_0 (the thrust) for that motion. with_ext=False drops
    gravity, buoyancy, every fluid force and end-effector loads (used for the mass matrix).
    """
    _vehicle_and_arms_kinematics(m, d, p0, Q, nu, q, qd, fee, v_f, a_f, with_ext)
    XA = m.XA
    w0, a, f, aA, wA = d.w0, d.a, d.f, d.aA, d.wA
    for r in range(6):
        a[0, r] = a0_in[r]
    h = np.empty(6)
    _mv(m.I[0], a0_in, h)
    _bias_force(m.I_vp[0], nu, d.fext[0], w0)  # eq. (32) with the vehicle's own terms
    for r in range(6):
        w0[r] += h[r]
    for k in range(m.arm_lo.shape[0]):
        _xmv(XA[k], a0_in, aA[k])
        arm_rnea(m, d, k, qdd_in, aA[k])
        _xtmv_add(XA[k], wA[k], w0)  # eq. (32): the arms' reactions on the vehicle
    for r in range(6):
        f[0, r] = w0[r]


@njit
def rnea_t(mt, dt, p0, Q, nu, q, qd, a0_in, qdd_in, fee, v_f, a_f, with_ext):
    """``rnea`` from Python."""
    rnea(unpack_model(mt), unpack_data(dt), p0, Q, nu, q, qd, a0_in, qdd_in, fee, v_f, a_f, with_ext)


# ----------------------------------------------------------------------------- integration
# State x = [p, Q, nu, q, qd] at the offsets named in ``layout``; see dynamics.py.


@njit(inline="always")
def pose_rate(R, Q, nu, xdot):
    """xdot[0:3] = R_0^n v_0 (eq. 13b); xdot[3:7] = 1/2 Q (x) (0, omega_0): exact attitude
    kinematics with the body angular velocity (replaces the Euler-rate reading of eqs. 13a, 14a)."""
    for i in range(3):
        xdot[X_P + i] = R[i, 0] * nu[3] + R[i, 1] * nu[4] + R[i, 2] * nu[5]
    w, x1, y1, z1 = Q[0], Q[1], Q[2], Q[3]
    o0, o1, o2 = nu[0], nu[1], nu[2]
    xdot[X_Q] = 0.5 * (-x1 * o0 - y1 * o1 - z1 * o2)
    xdot[X_Q + 1] = 0.5 * (w * o0 + y1 * o2 - z1 * o1)
    xdot[X_Q + 2] = 0.5 * (w * o1 + z1 * o0 - x1 * o2)
    xdot[X_Q + 3] = 0.5 * (w * o2 + x1 * o1 - y1 * o0)


@njit
def state_derivative(m, d, x, tau, w_thr, fee, v_f, a_f, xdot):
    nq = tau.shape[0]
    Q = x[X_Q:X_Q + 4]
    nu = x[X_NU:X_NU + 6]
    qd = x[X_JOINTS + nq:X_JOINTS + 2 * nq]
    aba(m, d, x[X_P:X_P + 3], Q, nu, x[X_JOINTS:X_JOINTS + nq], qd, tau, w_thr, fee, v_f, a_f)
    pose_rate(d.Rw[0], Q, nu, xdot)
    a0, qdd = d.a0, d.qdd
    for i in range(6):
        xdot[X_NU + i] = a0[i]
    for i in range(nq):
        xdot[X_JOINTS + i] = qd[i]
        xdot[X_JOINTS + nq + i] = qdd[i]
    if m.fixed_base:
        for i in range(X_JOINTS):
            xdot[i] = 0.0


@njit
def state_derivative_t(mt, dt, x, tau, w_thr, fee, v_f, a_f, xdot):
    """``state_derivative`` from Python."""
    state_derivative(unpack_model(mt), unpack_data(dt), x, tau, w_thr, fee, v_f, a_f, xdot)


# RK4 stage times within a step, in units of the step h: inputs that vary within a step
# are evaluated there, and stage k+1 is evaluated at x + node[k+1] h k_k
RK4_NODE = np.array([0.0, 0.5, 0.5, 1.0])


@njit(inline="always")
def fluid_at(v_f, a_f, s, out):
    """Fluid velocity s seconds after the step start: v_f + a_f s (a current linear over
    each step; a_f = 0 holds it), elementwise over arrays of one shape ((3,) or (n, 3),
    C-contiguous)."""
    o, v, a = out.reshape(-1), v_f.reshape(-1), a_f.reshape(-1)
    for i in range(o.shape[0]):
        o[i] = v[i] + a[i] * s


@njit
def rk4_steps(m, d, x, dt, n_steps, tau, w_thr, fee, v_f, a_f):
    """n_steps classical RK4 steps of size dt with the inputs held and the fluid velocity
    v_f + a_f s (s from the call's start; v_f, a_f (nb,3) per body); x is updated in place and the unit quaternion
    renormalised after every step."""
    n = x.shape[0]
    kk = np.empty((4, n))  # the four RK4 slopes
    xs = np.empty(n)
    vfs = np.empty_like(v_f)
    for j in range(n_steps):
        for stage in range(4):
            fluid_at(v_f, a_f, j * dt + RK4_NODE[stage] * dt, vfs)
            state_derivative(m, d, x if stage == 0 else xs, tau, w_thr, fee, vfs, a_f, kk[stage])
            if stage < 3:
                for i in range(n):
                    xs[i] = x[i] + RK4_NODE[stage + 1] * dt * kk[stage, i]
        for i in range(n):
            x[i] += dt / 6.0 * (kk[0, i] + 2.0 * kk[1, i] + 2.0 * kk[2, i] + kk[3, i])
        nrm = np.sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6])
        for i in range(X_Q, X_Q + 4):
            x[i] /= nrm


@njit
def rk4_steps_t(mt, dt_, x, dt, n_steps, tau, w_thr, fee, v_f, a_f):
    """``rk4_steps`` from Python."""
    rk4_steps(unpack_model(mt), unpack_data(dt_), x, dt, n_steps, tau, w_thr, fee, v_f, a_f)
