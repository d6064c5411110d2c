"""A literal numpy transcription of the paper's Newton-Euler recursions (eqs. 22-37),
vector by vector, used only in tests to check the compiled spatial-algebra kernels
against the paper's own equations. Added mass read as in the notes: a_r is the CoG
acceleration relative to the fluid (eq. 35b), damping acts on the CoG velocity (36b);
plus the Froude-Krylov force rho V a_f at the CoB, which the paper leaves out.
"""
from __future__ import annotations

import numpy as np

from uvmms_physics import spatial

Z = np.array([0.0, 0.0, 1.0])


def _link_T(joint, qj):
    if joint.type == "revolute":
        return spatial.dh_modified(joint.alpha, joint.a, joint.theta + qj, joint.d)
    return spatial.dh_modified(joint.alpha, joint.a, joint.theta, joint.d + qj)


def _external(spec, b, Rn, w, v, a_g, alpha):
    """Eqs. (33)-(37) about the CoG, link axes: returns (f_e, n_e). Rn = R_l^n."""
    env = spec.environment
    g, m_f = env.gravity, env.fluid_density * b.volume
    zl = Rn.T @ Z
    r_g = np.asarray(b.center_of_gravity)
    f_w = b.mass * g * zl  # (33b)
    f_b = -m_f * g * zl  # (34b)
    n_b = np.cross(np.asarray(b.center_of_buoyancy) - r_g, f_b)  # (34a)
    n_a = -b.added_inertia @ alpha - np.cross(w, b.added_inertia @ w)  # (35a)
    a_r = a_g - Rn.T @ env.fluid_acceleration
    f_a = -m_f * a_r  # (35b)
    v_r = (v + np.cross(w, r_g)) - Rn.T @ env.fluid_velocity
    n_d = -b.angular_damping @ w  # (36a)
    f_d = -b.linear_damping @ v_r  # (36b)
    # beyond the paper: the Froude-Krylov force rho V a_f at the CoB (docs/hydrodynamics.md)
    f_fk = m_f * (Rn.T @ env.fluid_acceleration)
    n_fk = np.cross(np.asarray(b.center_of_buoyancy) - r_g, f_fk)
    return f_w + f_b + f_a + f_d + f_fk, n_b + n_a + n_d + n_fk  # (37), with the erratum n_d


def inverse_dynamics(spec, R0n, nu, nu_dot, q, qd, qdd, f_ee):
    """Returns (tau, w0 [n_0; f_0], joint wrenches list of (n_l, f_l) per body)."""
    w0, v0 = nu[:3], nu[3:]
    alpha0 = nu_dot[:3]
    a0 = nu_dot[3:] + np.cross(w0, v0)  # eq. (45): classical acceleration of O_0
    tau = []
    wrenches = []
    f_tr = np.zeros(3)
    n_tr = np.zeros(3)
    vb = spec.vehicle.body
    r_g0 = np.asarray(vb.center_of_gravity)
    j0 = 0
    for k, arm in enumerate(spec.arms):
        L = len(arm.joints)
        T_att = spatial.homogeneous(spatial.rot_from_rpy(*arm.attachment_rpy), arm.attachment_position)
        Rs, rs, ws, vs, als, as_, ags = [], [], [], [], [], [], []
        Rn_prev, w_p, v_p, al_p, a_p = R0n, w0, v0, alpha0, a0
        for l, joint in enumerate(arm.joints):
            T = _link_T(joint, q[j0 + l])
            if l == 0:
                T = T_att @ T
            R, r = T[:3, :3], T[:3, 3]  # R_l^{l-1}, r_{l/l-1}^{l-1}
            rev = 1.0 if joint.type == "revolute" else 0.0
            qdl, qddl = qd[j0 + l], qdd[j0 + l]
            Rt = R.T
            w = Rt @ w_p + Z * qdl * rev  # (22a)
            v = Rt @ (v_p + np.cross(w_p, r)) + Z * qdl * (1 - rev)  # (22b)
            al = Rt @ al_p + (Z * qddl + np.cross(Rt @ w_p, Z * qdl)) * rev  # (23a)
            a = (Rt @ (a_p + np.cross(al_p, r) + np.cross(w_p, np.cross(w_p, r)))
                 + (Z * qddl + 2 * np.cross(Rt @ w_p, Z * qdl)) * (1 - rev))  # (23b)
            r_g = np.asarray(joint.link.center_of_gravity)
            a_g = a + np.cross(al, r_g) + np.cross(w, np.cross(w, r_g))  # (26b)
            Rn = Rn_prev @ R  # (15a)
            Rs.append((R, Rn)); rs.append(r); ws.append(w); vs.append(v); als.append(al); as_.append(a)
            ags.append(a_g)
            Rn_prev, w_p, v_p, al_p, a_p = Rn, w, v, al, a
        # backward recursion (eq. 30) from the end effector loads
        f_next, n_next = f_ee[k, 3:].copy(), f_ee[k, :3].copy()
        R_next, r_next = np.eye(3), np.asarray(arm.end_effector)
        arm_wr = [None] * L
        arm_tau = [0.0] * L
        for l in range(L - 1, -1, -1):
            b = arm.joints[l].link
            R, Rn = Rs[l]
            r_g = np.asarray(b.center_of_gravity)
            F_g = b.mass * ags[l]  # (29b)
            N_g = b.inertia @ als[l] + np.cross(ws[l], b.inertia @ ws[l])  # (29a)
            f_e, n_e = _external(spec, b, Rn, ws[l], vs[l], ags[l], als[l])
            f = F_g + R_next @ f_next - f_e  # (30b)
            r_lg = -r_g  # r_{l/g_l}
            r_ng = r_next - r_g  # r_{l+1/g_l}
            n = N_g + R_next @ n_next - np.cross(r_lg, f) + np.cross(r_ng, R_next @ f_next) - n_e  # (30a)
            arm_wr[l] = (n, f)
            arm_tau[l] = float(n @ Z) if arm.joints[l].type == "revolute" else float(f @ Z)  # (31)
            f_next, n_next, R_next, r_next = f, n, R, rs[l]
        # total reaction on the vehicle (Algorithm 3), about g_0
        R1, _ = Rs[0]
        n1, f1 = arm_wr[0]
        f_tr += R1 @ f1
        n_tr += R1 @ n1 + np.cross(rs[0] - r_g0, R1 @ f1)
        tau.extend(arm_tau)
        wrenches.extend(arm_wr)
        j0 += L
    a_g0 = a0 + np.cross(alpha0, r_g0) + np.cross(w0, np.cross(w0, r_g0))
    F_g0 = vb.mass * a_g0
    N_g0 = vb.inertia @ alpha0 + np.cross(w0, vb.inertia @ w0)
    f_e0, n_e0 = _external(spec, vb, R0n, w0, v0, a_g0, alpha0)
    f_0 = F_g0 + f_tr - f_e0  # (32b)
    r_0g = -r_g0
    n_0 = N_g0 + n_tr - np.cross(r_0g, f_0) - n_e0  # (32a)
    return np.array(tau), np.concatenate([n_0, f_0]), wrenches
