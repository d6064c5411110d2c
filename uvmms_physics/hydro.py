"""Fossen's 6-DOF hydrodynamics of one body (Fossen, Handbook of Marine Craft
Hydrodynamics and Motion Control, 2011, eqs. 6.3, 6.43-6.46, 7.19 and Sec. 8.3 for the
current).

Build time (``fossen_at_origin``): the spec's matrices, given in Fossen's DOF order
[linear; angular] about a reference frame R, become spatial [angular; linear] matrices at
the body origin in body axes: M_A0 = X^T M_A,R X and D_l0 = X^T D_l,R X, with X the motion
transform body -> R. The quadratic damping stays at R (it is not a congruence), so d_q and
X are kept.

Run time (``fossen_wrench``): the hydrodynamic and restoring wrench at the body origin,
with the relative twist v_r = v - v_c, v_c = [0; R^T v_f] (irrotational current):
    - v_r x* (M_A0 v_r)            C_A(nu_r) nu_r (Fossen 6.43; the spatial force cross
                                   product is Kirchhoff's [w x h + v x p; w x p])
    + M_A0 a_c                     from M_A nu_r_dot = M_A (nu_dot - nu_c_dot), a_c =
                                   [0; -omega x (R^T v_f) + R^T a_f] (Fossen 8.3)
    - D_l0 v_r - X^T (d_q .* |X v_r| .* X v_r)     D(nu_r) nu_r (Fossen 7.19, 6.63-6.64)
    + gravity m g at the CoG and buoyancy -rho V g at the CoB   g(eta) (Fossen 4.6)
    + rho V R^T a_f at the CoB     the Froude-Krylov force of the fluid's acceleration
                                   (the pressure gradient rho Dv_f/Dt over the displaced
                                   volume; Newman 1977, ch. 4; Morison et al. 1950), not
                                   part of Fossen's equations of motion; added only where
                                   a_f != 0, so a constant current runs the same bits
The accelerations see I_RB + M_A0; the rigid body's own velocity product v x* (I_RB v)
is the generic bias term of the kernels. A neutrally buoyant body (m = rho V, CoG = CoB)
released at the fluid's velocity then follows a uniformly accelerating fluid exactly:
(I_RB + M_A0) [0; R^T a_f] = M_A0 a_c + rho V [r_b x; 1] R^T a_f at omega = 0
(docs/hydrodynamics.md, "Fluid acceleration").
"""
from __future__ import annotations

import numpy as np

from . import spatial
from ._jit import njit
from .system_file import FossenHydro

# Fossen's DOF order (surge, sway, heave, roll, pitch, yaw) = [linear; angular]: spatial
# index s holds Fossen index _FOSSEN_OF_SPATIAL[s]
_FOSSEN_OF_SPATIAL = np.array([3, 4, 5, 0, 1, 2])


def to_spatial_order(A: np.ndarray) -> np.ndarray:
    """A (6,6) or (6,) in Fossen's [linear; angular] order -> [angular; linear]."""
    p = _FOSSEN_OF_SPATIAL
    return A[np.ix_(p, p)] if A.ndim == 2 else A[p]


def fossen_at_origin(h: FossenHydro):
    """(M_A0 (6,6), D_l0 (6,6), X_R (6,6), d_q (6,)): added mass and linear damping at the
    body origin in body axes, spatial order; X_R the motion transform body -> R; d_q in
    spatial order at R."""
    T_bR = spatial.homogeneous(spatial.rot_from_rpy(*h.reference_rpy), np.asarray(h.reference_point, float))
    X = spatial.motion_transform(T_bR)
    M_A0 = X.T @ to_spatial_order(np.asarray(h.added_mass, float)) @ X
    D_l0 = X.T @ to_spatial_order(np.asarray(h.linear_damping, float)) @ X
    M_A0 = 0.5 * (M_A0 + M_A0.T)  # symmetric by construction; remove rounding asymmetry
    return M_A0, D_l0, X, to_spatial_order(np.asarray(h.quadratic_damping, float))


