"""A scenario's vehicle sensors and estimator as a unit (``fmus/sensors/navigation.py``):
the wiring rule. The navigation unit reads the vehicle's p, Q, nu and nu_dot (sampled
data: held over the step, never interpolated); with ``vehicle_controller.feedback:
estimated`` the vehicle controller reads the unit's p_hat, Q_hat, nu_hat in place of the
vehicle's p, Q, nu (``state_source``)."""
from __future__ import annotations

import dataclasses

from fmus.build import UnitSpec
from uvmms_physics.system_file import spec_to_dict

from orchestrator.ports import PortBoard
from orchestrator.system import Component, Connection

NAME = "navigation"
_ARM_KINDS = ("encoders", "force_torque")  # read an arm unit's outputs (the intermediate approach's)


def _has_unit(scenario) -> bool:
    nav = getattr(scenario, "navigation", None)
    return nav is not None and bool(nav.sensors)


def with_navigation(units: list[UnitSpec], scenario) -> list[UnitSpec]:
    """The controller units and, with vehicle sensors, the navigation unit."""
    if not _has_unit(scenario):
        return units
    nav = scenario.navigation
    sensors, estimator = nav.data["sensors"], nav.data["estimator"]
    data = {"system": spec_to_dict(scenario.model.spec), "sensors": sensors, "estimator": estimator,
            "feedback": bool(nav.estimator is not None and nav.estimator.feedback),
            "step_size": float(scenario.step_size), "x0": [float(v) for v in scenario.x0()[0:13]]}
    if nav.joints:  # arms read through their joint estimate: the initial joints too
        data.update(arms_feedback=nav.data["arms_feedback"], x0=[float(v) for v in scenario.x0()])
    return units + [UnitSpec("navigation", NAME, data)]


def state_source(scenario) -> str:
    """Where the vehicle controller reads p, Q, nu: "vehicle", or the navigation unit."""
    nav = getattr(scenario, "navigation", None)
    return NAME if _has_unit(scenario) and nav.estimator is not None and nav.estimator.feedback else "vehicle"


def arm_feedback(scenario, arm: str, connections: list[tuple[str, str, str, str]]) -> list[tuple[str, str, str, str]]:
    """An arm mode's controller connections (source unit, variable, destination, variable)
    as the monolithic reference feeds its controllers (``uvmms_sensors.feedback``): when the
    arm's ``feedback`` is ``estimated``, every reader of the arm unit's q_l, qd_l (its joint
    controller, a task arm's references unit) takes the navigation unit's q_hat_<arm>_l,
    qd_hat_<arm>_l; when the vehicle controller's is, a reader of the vehicle's attitude Q_i
    (the gravity feed-forward) takes Q_hat_i."""
    nav = getattr(scenario, "navigation", None)
    if nav is None:
        return connections
    joints = arm in {j.arm for j in nav.joints}
    attitude = state_source(scenario) == NAME
    out = []
    for src, var, dst, dvar in connections:
        base, _, idx = var.partition("_")
        if joints and src == arm and base in ("q", "qd") and idx.isdigit():
            out.append((NAME, f"{base}_hat_{arm}_{idx}", dst, dvar))
        elif attitude and src == "vehicle" and base == "Q" and idx.isdigit():
            out.append((NAME, f"Q_hat_{idx}", dst, dvar))
        else:
            out.append((src, var, dst, dvar))
    return out


def navigation_system(scenario, board: PortBoard, paths: dict, *, vehicle: str = "vehicle", refined: bool = False
                      ) -> tuple[list[Component], list[Connection], list[str]]:
    """(components, connections, recorded signals) of the navigation unit; nothing without one.
    Joint encoders read their arm unit's q, a force/torque sensor its w (the intermediate
    approach's arm units; with ``refined`` such sensors are refused)."""
    if NAME not in paths:
        return [], [], []
    cons = []
    for port in ("p", "Q", "nu", "nu_dot"):
        cons += board.connect(vehicle, port, NAME, port)
    arms = [a.name for a in scenario.model.spec.arms]
    m = scenario.model
    for s in scenario.navigation.sensors:
        body = getattr(getattr(s.model, "mount", None), "body", 0)
        if body != 0:  # on a link: its arm's q, qd, qdd (the links' motion)
            if refined:
                raise ValueError(f"{scenario.source}: sensors.{s.name}: a sensor on a link reads its arm unit; the "
                                 "refined approach (one unit per link) does not wire it yet (use the intermediate "
                                 "approach or the monolithic reference)")
            arm = arms[int(m.arm_of[body])]
            for port in ("q", "qd", "qdd"):
                if not any(c.dst_var.startswith(f"{port}_{arm}_") for c in cons):
                    cons += board.connect(arm, port, NAME, f"{port}_{arm}")
            if s.model.kind == "force_torque":  # at joint l: the arm unit's wrench through it (eq. 30)
                l = body - int(m.arm_lo[int(m.arm_of[body])]) + 1
                if not any(c.dst_var.startswith(f"F_{arm}_{l}_") for c in cons):
                    cons += board.connect(arm, f"F{l}", NAME, f"F{l}_{arm}")
        if s.model.kind not in _ARM_KINDS or body != 0:
            continue
        if refined:
            raise ValueError(f"{scenario.source}: sensors.{s.name}: a {s.model.kind} sensor reads an arm unit; the "
                             "refined approach (one unit per link) does not wire it yet (use the intermediate approach "
                             "or the monolithic reference)")
        arm = s.model.arm if s.model.kind == "encoders" else arms[s.model.arm_index]
        port = ("q" if s.model.kind == "encoders" else "w")
        if not any(c.dst_var.startswith(f"{port}_{arm}_") for c in cons):
            cons += board.connect(arm, port, NAME, f"{port}_{arm}")
    cons = [dataclasses.replace(c, held=True) for c in cons]  # sampled data: the sensors sample at t_k
    return [Component(NAME, str(paths[NAME]))], cons, navigation_signals(scenario)


def navigation_signals(scenario) -> list[str]:
    """The recorded columns of the sensors and the estimator: "navigation.<estimate>" and
    "navigation.<sensor>_<value>" (the unit's variables)."""
    from uvmms_sensors.navigation import ESTIMATE_NAMES

    nav = getattr(scenario, "navigation", None)
    if nav is None:
        return []
    out = [f"{NAME}.{n}" for n in ESTIMATE_NAMES] if nav.estimator is not None else []
    L = {a.name: len(a.joints) for a in scenario.model.spec.arms}
    joints = [f"{NAME}.{v}_{j.arm}_{l}" for j in nav.joints for v in ("q_hat", "qd_hat") for l in range(1, L[j.arm] + 1)]
    return out + [f"{NAME}.{s.name}_{o}" for s in nav.sensors for o in s.model.outputs] + joints
