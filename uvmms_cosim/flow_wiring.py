"""The per-body flow ports of the plant units, and the uniform current wired to them.

Every body of a plant unit that feels the fluid has, in its FMU (docs/hydrodynamics.md,
"Fluid acceleration"):
  vehicle, payload:  inputs v_f (v_f_1..3, m/s), a_f (a_f_1..3, m/s2); output p_b (p_b_1..3, m)
  arm / link unit:   per link l: inputs v_f<l> (v_f_<l>_1..3), a_f<l> (a_f_<l>_1..3); output
                     p_b<l> (p_b_<l>_1..3)
v_f, a_f: kind linear_velocity / linear_acceleration, frame world: the fluid at that
body's CoB over the coming step (v_f + a_f s). p_b: kind position, frame body: the body's
CoB in the world (NED), where the flow is to be evaluated (a unit without it, e.g. the
payload, gets None). ``body_flow_ports`` lists them; a flow-field unit reads every p_b and
writes every v_f, a_f; ``uniform_flow_connections`` feeds one uniform current to all.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from orchestrator.ports import PortBoard
from orchestrator.system import Connection

_V_F = re.compile(r"^v_f(\d*)$")


@dataclass(frozen=True)
class BodyFlowPorts:
    """The flow ports of one body of a unit: ``link`` 0 for the unit's own body (vehicle,
    payload), l >= 1 for link l of an arm or link unit."""

    unit: str
    link: int
    v_f: str  # input port name
    a_f: str  # input port name
    p_b: str | None  # output port name of the CoB position, None if the unit has none


def body_flow_ports(board: PortBoard, unit: str) -> list[BodyFlowPorts]:
    """The per-body flow ports of ``unit`` (its body first, then its links in order)."""
    ports = board.ports(unit)
    out = []
    for name, port in ports.items():
        m = _V_F.match(name)
        if m is None or port.causality != "input":
            continue
        tag = m.group(1)
        out.append(BodyFlowPorts(unit, int(tag) if tag else 0, name, f"a_f{tag}",
                                 f"p_b{tag}" if f"p_b{tag}" in ports else None))
    return sorted(out, key=lambda b: b.link)


def uniform_flow_connections(board: PortBoard, current: str, plants: list[str]) -> list[Connection]:
    """The current unit's v_f and a_f (one uniform current, world frame) to every body's
    flow inputs of every plant unit."""
    cons: list[Connection] = []
    for plant in plants:
        for b in body_flow_ports(board, plant):
            cons += board.connect(current, "v_f", plant, b.v_f)
            cons += board.connect(current, "a_f", plant, b.a_f)
    return cons