def quadratic_parts(h: FossenHydro) -> tuple[np.ndarray, np.ndarray]:
    """(X_R (6P, 6), d_q (6P,)): the P quadratic damping terms of ``h`` (its own, then
    ``extra_quadratic``), each the motion transform body -> its frame and its d_q in
    spatial order (``fossen_wrench`` sums them)."""
    X, d = [fossen_at_origin(h)[2]], [to_spatial_order(np.asarray(h.quadratic_damping, float))]
    for d_q, point, rpy in h.extra_quadratic:
        X.append(spatial.motion_transform(spatial.homogeneous(spatial.rot_from_rpy(*rpy), np.asarray(point, float))))
        d.append(to_spatial_order(np.asarray(d_q, float)))
    return np.vstack(X), np.concatenate(d)


@njit
def restoring_wrench(R, mass, m_f, r_g, r_b, g, out):
    """out = gravity m g at the CoG + buoyancy -m_f g at the CoB, body origin, body axes
    (NED: world z down; eqs. 34 of the paper, Fossen's g(eta))."""
    zb0, zb1, zb2 = R[2, 0], R[2, 1], R[2, 2]  # world z in body axes = R^T e_z
    Fg0, Fg1, Fg2 = mass * g * zb0, mass * g * zb1, mass * g * zb2
    Fb0, Fb1, Fb2 = -m_f * g * zb0, -m_f * g * zb1, -m_f * g * zb2
    out[0] = r_g[1] * Fg2 - r_g[2] * Fg1 + r_b[1] * Fb2 - r_b[2] * Fb1
    out[1] = r_g[2] * Fg0 - r_g[0] * Fg2 + r_b[2] * Fb0 - r_b[0] * Fb2
    out[2] = r_g[0] * Fg1 - r_g[1] * Fg0 + r_b[0] * Fb1 - r_b[1] * Fb0
    out[3] = Fg0 + Fb0
    out[4] = Fg1 + Fb1
    out[5] = Fg2 + Fb2


@njit(inline="always")
def froude_krylov_add(R, m_f, r_b, a_f, out):
    """out += the Froude-Krylov wrench of a uniform fluid acceleration a_f (3,, world axes)
    on a body of displaced mass m_f = rho V: the force F = m_f R^T a_f at the CoB r_b, in
    body axes at the body origin, [r_b x F; F] (the pressure gradient -grad p = rho
    (Dv_f/Dt - g) over the volume, whose -rho g part is the buoyancy; Newman 1977, ch. 4)."""
    F0 = m_f * (R[0, 0] * a_f[0] + R[1, 0] * a_f[1] + R[2, 0] * a_f[2])
    F1 = m_f * (R[0, 1] * a_f[0] + R[1, 1] * a_f[1] + R[2, 1] * a_f[2])
    F2 = m_f * (R[0, 2] * a_f[0] + R[1, 2] * a_f[1] + R[2, 2] * a_f[2])
    out[0] += r_b[1] * F2 - r_b[2] * F1
    out[1] += r_b[2] * F0 - r_b[0] * F2
    out[2] += r_b[0] * F1 - r_b[1] * F0
    out[3] += F0
    out[4] += F1
    out[5] += F2


@njit
def _row6(A, r, x0, x1, x2, x3, x4, x5):
    """A[r, :] @ x for x given as six scalars."""
    return (A[r, 0] * x0 + A[r, 1] * x1 + A[r, 2] * x2) + (A[r, 3] * x3 + A[r, 4] * x4 + A[r, 5] * x5)


@njit
def _col6(A, c, y0, y1, y2, y3, y4, y5, o=0):
    """A[o:o+6, c] @ y (a row of A^T y) for y given as six scalars."""
    return (A[o, c] * y0 + A[o + 1, c] * y1 + A[o + 2, c] * y2) + (A[o + 3, c] * y3 + A[o + 4, c] * y4
                                                                  + A[o + 5, c] * y5)


