"""What a user checks by hand before a run (``uvmms validate``): weight and buoyancy, the
whole system's CoG and CoB, static trim, wet inertia and natural periods; per joint its wet
effective inertia, the static torque that holds it at q = 0 against its effort limit, and
its natural period where gravity and buoyancy give it one; the thrust each DOF can have.

All at the initial configuration: vehicle frame O_0 at the world origin, upright, every
joint at q = 0 and locked (the arms do not move). Poses come from the physics package's
forward kinematics, the inertia from its mass matrix.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import spatial
from .dynamics import forward_kinematics, mass_matrix
from .hydro import to_spatial_order as to_fossen_order  # the swap is its own inverse
from .hydro_block import DOF
from .model import Model, build_model, create_data
from .plausibility import bodies as plausibility_bodies
from .system_file import SystemSpec



@dataclass(frozen=True)
class HandCheck:
    groups: tuple[tuple[str, float, float], ...]  # (vehicle / arm name, weight N, buoyancy N)
    weight: float  # N, W = g sum m
    buoyancy: float  # N, B = rho g sum V
    r_G: np.ndarray  # (3,) m, whole-system CoG in O_0
    r_B: np.ndarray  # (3,) m, whole-system CoB in O_0 (the CoG if nothing displaces fluid)
    trim: tuple[float, float] | None  # (roll, pitch) rad of static equilibrium; None: no restoring moment
    stiffness: float  # N m/rad, roll and pitch restoring stiffness about the CoG, upright: B (z_G - z_B)
    wet_inertia: np.ndarray  # (6,) surge..yaw, kg and kg m^2, about the CoG, vehicle axes
    periods: dict  # dof -> s, or None (no restoring)
    fixed: bool = False  # the vehicle is held (vehicle.fixed): net force, trim and periods are as if free
    joints: tuple = ()  # JointCheck per joint, arm by arm
    thrust: tuple | None = None  # ((min, max) per DOF surge..yaw, N and N m) of the thrusters; None: none


@dataclass(frozen=True)
class JointCheck:
    arm: str
    joint: int  # 1-based
    unit: str  # "kg m^2" or "kg"
    J_free: float  # wet effective inertia, everything else free: 1 / (M^-1)_jj
    J_locked: float  # wet inertia with every other joint and the vehicle locked: M_jj
    tau_static: float  # N m or N, what holds the joint at q = 0 against gravity and buoyancy
    effort_limit: float  # N m or N (inf: none)
    stiffness: float  # N m/rad or N/m, d tau_static / dq (gravity and buoyancy)
    period: float | None  # s, 2 pi sqrt(J_locked / stiffness) where stiffness > 0


def thrust_capacity(T, u_min, u_max) -> tuple | None:
    """((lowest, highest) of each body wrench component alone, the other five zero) that the
    thrusters can give within their bounds (linear programmes, scipy's HiGHS); None without
    thrusters; +-inf where a bound is missing."""
    from scipy.optimize import linprog
    T = np.asarray(T, dtype=float)
    n = T.shape[1]
    if n == 0:
        return None
    if not (np.all(np.isfinite(u_min)) and np.all(np.isfinite(u_max))):
        return tuple((-math.inf, math.inf) for _ in range(6))
    out = []
    for i in range(6):  # rows Fx Fy Fz Mx My Mz: Fossen's order already
        others = [j for j in range(6) if j != i]
        ext = []
        for sign in (1.0, -1.0):
            res = linprog(-sign * T[i], A_eq=T[others], b_eq=np.zeros(5), bounds=list(zip(u_min, u_max)),
                          method="highs")
            ext.append(sign * -res.fun if res.status == 0 else 0.0)
        out.append((min(ext[1], 0.0), max(ext[0], 0.0)))
    return tuple(out)


def wet_inertia_at_origin(model: Model, data) -> np.ndarray:
    """6x6 wet inertia of the whole system (joints locked) at O_0, [angular; linear]: the
    mass matrix's vehicle block at q = 0 (the model's inertias hold rho V and I_a for paper
    bodies, I_RB + M_A for Fossen bodies)."""
    return mass_matrix(model, data, np.array([1.0, 0, 0, 0]), np.zeros(model.nq))[:6, :6]


def hand_check(spec: SystemSpec, model: Model | None = None) -> HandCheck:
    model = build_model(spec) if model is None else model
    data = create_data(model)
    z3, z6, zq = np.zeros(3), np.zeros(6), np.zeros(model.nq)
    kin = forward_kinematics(model, data, z3, np.array([1.0, 0, 0, 0]), z6, zq, zq)
    g, rho = spec.environment.gravity, spec.environment.fluid_density
    bodies = [b for _, b in plausibility_bodies(spec)]
    m = np.array([b.mass for b in bodies])
    V = np.array([b.volume for b in bodies])
    p_cob = kin.p + np.einsum("nij,nj->ni", kin.R, np.array([b.center_of_buoyancy for b in bodies]))
    groups = [("vehicle", g * m[0], rho * g * V[0])]
    for k, name in enumerate(model.arm_names):
        sl = slice(int(model.arm_lo[k]), int(model.arm_hi[k]))
        groups.append((name, g * m[sl].sum(), rho * g * V[sl].sum()))
    W, B = g * m.sum(), rho * g * V.sum()
    r_G = m @ kin.p_cog / m.sum()
    r_B = V @ p_cob / V.sum() if V.sum() > 0 else r_G.copy()

    # moments about the CoG (the net vertical force B - W held through it, e.g. by depth
    # control): only buoyancy turns the system, towards "down" along r_G - r_B
    BG = r_G - r_B
    trim = None
    if B > 0 and np.linalg.norm(BG) > 1e-9:
        down = BG / np.linalg.norm(BG)  # R^T e_z = [-sin(theta), cos(theta) sin(phi), cos(theta) cos(phi)]
        trim = (math.atan2(down[1], down[2]), math.asin(float(np.clip(-down[0], -1.0, 1.0))))
    K = B * BG[2]  # linearised restoring moment per rad of roll (and of pitch), upright

    M_O = wet_inertia_at_origin(model, data)
    XG_inv = spatial.motion_transform(spatial.homogeneous(np.eye(3), -r_G))  # G -> O_0 (same axes)
    M_G = XG_inv.T @ M_O @ XG_inv
    d = np.diag(M_G)
    wet = to_fossen_order(d)
    period = (lambda J: 2 * math.pi * math.sqrt(J / K)) if K > 0 else (lambda J: None)
    periods = {"heave": None, "roll": period(wet[3]), "pitch": period(wet[4])}
    joints = _joint_checks(spec, model)
    thrust = thrust_capacity(spec.vehicle.thruster_matrix, spec.vehicle.thruster_min, spec.vehicle.thruster_max)
    return HandCheck(groups=tuple(groups), weight=W, buoyancy=B, r_G=r_G, r_B=r_B, trim=trim, stiffness=K,
                     wet_inertia=wet, periods=periods, fixed=spec.vehicle.fixed, joints=joints, thrust=thrust)


def _joint_checks(spec: SystemSpec, model: Model) -> tuple:
    from .linearise import linearised
    from .model import PRISMATIC
    if model.nq == 0:
        return ()
    Q, q = np.array([1.0, 0, 0, 0]), np.zeros(model.nq)
    M, Kmat, _ = linearised(model, Q, q)
    off = 0 if model.fixed_base else 6
    J_free = 1.0 / np.diag(np.linalg.inv(M))[off:]
    J_lock = np.diag(M)[off:]
    kstat = np.diag(Kmat)[off:]
    from .dynamics import inverse_dynamics
    data = create_data(model)
    z3, z6 = np.zeros(3), np.zeros(6)
    tau = inverse_dynamics(model, data, z3, Q, z6, q, q, z6, q).tau
    out = []
    for k, arm in enumerate(spec.arms):
        lo = int(model.arm_lo[k]) - 1
        for j, joint in enumerate(arm.joints):
            i = lo + j
            unit = "kg" if int(model.jtype[i + 1]) == PRISMATIC else "kg m^2"
            per = 2 * math.pi * math.sqrt(J_lock[i] / kstat[i]) if kstat[i] > 0 else None
            out.append(JointCheck(arm=arm.name, joint=j + 1, unit=unit, J_free=float(J_free[i]),
                                  J_locked=float(J_lock[i]), tau_static=float(tau[i]),
                                  effort_limit=float(joint.effort_limit), stiffness=float(kstat[i]), period=per))
    return tuple(out)


def _vec(v) -> str:
    return "[" + ", ".join(f"{round(x, 4) + 0.0:+.4f}" for x in v) + "] m"  # no "-0.0000"


def format_hand_check(hc: HandCheck) -> str:
    """The printout of ``uvmms validate`` (SI units)."""
    lines = ["hand check (initial configuration: O_0 at the world origin, upright, every joint at q = 0 and locked)",
             f"  {'':20s} {'weight W':>12s} {'buoyancy B':>12s} {'B - W':>12s}"]
    for name, w, b in hc.groups + (("total", hc.weight, hc.buoyancy),):
        lines.append(f"  {name:20s} {w:10.2f} N {b:10.2f} N {b - w:+10.2f} N")
    net = hc.buoyancy - hc.weight
    lines.append(f"  {'net force':20s} {abs(net):.2f} N "
                 + ("up (the system rises)" if net > 0 else "down (the system sinks)" if net < 0 else "(neutral)"))
    lines.append(f"  {'CoG r_G':20s} {_vec(hc.r_G)}   (vehicle frame O_0, z down)")
    lines.append(f"  {'CoB r_B':20s} {_vec(hc.r_B)}")
    BG = hc.r_G - hc.r_B
    if hc.trim is None:
        trim = "none: CoB at the CoG or no buoyancy, so no restoring moment; any attitude holds"
    else:
        trim = (f"roll {math.degrees(hc.trim[0]) + 0.0:+.2f} deg, pitch {math.degrees(hc.trim[1]) + 0.0:+.2f} deg   "
                f"(CoG {abs(BG[2]) * 1e3:.1f} mm {'below' if BG[2] > 0 else 'above'} the CoB; moments about the "
                "CoG; arms held at q = 0: moving arms move the CoG and the trim)")
    lines.append(f"  {'static trim':20s} {trim}")
    units = ("kg",) * 3 + ("kg m^2",) * 3
    lines.append("  wet inertia (rigid + added mass, whole system about its CoG, vehicle axes, uncoupled diagonal):")
    lines.append("    " + "   ".join(f"{n} {v:.4g} {u}" for n, v, u in zip(DOF, hc.wet_inertia, units)))
    lines.append(f"  {'restoring stiffness':20s} roll and pitch B (z_G - z_B) = {hc.stiffness:.4g} N m/rad about the CoG"
                 + (" (unstable: negative)" if hc.stiffness < 0 else ""))
    per = ["heave: none (a submerged body's buoyancy does not change with depth)"]
    for dof in ("roll", "pitch"):
        T = hc.periods[dof]
        per.append(f"{dof} {T:.3g} s" if T is not None else f"{dof}: none (no restoring moment)")
    lines.append(f"  {'natural periods':20s} " + "; ".join(per) + "   (2 pi sqrt(J/K), small angles)")
    if hc.fixed:
        lines.append("  (vehicle.fixed: the vehicle is held; net force, trim and periods are those it would have if free)")
    if hc.thrust is not None:
        lines.append("  thrust capacity per DOF (each alone, the others zero, within the thrusters' bounds):")
        lines.append("    " + "   ".join(f"{n} {lo:+.4g}..{hi:+.4g} {u}" for n, (lo, hi), u in
                                         zip(DOF, hc.thrust, ("N",) * 3 + ("N m",) * 3)))
        net = hc.weight - hc.buoyancy  # N down (+z) to be held by heave thrust
        have = -hc.thrust[2][0] if net > 0 else hc.thrust[2][1]
        if net != 0 and math.isfinite(have):
            lines.append(f"    holding depth takes {abs(net):.3g} N of heave thrust "
                         f"({'up' if net > 0 else 'down'}): {have / abs(net):.3g} x that is available"
                         + ("  ** not enough **" if have < abs(net) else ""))
    if hc.joints:
        lines.append("  joints at q = 0 (wet; J_free: everything else free, J_locked: everything else locked; the "
                     "static torque holds the joint against gravity and buoyancy):")
        lines.append(f"    {'joint':14s} {'J_free':>11s} {'J_locked':>11s} {'static tau':>11s} {'effort limit':>12s}"
                     f" {'period':>8s}")
        for jc in hc.joints:
            eff = "none" if not math.isfinite(jc.effort_limit) else f"{jc.effort_limit:.4g}"
            flag = "  ** above the effort limit **" if abs(jc.tau_static) > jc.effort_limit else ""
            per = f"{jc.period:.3g} s" if jc.period is not None else "none"
            lines.append(f"    {jc.arm + '.q_' + str(jc.joint):14s} {jc.J_free:11.4g} {jc.J_locked:11.4g} "
                         f"{(jc.tau_static if abs(jc.tau_static) > 1e-12 else 0.0):+11.4g} {eff:>12s} {per:>8s}  ({jc.unit}, {'N' if jc.unit == 'kg' else 'N m'})"
                         + flag)
    return "\n".join(lines)
