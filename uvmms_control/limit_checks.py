"""What a scenario asks of the hardware, against its limits (``uvmms validate``).

- **Joint references and the stops**: a joint reference that leaves the joint's stops
  (``limits`` in the system file) cannot be tracked: an error, with the time.
- **Holding torque and the effort limit**: the torque that holds each joint at its reference
  against gravity and buoyancy (the inverse dynamics at rest; what a gravity feed-forward
  adds) above the joint's effort limit (the scenario's, else the system file's): an error,
  the joint cannot hold that pose.
- **Thrust and what holding station takes**: the wrench that holds the vehicle at rest at
  its initial pose against the net weight, buoyancy and the current's drag (the inverse
  dynamics with the current's largest sampled speed), per DOF the vehicle controller acts
  on, against the thrusters' capacity in that DOF alone (hand_check.thrust_capacity): a
  warning when it exceeds it. The arms' reactions while they move are not known before
  the run (the run's summary gives their peaks); this is the static part.

The references and the current are sampled at 256 times over the run and at the
references' breakpoints. Velocity limits are not checked: the system file has none.
"""
from __future__ import annotations

import math

import numpy as np

from .gain_check import Finding

DOF_NAMES = ("x (surge)", "y (sway)", "z (heave)", "roll", "pitch", "yaw")

N_SAMPLES = 256


def _times(sc, refs) -> np.ndarray:
    ts = list(np.linspace(sc.start_time, sc.stop_time, N_SAMPLES))
    for r in refs:
        ts += [t for t in r.breakpoints() if sc.start_time <= t <= sc.stop_time]
    return np.unique(np.array(ts, dtype=float))


def check_limits(sc) -> list[Finding]:
    import uvmms_physics as up
    from uvmms_physics import spatial

    model = sc.model
    spec = model.spec
    out: list[Finding] = []
    Q0 = spatial.quat_from_rpy(*sc.initial_state.rpy)
    q0 = np.asarray(sc.initial_state.q, dtype=float)
    data = up.create_data(model)
    z3, z6, zq = np.zeros(3), np.zeros(6), np.zeros(model.nq)
    for arm in sc.arms:
        if arm.joint_reference is None:
            continue
        lo_i = int(model.arm_lo[arm.index]) - 1
        joints = spec.arms[arm.index].joints
        ts = _times(sc, arm.joint_reference)
        vals = np.array([[r.value(float(t)) for r in arm.joint_reference] for t in ts])  # (n_t, L)
        for j, joint in enumerate(joints):
            for bound, side, bad in ((joint.lower, "lower", vals[:, j] < joint.lower),
                                     (joint.upper, "upper", vals[:, j] > joint.upper)):
                if math.isfinite(bound) and bad.any():
                    i = int(np.argmax(bad))
                    out.append(Finding("error", f"arms.{arm.name}.reference.q{j + 1}",
                                       f"joint {j + 1} of arm {arm.name}: the reference reaches {vals[i, j]:.6g} at "
                                       f"t = {ts[i]:g} s, past the {side} stop {bound:.6g} (system file "
                                       f"manipulators[{arm.index}].joints[{j}].limits.{side})"))
        eff = arm.effort_limit if arm.effort_limit is not None else model.effort_limit[lo_i:lo_i + len(joints)]
        worst = {}
        for t, row in zip(ts, vals):
            q = q0.copy()
            q[lo_i:lo_i + len(joints)] = row
            tau = up.inverse_dynamics(model, data, z3, Q0, z6, q, zq, z6, zq).tau[lo_i:lo_i + len(joints)]
            for j in range(len(joints)):
                if abs(tau[j]) > eff[j] and (j not in worst or abs(tau[j]) > abs(worst[j][1])):
                    worst[j] = (t, tau[j])
        for j, (t, tau) in sorted(worst.items()):
            unit = "N" if joints[j].type == "prismatic" else "N m"
            out.append(Finding("error", f"arms.{arm.name}.effort_limit",
                               f"joint {j + 1} of arm {arm.name}: holding its reference at t = {t:g} s against gravity "
                               f"and buoyancy takes {abs(tau):.4g} {unit}, above its effort limit {eff[j]:.4g} {unit}"))
    vc = sc.vehicle_controller
    if vc.enabled and not model.fixed_base and spec.vehicle.thruster_matrix.shape[1]:
        from uvmms_physics.hand_check import thrust_capacity
        cap = thrust_capacity(spec.vehicle.thruster_matrix, vc.thrust_min, vc.thrust_max)
        speeds = [np.zeros(3)]
        if sc.current is not None and hasattr(sc.current, "velocity_at"):
            speeds += [sc.current.velocity_at(float(t)) for t in _times(sc, [])]
        elif sc.current is not None and hasattr(sc.current, "mean"):
            speeds.append(np.asarray(sc.current.mean, dtype=float))
        else:
            speeds.append(np.asarray(spec.environment.fluid_velocity, dtype=float))
        need = np.zeros(6)  # Fossen order: surge sway heave roll pitch yaw, the largest over the speeds
        for v in speeds:
            w0 = up.inverse_dynamics(model, data, z3, Q0, z6, q0, zq, z6, zq, fluid_velocity=v).w0
            w = np.concatenate([w0[3:], w0[:3]])  # [omega; v] order -> force, moment
            need = np.where(np.abs(w) > np.abs(need), w, need)
        for d in range(6):
            if not vc.dof_mask[d] or need[d] == 0.0:
                continue
            lo, hi = cap[d]
            have = hi if need[d] > 0 else -lo
            if abs(need[d]) > have * (1 + 1e-9):
                unit = "N" if d < 3 else "N m"
                out.append(Finding("warning", "vehicle_controller.thrust_limits",
                                   f"vehicle {DOF_NAMES[d]}: holding the initial pose at rest against weight, buoyancy "
                                   f"and the current takes {abs(need[d]):.4g} {unit}; the thrusters give at most "
                                   f"{have:.4g} {unit} in that DOF alone"))
    return out