@njit
def fossen_wrench(M_A, D_l, X_R, d_q, R, v, mass, m_f, r_g, r_b, g, v_f, a_f, out):
    """Hydrodynamic + restoring wrench of one Fossen body at its origin (see module doc).

    M_A, D_l (6,6) from ``fossen_at_origin``, X_R (6P,6), d_q (6P,) its P quadratic
    damping terms (``quadratic_parts``; P = 1: ``fossen_at_origin``'s); R (3,3) world-from-body;
    v (6,) body twist; v_f, a_f (3,) fluid velocity and acceleration, world axes.
    Scalars only (no temporary arrays): this runs once per Fossen body per evaluation."""
    restoring_wrench(R, mass, m_f, r_g, r_b, g, out)
    w0, w1, w2 = v[0], v[1], v[2]
    u0 = R[0, 0] * v_f[0] + R[1, 0] * v_f[1] + R[2, 0] * v_f[2]  # u = R^T v_f, the current in body axes
    u1 = R[0, 1] * v_f[0] + R[1, 1] * v_f[1] + R[2, 1] * v_f[2]
    u2 = R[0, 2] * v_f[0] + R[1, 2] * v_f[1] + R[2, 2] * v_f[2]
    r3, r4, r5 = v[3] - u0, v[4] - u1, v[5] - u2  # v_r = [omega; v - u]
    # a_c = [0; -omega x u + R^T a_f]
    c3 = -(w1 * u2 - w2 * u1) + R[0, 0] * a_f[0] + R[1, 0] * a_f[1] + R[2, 0] * a_f[2]
    c4 = -(w2 * u0 - w0 * u2) + R[0, 1] * a_f[0] + R[1, 1] * a_f[1] + R[2, 1] * a_f[2]
    c5 = -(w0 * u1 - w1 * u0) + R[0, 2] * a_f[0] + R[1, 2] * a_f[1] + R[2, 2] * a_f[2]
    # fluid impulse h = M_A0 v_r
    h0, h1, h2 = _row6(M_A, 0, w0, w1, w2, r3, r4, r5), _row6(M_A, 1, w0, w1, w2, r3, r4, r5), \
        _row6(M_A, 2, w0, w1, w2, r3, r4, r5)
    h3, h4, h5 = _row6(M_A, 3, w0, w1, w2, r3, r4, r5), _row6(M_A, 4, w0, w1, w2, r3, r4, r5), \
        _row6(M_A, 5, w0, w1, w2, r3, r4, r5)
    # - v_r x* h = -[w x h_ang + v_r x h_lin; w x h_lin]   (Fossen 6.43, C_A(nu_r) nu_r)
    out[0] -= w1 * h2 - w2 * h1 + r4 * h5 - r5 * h4
    out[1] -= w2 * h0 - w0 * h2 + r5 * h3 - r3 * h5
    out[2] -= w0 * h1 - w1 * h0 + r3 * h4 - r4 * h3
    out[3] -= w1 * h5 - w2 * h4
    out[4] -= w2 * h3 - w0 * h5
    out[5] -= w0 * h4 - w1 * h3
    # + M_A0 a_c - D_l0 v_r  (a_c has no angular part)
    for r in range(6):
        out[r] += _row6(M_A, r, 0.0, 0.0, 0.0, c3, c4, c5) - _row6(D_l, r, w0, w1, w2, r3, r4, r5)
    # - sum_p X_p^T (d_p .* |X_p v_r| .* X_p v_r): the quadratic damping at each term's frame R_p
    for o in range(0, X_R.shape[0], 6):
        n0, n1, n2 = _row6(X_R, o, w0, w1, w2, r3, r4, r5), _row6(X_R, o + 1, w0, w1, w2, r3, r4, r5), \
            _row6(X_R, o + 2, w0, w1, w2, r3, r4, r5)
        n3, n4, n5 = _row6(X_R, o + 3, w0, w1, w2, r3, r4, r5), _row6(X_R, o + 4, w0, w1, w2, r3, r4, r5), \
            _row6(X_R, o + 5, w0, w1, w2, r3, r4, r5)
        q0, q1, q2 = -d_q[o] * abs(n0) * n0, -d_q[o + 1] * abs(n1) * n1, -d_q[o + 2] * abs(n2) * n2
        q3, q4, q5 = -d_q[o + 3] * abs(n3) * n3, -d_q[o + 4] * abs(n4) * n4, -d_q[o + 5] * abs(n5) * n5
        for c in range(6):
            out[c] += _col6(X_R, c, q0, q1, q2, q3, q4, q5, o)
    if a_f[0] != 0.0 or a_f[1] != 0.0 or a_f[2] != 0.0:
        froude_krylov_add(R, m_f, r_b, a_f, out)  # rho V R^T a_f at the CoB
