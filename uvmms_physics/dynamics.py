"""Public dynamics API: thin, checked wrappers around the compiled kernels.

State of the whole system (see ``docs/conventions.md``):
  p   (3,)  m      vehicle origin O_0 in the NED world frame, r_0/n^n
  Q   (4,)  -      unit quaternion (w, x, y, z), vehicle to world (R_0^n)
  nu  (6,)  rad/s, m/s   body twist [omega_0; v_0] in vehicle axes at O_0
  q   (nq,) rad or m     joint positions, arms concatenated
  qd  (nq,)              joint rates
Inputs: tau (nq,) joint torques/forces; w_thr (6,) thruster wrench [n; f] at O_0 in
vehicle axes (``thrust_wrench`` maps thruster forces to it, eq. 38); f_ee (K,6) wrench
[n_ee; f_ee] that each end effector exerts on the environment, last-link axes;
fluid_velocity, fluid_acceleration: (3,) uniform or (nb,3) per body (row i: body i at its
CoB, world axes; ``flow``), None for the system file's current.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import kernels
from .bodies import per_body
from .model import Data, Model, create_data


def _vec(x, n, name):
    a = np.ascontiguousarray(x, dtype=float)
    if a.shape != (n,):
        raise ValueError(f"{name}: expected shape ({n},), got {a.shape}")
    return a


def _fee(model: Model, f_ee):
    if f_ee is None:
        return np.zeros((model.n_arms, 6))
    a = np.ascontiguousarray(f_ee, dtype=float)
    if a.shape != (model.n_arms, 6):
        raise ValueError(f"f_ee: expected shape ({model.n_arms}, 6), got {a.shape}")
    return a


def _fluid(model: Model, v_f, a_f):
    """(nb,3) fluid velocity and acceleration per body (``flow.per_body``): None is the
    model's uniform current, (3,) the same for every body, (nb,3) one row per body."""
    v_f = per_body(model, model.fluid_velocity if v_f is None else v_f, "fluid_velocity")
    a_f = per_body(model, model.fluid_acceleration if a_f is None else a_f, "fluid_acceleration")
    return v_f, a_f


def thrust_wrench(model: Model, thrust: np.ndarray) -> np.ndarray:
    """Body wrench [n; f] at O_0 of the thruster forces (N), eq. (38). Reorders T's
    [F; M] rows into this package's [moment; force] convention."""
    T = model.thruster_matrix
    u = _vec(thrust, T.shape[1], "thrust")
    w = T @ u
    return np.concatenate([w[3:], w[:3]])


def forward_dynamics(model: Model, data: Data, p, Q, nu, q, qd, tau, w_thr, f_ee=None,
                     fluid_velocity=None, fluid_acceleration=None):
    """Accelerations from forces: returns ``(a0, qdd)``.

    a0 (6,) is d(nu)/dt, the vehicle's spatial acceleration in vehicle axes (the classical
    acceleration of O_0 is a0[3:] + omega x v, eq. 45); qdd (nq,). ``data`` also receives
    every joint wrench, M_a and b of each arm, and each arm's base wrench.
    """
    nq = model.nq
    v_f, a_f = _fluid(model, fluid_velocity, fluid_acceleration)
    kernels.aba_t(model.kernel, data.kernel,
                  _vec(p, 3, "p"), _vec(Q, 4, "Q"), _vec(nu, 6, "nu"), _vec(q, nq, "q"), _vec(qd, nq, "qd"),
                  _vec(tau, nq, "tau"), _vec(w_thr, 6, "w_thr"), _fee(model, f_ee), v_f, a_f)
    return data.a0.copy(), data.qdd.copy()


@dataclass(frozen=True)
class InverseDynamicsResult:
    tau: np.ndarray  # (nq,) joint torques/forces, eq. (31)
    w0: np.ndarray  # (6,) wrench at O_0, vehicle axes, that produces the motion (eq. 32)
    wA: np.ndarray  # (K,6) wrench the vehicle exerts on each arm at A_k, A_k axes
    w_arm_on_vehicle: np.ndarray  # (K,6) each arm's reaction on the vehicle at O_0, vehicle axes
    f: np.ndarray  # (nb,6) wrench [n_l; f_l] on each body through its joint, body axes (eq. 30)


def inverse_dynamics(model: Model, data: Data, p, Q, nu, q, qd, a0, qdd, f_ee=None,
                     fluid_velocity=None, fluid_acceleration=None) -> InverseDynamicsResult:
    """Forces from accelerations (the paper's Newton-Euler backward recursion)."""
    m = model
    v_f, a_f = _fluid(model, fluid_velocity, fluid_acceleration)
    _rnea(m, data, p, Q, nu, q, qd, a0, qdd, _fee(model, f_ee), v_f, a_f, True)
    w_on_v = -np.einsum("kji,kj->ki", m.XA, data.wA)
    return InverseDynamicsResult(tau=data.tau.copy(), w0=data.w0.copy(), wA=data.wA.copy(),
                                 w_arm_on_vehicle=w_on_v, f=data.f.copy())


