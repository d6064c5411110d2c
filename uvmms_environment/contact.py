"""Compliant contact of spheres (points: radius 0) with the seabed: a penalty spring and
damper along the bottom's normal and regularised Coulomb friction along it, as in
MuJoCo's soft contacts or Hunt-Crossley-type penalty models (here linear: Kelvin-Voigt):

    delta = r - h                              penetration (m), h: height of the centre
    f_n   = max(0, k delta + c delta_dot)      (N), never pulling
    f_t   = -mu f_n v_t / sqrt(|v_t|^2 + v_eps^2)  (N), v_t: slip velocity on the bottom

The regularisation makes friction a smooth function of the slip: below the sticking limit
a body creeps at v = v_eps s / sqrt(1 - s^2), s = (tangential load) / (mu f_n); above it
friction is mu f_n (1 - v_eps^2 / (2 v^2) + ...).

The forces are sampled at the communication points and held over the step (in the units
and the monolithic reference alike); ``max_stable_stiffness`` gives the stiffness such a
held force allows at a step, for a mass and a damping.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .seabed import Seabed


@dataclasses.dataclass(frozen=True)
class ContactModel:
    stiffness: float  # N/m, k (per contact point)
    damping: float  # N s/m, c (per contact point)
    friction: float  # mu (Coulomb)
    slip_velocity: float = 1.0e-3  # m/s, v_eps: the regularisation


def point_forces(model: ContactModel, seabed: Seabed, p, v, radius):
    """Contact forces on spheres at centres p (n, 3) m moving at v (n, 3) m/s (world) with
    radii (n,) m: (forces (n, 3) N world at the contact, normal forces (n,) N, slip speeds
    (n,) m/s). Points off the bottom get zeros."""
    f, fn, slip, _ = _forces(model, seabed, np.atleast_2d(np.asarray(p, float)), np.atleast_2d(np.asarray(v, float)),
                             np.asarray(radius, float))
    return f, fn, slip


def _forces(model, seabed, p, v, radius):
    """``point_forces`` and the bottom's normal at the points (n, 3)."""
    h, n = seabed.height_and_normal(p)
    delta = radius - h
    vn = np.einsum("ij,ij->i", v, n)
    fn = np.where(delta > 0, np.maximum(0.0, model.stiffness * delta - model.damping * vn), 0.0)
    vt = v - vn[:, None] * n
    slip = np.sqrt(np.einsum("ij,ij->i", vt, vt))
    ft = (-model.friction * fn / np.sqrt(slip * slip + model.slip_velocity ** 2))[:, None] * vt
    return fn[:, None] * n + ft, fn, np.where(fn > 0, slip, 0.0), n


def _cross(a, b):
    """Row-wise a x b of (n, 3) arrays (np.cross's axis handling costs more than the products)."""
    return np.stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1], a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                     a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]], axis=1)


def body_wrench(model: ContactModel, seabed: Seabed, p, R, v_lin, omega, points, radii):
    """The contact wrench on a rigid body at its origin, body axes [n (N.m); f (N)] (6,),
    from the body's position p (3,) and rotation R (3, 3) (body to world), the velocity of
    its origin v_lin (3,) and angular velocity omega (3,), both world, and its contact
    spheres: centres ``points`` (n, 3) in body axes, ``radii`` (n,). Also returns the
    normal forces (n,) and slip speeds (n,). The contact force acts at the sphere's lowest
    point (centre - r n)."""
    pts = np.atleast_2d(np.asarray(points, float))
    rad = np.asarray(radii, float)
    r_w = pts @ R.T  # lever arms, world
    pw = p + r_w
    vw = v_lin + _cross(np.broadcast_to(omega, r_w.shape), r_w)
    f, fn, slip, n = _forces(model, seabed, pw, vw, rad)
    arm = r_w - rad[:, None] * n
    F = f.sum(axis=0)
    M = _cross(arm, f).sum(axis=0)
    return np.concatenate([R.T @ M, R.T @ F]), fn, slip


def stable_held(mass: float, stiffness: float, damping: float, step: float) -> bool:
    """Whether a body of ``mass`` (kg) on one contact of stiffness k and damping c, the
    force sampled and held over ``step`` h (the body integrated exactly in between), decays:
    the spectral radius of x+ = x + h v + h^2/2 a, v+ = v + h a, a = -(k x + c v) / m is
    below 1. An undamped held spring always gains energy (det = 1 + k h^2 / (2 m))."""
    w2, z2 = stiffness / mass, damping / mass
    M = np.array([[1 - w2 * step ** 2 / 2, step - z2 * step ** 2 / 2], [-w2 * step, 1 - z2 * step]])
    return bool(np.max(np.abs(np.linalg.eigvals(M))) < 1.0 - 1e-12)


def max_stable_stiffness(mass: float, damping: float, step: float) -> float:
    """The largest stiffness (N/m) a step h allows for a held contact on ``mass`` with
    ``damping`` (bisection on ``stable_held``); 0 when none is stable (no damping)."""
    if damping <= 0 or mass <= 0 or step <= 0:
        return 0.0
    lo, hi = 0.0, 1.0
    while stable_held(mass, hi, damping, step) and hi < 1e15:
        lo, hi = hi, hi * 2
    if lo == 0.0 and not stable_held(mass, hi * 1e-12, damping, step):
        return 0.0
    for _ in range(80):
        mid = math.sqrt(lo * hi) if lo > 0 else hi / 2
        if stable_held(mass, mid, damping, step):
            lo = mid
        else:
            hi = mid
        if hi / max(lo, 1e-300) < 1 + 1e-6:
            break
    return lo
