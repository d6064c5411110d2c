"""The whole system linearised at rest: mass, stiffness and damping matrices.

    M x_ddot + C x_dot + K x = f

about a configuration (vehicle attitude Q, joints q), in the coordinates [rotation about
the body axes, translation, q] with rates [nu; qd] (nu = [omega; v], body axes). M is the
wet mass matrix (added mass included); K and C are the derivatives of the inverse
dynamics' generalised force with respect to the coordinates and their rates at rest
(central differences): gravity, buoyancy and hydrostatic restoring, stops in contact;
linear damping (hydrodynamic, viscous joint friction). Quadratic damping is zero at rest
and Coulomb friction is left out. Used by the hand check (natural periods) and by the
scenario's gain check (uvmms_control/gain_check.py).
"""
from __future__ import annotations

import numpy as np


def linearised(model, Q, q) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(M, K, C), each (n, n) with n = 6 + nq, of the whole system linearised at rest at
    (Q, q): coordinates [rotation about the body axes, translation, q] with rates [nu; qd]
    (nu = [omega; v], body axes). M the wet mass matrix; K = d tau / d x and C = d tau / d xdot
    of the inverse dynamics' generalised force (central differences; quadratic damping is
    zero at rest, Coulomb friction is left out). A fixed vehicle keeps only the joints."""
    from . import spatial
    from .dynamics import inverse_dynamics, mass_matrix
    from .model import create_data
    data = create_data(model)
    n = 6 + model.nq
    M = mass_matrix(model, data, Q, q)
    z6, zq, p0 = np.zeros(6), np.zeros(model.nq), np.zeros(3)
    R0 = spatial.quat_to_rot(Q)

    def gen(dx=None, dv=None):
        Qx, px, qx = Q, p0, q
        nu, qd = z6, zq
        if dx is not None:
            i, e = dx
            if i < 3:
                dR = (spatial.rot_x, spatial.rot_y, spatial.rot_z)[i](e)
                Qx = spatial.rot_to_quat(R0 @ dR)
            elif i < 6:
                px = p0.copy()
                px[i - 3] = e  # (a translation changes no force; kept for completeness)
            else:
                qx = q.copy()
                qx[i - 6] += e
        if dv is not None:
            i, e = dv
            if i < 6:
                nu = z6.copy()
                nu[i] = e
            else:
                qd = zq.copy()
                qd[i - 6] = e
        r = inverse_dynamics(model, data, px, Qx, nu, qx, qd, z6, zq)
        return np.concatenate([r.w0, r.tau])

    eps = 1e-6
    K, C = np.zeros((n, n)), np.zeros((n, n))
    for i in range(n):
        K[:, i] = (gen(dx=(i, eps)) - gen(dx=(i, -eps))) / (2 * eps)
        C[:, i] = (gen(dv=(i, eps)) - gen(dv=(i, -eps))) / (2 * eps)
    if model.fixed_base:
        return M[6:, 6:], K[6:, 6:], C[6:, 6:]
    return M, K, C