def _rnea(m, data, p, Q, nu, q, qd, a0, qdd, fee, v_f, a_f, with_ext):
    nq = m.nq
    kernels.rnea_t(m.kernel, data.kernel,
                   _vec(p, 3, "p"), _vec(Q, 4, "Q"), _vec(nu, 6, "nu"), _vec(q, nq, "q"), _vec(qd, nq, "qd"),
                   _vec(a0, 6, "a0"), _vec(qdd, nq, "qdd"), fee, v_f, a_f, with_ext)


def mass_matrix(model: Model, data: Data, Q, q) -> np.ndarray:
    """Joint-space mass matrix (6+nq square) of the wet system, ordered [nu; qd] (added
    mass included: the paper's rho V and I_a, or Fossen's M_A).

    Built column by column from inverse dynamics without velocity or external forces
    (O(n^2); meant for analysis and tests, not for the time loop)."""
    n = 6 + model.nq
    M = np.zeros((n, n))
    zero6, zq = np.zeros(6), np.zeros(model.nq)
    fee = np.zeros((model.n_arms, 6))
    z3, zf = np.zeros(3), np.zeros((model.nb, 3))
    for j in range(n):
        e = np.zeros(n)
        e[j] = 1.0
        _rnea(model, data, z3, Q, zero6, q, zq, e[:6], e[6:], fee, zf, zf, False)
        M[:6, j] = data.w0
        M[6:, j] = data.tau
    return M


@dataclass(frozen=True)
class ArmOnBase:
    """One arm driven by the prescribed motion of its attachment frame A."""

    Ma: np.ndarray  # (6,6) articulated inertia at A, A axes (symmetric PSD)
    b: np.ndarray  # (6,) bias wrench at A: the base wrench w_A = Ma @ a_A + b
    qdd: np.ndarray | None  # (L,) joint accelerations (when a_A was given)
    wA: np.ndarray | None  # (6,) wrench the base exerts on the arm at A (arm's reaction: -wA)
    f: np.ndarray | None  # (L,6) wrench through every joint, link axes


def arm_on_moving_base(model: Model, data: Data, k: int, q, qd, tau, vA, RA, pA=None, aA=None,
                       f_ee=None, fluid_velocity=None, fluid_acceleration=None) -> ArmOnBase:
    """Arm k on a moving base: the building block of the intermediate approach (Alg. 4).

    q, qd, tau (L,) the arm's joints; vA (6,) twist of A in A axes; RA (3,3) world-from-A;
    pA (3,) A's origin in the world (only poses depend on it); aA (6,) spatial
    acceleration of A, optional: without it only M_a and b are computed.
    """
    if not 0 <= k < model.n_arms:
        raise ValueError(f"arm index {k} out of range 0..{model.n_arms - 1}")
    m = model
    lo, hi = int(m.arm_lo[k]), int(m.arm_hi[k])
    L = hi - lo
    v_f, a_f = _fluid(model, fluid_velocity, fluid_acceleration)
    fee = np.zeros(6) if f_ee is None else _vec(f_ee, 6, "f_ee")
    RA = np.ascontiguousarray(RA, dtype=float)
    if RA.shape != (3, 3):
        raise ValueError(f"RA: expected shape (3, 3), got {RA.shape}")
    q, qd, tau = _vec(q, L, "q"), _vec(qd, L, "qd"), _vec(tau, L, "tau")
    pA = np.zeros(3) if pA is None else _vec(pA, 3, "pA")
    vA = _vec(vA, 6, "vA")
    # the kernels index joints globally (joint j moves body j + 1): full-length joint arrays
    sl = slice(lo - 1, hi - 1)
    qf, qdf, tf = np.zeros(m.nq), np.zeros(m.nq), np.zeros(m.nq)
    qf[sl], qdf[sl], tf[sl] = q, qd, tau
    with_aA = aA is not None
    aA = _vec(aA, 6, "aA") if with_aA else np.zeros(6)
    kernels.arm_on_base_t(m.kernel, data.kernel, k, qf, qdf, tf, RA, pA, vA, fee, v_f, a_f, aA, with_aA)
    if not with_aA:
        return ArmOnBase(Ma=data.Ma[k].copy(), b=data.b[k].copy(), qdd=None, wA=None, f=None)
    wA = data.Ma[k] @ aA + data.b[k]
    return ArmOnBase(Ma=data.Ma[k].copy(), b=data.b[k].copy(), qdd=data.qdd[sl].copy(), wA=wA,
                     f=data.f[lo:hi].copy())


__all__ = ["forward_dynamics", "inverse_dynamics", "mass_matrix", "arm_on_moving_base", "thrust_wrench",
           "InverseDynamicsResult", "ArmOnBase", "create_data"]


