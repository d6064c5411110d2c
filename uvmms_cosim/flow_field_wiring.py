"""The fluid unit of a scenario with a ``flow`` (``fmus/environment/fluid.py``) and its wiring:
every body's CoB position (the plant units' ``p_b`` outputs) into the fluid unit, and the
fluid at that body (``v_f``, ``a_f``) back into the body's own flow inputs
(``flow_wiring.body_flow_ports``). Body i of the fluid unit is ``uvmms_physics.flow.body_names``'s
row i: the vehicle, then every link of every arm."""
from __future__ import annotations

from fmus.build import UnitSpec
from orchestrator.ports import PortBoard
from orchestrator.system import Component, Connection

NAME = "fluid"


def fluid_unit(scenario) -> UnitSpec | None:
    """The fluid unit's build data (None without a ``flow``)."""
    if scenario.flow is None:
        return None
    from uvmms_physics.flow import body_names  # the per-body flow interface

    return UnitSpec("fluid", NAME, {"flow": scenario.flow.to_dict(), "gravity": float(scenario.model.gravity),
                                    "step_size": float(scenario.step_size),
                                    "bodies": body_names(scenario.model)})


def fluid_system(scenario, board: PortBoard, plants: list[str], step_size: float):
    """(components, connections, recorded signals) of the fluid unit serving ``plants`` (the
    vehicle first, then the arm or link units in model order)."""
    if scenario.flow is None:
        return [], [], []
    from uvmms_physics.flow import body_names

    from .flow_wiring import body_flow_ports

    bodies = [b for plant in plants for b in body_flow_ports(board, plant)]
    blind = [f"{b.unit}.{b.v_f}" for b in bodies if b.p_b is None]
    if blind:
        raise ValueError(f"flow: the units {', '.join(blind)} take a fluid input but give no CoB position "
                         "(p_b): the flow field cannot be evaluated there (a payload under a flow is not wired yet)")
    names = body_names(scenario.model)
    if len(bodies) != len(names):
        raise ValueError(f"flow: the plant units have {len(bodies)} bodies with flow inputs, the model "
                         f"{len(names)} ({', '.join(names)})")
    cons: list[Connection] = []
    for i, b in enumerate(bodies, 1):
        cons += board.connect(b.unit, b.p_b, NAME, f"p{i}")
        cons += board.connect(NAME, f"v_f{i}", b.unit, b.v_f)
        cons += board.connect(NAME, f"a_f{i}", b.unit, b.a_f)
    signals = [f"{NAME}.eta_{i}" for i in range(1, len(names) + 1)] + \
        [f"{NAME}.{v}_{i}_{c}" for v in ("v_f", "a_f") for i in range(1, len(names) + 1) for c in (1, 2, 3)]
    return [Component(NAME, str(board.path(NAME)), {"step_size": step_size})], cons, signals
