"""A scenario's payload unit wired to the arm that carries it (either approach): the
carrier (the arm's unit, or its last link's) gets a port at the end-effector frame; the
payload receives that port's motion and sends its (M_a, b) = (I, b) up, as a link would."""
from __future__ import annotations

import dataclasses

from fmus.build import UnitSpec, link_name

from fmus.payload.slave import NEVER
from orchestrator.fmu_files import variables
from orchestrator.ports import PortBoard
from orchestrator.system import Component, Connection
from uvmms_physics.spatial import quat_to_rot, rpy_from_rot
from .wiring import hang

NAME = "payload"


def carrier(scenario, refined: bool) -> str:
    p = scenario.payload
    L = len(scenario.model.spec.arms[p.arm].joints)
    return link_name(p.arm_name, L) if refined else p.arm_name


def with_payload(plant: list[UnitSpec], scenario, refined: bool) -> list[UnitSpec]:
    """The plant units with the carrier's end-effector port and the payload unit."""
    p = scenario.payload
    if p is None:
        return plant
    name = carrier(scenario, refined)
    out = []
    for u in plant:
        if u.name == name:
            d = dict(u.defaults)
            d["ports"] = [{"link": len(d["arm"]["joints"]), "position": list(d["arm"]["end_effector"]),
                           "rpy": [0.0, 0.0, 0.0]}]
            u = dataclasses.replace(u, defaults=d)
        out.append(u)
    env = plant[0].defaults["environment"]
    d = {"environment": env, "body": p.body_dict, "release_time": min(p.release_time, NEVER)}
    if not p.carried_at_start:  # free from the start, picked up at t1 (its start pose: a parameter)
        d.update(carried=False, attach_time=p.pickup_time)
    out.append(UnitSpec("payload", NAME, d))
    return out


def _start_parameters(scenario) -> dict:
    """The payload FMU's initial pose and twist parameters (a payload free from the start)."""
    p = scenario.payload
    if p.carried_at_start:
        return {}
    x = p.free_start(scenario.model, scenario.x0())
    rpy = rpy_from_rot(quat_to_rot(x[3:7]))
    return {**{f"p0_{i + 1}": float(x[i]) for i in range(3)}, **{f"rpy0_{i + 1}": float(rpy[i]) for i in range(3)},
            **{f"nu0_{i + 1}": float(x[7 + i]) for i in range(6)}}


def release_connection(scenario, components: list[Component]) -> list[Connection]:
    """The ``release_signal`` output -> the payload's ``release`` input; ValueError naming the
    scenario's field when no unit of the run has that output."""
    sig = scenario.payload.release_signal
    if sig is None:
        return []
    unit, var = sig
    where = f"{scenario.source}: payload.release_signal"
    comp = {c.name: c for c in components}.get(unit)
    if comp is None:
        names = ", ".join(c.name for c in components)
        raise ValueError(f"{where}: no unit {unit!r} in the run; expected one of {names}")
    outputs = [v.name for v in variables(comp.fmu).values() if v.causality == "output"]
    if var not in outputs:
        raise ValueError(f"{where}: unit {unit!r} has no output {var!r} (its outputs: {', '.join(outputs[:12])}"
                         f"{' ...' if len(outputs) > 12 else ''})")
    u = variables(comp.fmu)[var].unit
    if u not in (None, "", "1"):
        raise ValueError(f"{where}: {unit}.{var} is in {u!r}; expected a dimensionless command (unit '1'; "
                         f"> 0.5 releases)")
    return [Connection(unit, var, NAME, "release")]


def payload_system(scenario, board: PortBoard, refined: bool, n_sub: int, replaced: bool = False
                   ) -> tuple[list[Component], list[Connection], list[str]]:
    """(components, connections, recorded signals) of the payload; nothing without one.
    ``board``: the run's units and their ports; the payload hangs at its carrier's port C1.
    ``replaced``: a user's FMU stands in for ours (its parameters are its own)."""
    if scenario.payload is None:
        return [], [], []
    cons = hang(board, carrier(scenario, refined), "C1", NAME)
    signals = [f"{NAME}.p_{i}" for i in (1, 2, 3)] + [f"{NAME}.nu_{i}" for i in range(1, 7)] + [f"{NAME}.carried"]
    signals += [f"{NAME}.impulse_{i}" for i in range(1, 7)] if not scenario.payload.carried_at_start else []
    params = {} if replaced else {"n_substeps": n_sub, **_start_parameters(scenario)}
    return [Component(NAME, str(board.path(NAME)), params)], cons, signals