@dataclass(frozen=True)
class Kinematics:
    """Forward recursion results (eqs. 15, 22-26) for every body (0 = vehicle)."""

    R: np.ndarray  # (nb,3,3) world-from-body rotations R_l^n
    p: np.ndarray  # (nb,3) m, body frame origins in the world
    twist: np.ndarray  # (nb,6) [omega_l; v_l] body axes at O_l
    acceleration: np.ndarray  # (nb,6) [alpha_l; a_l] body axes, a_l classical acceleration of O_l (paper's a_l)
    p_cog: np.ndarray  # (nb,3) m, CoG positions in the world (eq. 24b)
    v_cog: np.ndarray  # (nb,3) m/s, CoG velocities, body axes (eq. 25b)
    a_cog: np.ndarray  # (nb,3) m/s^2, CoG classical accelerations, body axes (eq. 26b)
    p_ee: np.ndarray  # (K,3) m, end-effector positions in the world (eq. 18)
    R_ee: np.ndarray  # (K,3,3) end-effector (last link) orientations


def forward_kinematics(model: Model, data: Data, p, Q, nu, q, qd, a0=None, qdd=None) -> Kinematics:
    """Poses, twists and accelerations of every frame and CoG. a0 (6,) is the vehicle's
    spatial acceleration d(nu)/dt, qdd (nq,) the joint accelerations (zero if omitted)."""
    m = model
    a0 = np.zeros(6) if a0 is None else a0
    qdd = np.zeros(m.nq) if qdd is None else qdd
    zf = np.zeros((m.nb, 3))
    _rnea(m, data, p, Q, nu, q, qd, a0, qdd, np.zeros((m.n_arms, 6)), zf, zf, False)
    w, v = data.v[:, :3], data.v[:, 3:]
    alpha, a_sp = data.a[:, :3], data.a[:, 3:]
    a_cl = a_sp + np.cross(w, v)  # eq. (45)
    rg = m.r_g
    v_cog = v + np.cross(w, rg)
    a_cog = a_cl + np.cross(alpha, rg) + np.cross(w, np.cross(w, rg))
    p_cog = data.pw + np.einsum("nij,nj->ni", data.Rw, rg)
    last = m.arm_hi - 1
    p_ee = data.pw[last] + np.einsum("kij,kj->ki", data.Rw[last], m.r_ee)
    return Kinematics(R=data.Rw.copy(), p=data.pw.copy(), twist=data.v.copy(),
                      acceleration=np.concatenate([alpha, a_cl], axis=1), p_cog=p_cog, v_cog=v_cog,
                      a_cog=a_cog, p_ee=p_ee, R_ee=data.Rw[last].copy())


def kinetic_energy(model: Model, data: Data, p, Q, nu, q, qd) -> float:
    """Kinetic energy (J) of the wet system: 1/2 sum v_i^T I_i v_i, added mass included,
    plus 1/2 armature qd^2 of the joints' rotors.

    For a Fossen body I_i = I_RB + M_A and v_i its absolute twist: the energy of body and
    fluid in still water (v_r = v at zero current), conserved without damping."""
    forward_kinematics(model, data, p, Q, nu, q, qd)
    T = 0.5 * float(np.einsum("ni,nij,nj->", data.v, model.I, data.v))
    if model.km.any_armature:  # the rotors: 1/2 armature qd^2 (reflected inertia)
        T += 0.5 * float(np.dot(model.armature, np.asarray(qd, float) ** 2))
    return T


def momentum(model: Model, data: Data, p, Q, nu, q, qd) -> np.ndarray:
    """Total spatial momentum [angular about the world origin; linear] (world axes) of the
    wet system: rigid bodies plus the fluid impulse of the added mass (I_i v_i, with
    I_i = I_RB + M_A for a Fossen body), absolute twists."""
    forward_kinematics(model, data, p, Q, nu, q, qd)
    h = np.einsum("nij,nj->ni", model.I, data.v)  # body-axes momentum about each O_i
    lin = np.einsum("nij,nj->ni", data.Rw, h[:, 3:])
    ang = np.einsum("nij,nj->ni", data.Rw, h[:, :3]) + np.cross(data.pw, lin)
    return np.concatenate([ang.sum(0), lin.sum(0)])


def static_joint_torques(model: Model, data: Data, Q, q) -> np.ndarray:
    """(nq,) joint torques/forces that hold the arms at rest at q against gravity and
    buoyancy, the vehicle at rest with attitude Q (4,), in still water: the inverse
    dynamics (eqs. 22-32) with every velocity and acceleration zero. At a joint pressed
    into its stop the stop's spring force is included (it helps hold the pose)."""
    z3, z6, zq, zf = np.zeros(3), np.zeros(6), np.zeros(model.nq), np.zeros((model.nb, 3))
    _rnea(model, data, z3, Q, z6, q, zq, z6, zq, np.zeros((model.n_arms, 6)), zf, zf, True)
    return data.tau.copy()
