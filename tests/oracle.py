"""Independent reference for the tests: Pinocchio (used only here, as an oracle).

The system is rebuilt from the *specification* (not from our Model arrays) as a
Pinocchio model: a free-flyer vehicle, revolute-z / prismatic-z joints placed by the
modified DH transforms, and bodies with the wet inertia of the notes (mass m + rho V at
the CoG, rotational inertia I_g + I_a). Gravity, buoyancy, damping, fluid acceleration
and end-effector loads are computed here again from Pinocchio's placements and
velocities with plain numpy (eqs. 33-37), and applied as Pinocchio external forces.
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from uvmms_physics import spatial


def _dh(j):
    return spatial.dh_modified(j.alpha, j.a, j.theta, j.d)


def build_pin_model(spec):
    model = pin.Model()
    model.gravity = pin.Motion.Zero()  # gravity enters as an external force on m only
    rho = spec.environment.fluid_density
    bodies = []  # (joint id, BodySpec, ee offset or None)

    def inertia(b):
        return pin.Inertia(b.mass + rho * b.volume, np.array(b.center_of_gravity), b.inertia + b.added_inertia)

    if spec.vehicle.fixed:
        raise NotImplementedError("oracle covers floating vehicles")
    jv = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "vehicle")
    model.appendBodyToJoint(jv, inertia(spec.vehicle.body), pin.SE3.Identity())
    bodies.append((jv, spec.vehicle.body, None))
    for arm in spec.arms:
        parent = jv
        T_att = spatial.homogeneous(spatial.rot_from_rpy(*arm.attachment_rpy), arm.attachment_position)
        for j, joint in enumerate(arm.joints):
            T = (T_att if j == 0 else np.eye(4)) @ _dh(joint)
            jm = pin.JointModelRZ() if joint.type == "revolute" else pin.JointModelPZ()
            jid = model.addJoint(parent, jm, pin.SE3(T[:3, :3], T[:3, 3]), f"{arm.name}_j{j + 1}")
            model.appendBodyToJoint(jid, inertia(joint.link), pin.SE3.Identity())
            ee = arm.end_effector if j == len(arm.joints) - 1 else None
            bodies.append((jid, joint.link, ee))
            parent = jid
    return model, bodies


def _ext_force(spec, b, R, v, v_f, a_f):
    """Eqs. (33)-(37) at the body origin, body axes, [moment; force]; R world-from-body."""
    g, rho = spec.environment.gravity, spec.environment.fluid_density
    m_f = rho * b.volume
    zb = R.T @ np.array([0.0, 0.0, 1.0])
    w, vo = v[3:], v[:3]  # pinocchio: linear first
    r_g, r_b = np.asarray(b.center_of_gravity), np.asarray(b.center_of_buoyancy)
    v_g = vo + np.cross(w, r_g)
    f_w = b.mass * g * zb  # (33b)
    f_b = -m_f * g * zb  # (34b)
    f_d = -b.linear_damping @ (v_g - R.T @ v_f)  # (36b)
    n_d = -b.angular_damping @ w  # (36a)
    f_a = m_f * (R.T @ a_f)  # fluid-acceleration part of (35b): the added-mass reaction, at the CoG
    f_fk = rho * b.volume * (R.T @ a_f)  # Froude-Krylov rho V a_f at the CoB (beyond the paper; docs/hydrodynamics.md)
    f_at_g = f_w + f_d + f_a
    f_at_b = f_b + f_fk
    n = np.cross(r_g, f_at_g) + np.cross(r_b, f_at_b) + n_d
    return n, f_at_g + f_at_b


def pin_state(spec, p, Q, nu, q, qd):
    qp = np.concatenate([p, [Q[1], Q[2], Q[3], Q[0]], q])
    vp = np.concatenate([nu[3:], nu[:3], qd])
    return qp, vp


def external_forces(spec, model, data, bodies, qp, vp, w_thr, f_ee, v_f, a_f):
    pin.forwardKinematics(model, data, qp, vp)
    fext = pin.StdVec_Force()
    for _ in range(model.njoints):
        fext.append(pin.Force.Zero())
    arm = 0
    for idx, (jid, b, ee) in enumerate(bodies):
        R = data.oMi[jid].rotation
        v = data.v[jid].vector
        vf_i, af_i = (np.asarray(v_f)[idx], np.asarray(a_f)[idx]) if np.ndim(v_f) == 2 else (v_f, a_f)  # per body
        n, f = _ext_force(spec, b, R, v, vf_i, af_i)
        if idx == 0:
            n = n + w_thr[:3]
            f = f + w_thr[3:]
        if ee is not None:
            n_ee, f_ee_k = f_ee[arm, :3], f_ee[arm, 3:]
            f = f - f_ee_k
            n = n - n_ee + np.cross(ee, -f_ee_k)
            arm += 1
        fext[jid] = pin.Force(f, n)
    return fext


def forward_dynamics(spec, p, Q, nu, q, qd, tau, w_thr, f_ee, v_f, a_f):
    """Returns (a0 [angular; linear], qdd) from Pinocchio's ABA."""
    model, bodies = build_pin_model(spec)
    data = model.createData()
    qp, vp = pin_state(spec, p, Q, nu, q, qd)
    fext = external_forces(spec, model, data, bodies, qp, vp, w_thr, f_ee, v_f, a_f)
    ddq = pin.aba(model, data, qp, vp, np.concatenate([np.zeros(6), tau]), fext)
    return np.concatenate([ddq[3:6], ddq[:3]]), ddq[6:].copy()


def mass_matrix(spec, Q, q):
    """Joint-space mass matrix ordered [omega, v, q] like ours."""
    model, _ = build_pin_model(spec)
    data = model.createData()
    qp, _ = pin_state(spec, np.zeros(3), Q, np.zeros(6), q, np.zeros(len(q)))
    M = pin.crba(model, data, qp)
    M = np.triu(M) + np.triu(M, 1).T
    perm = np.r_[3, 4, 5, 0, 1, 2, 6:M.shape[0]]
    return M[np.ix_(perm, perm)]
