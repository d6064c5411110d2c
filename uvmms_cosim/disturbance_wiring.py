"""A scenario's ``disturbance`` (a constant wrench on the vehicle) as a unit: the wiring rule.

The vehicle gets one more port, K+1, at O_0 in its own axes; the disturbance unit hangs
there as a massless body (``fmus/environment/disturbance.py``): the port's attitude down,
(M_a, b) = (0, -W) up (or w = W with the wrench coupling). The unit's FMU is the same for
every wrench: force, moment and frame are its parameters."""
from __future__ import annotations

import dataclasses

from fmus.build import UnitSpec

from orchestrator.ports import PortBoard
from orchestrator.system import Component, Connection

NAME = "disturbance"
_PORT = {"name": NAME, "position": [0.0, 0.0, 0.0], "rpy": [0.0, 0.0, 0.0]}  # O_0, vehicle axes


def with_disturbance(units: list[UnitSpec], scenario) -> list[UnitSpec]:
    """The plant units with the vehicle's port for the disturbance, and the disturbance unit."""
    if getattr(scenario, "disturbance", None) is None:
        return units
    out = [dataclasses.replace(u, defaults={**u.defaults, "ports": [*u.defaults["ports"], _PORT]})
           if u.kind == "vehicle" else u for u in units]
    d = scenario.disturbance
    data = {"force": [0.0] * 3, "moment": [0.0] * 3, "frame": "world"}
    if d.profile is not None:  # the open-loop shapes are the unit's build data (its numbers stay parameters)
        data["profile"] = d.to_dict()["profile"]
    return out + [UnitSpec("disturbance", NAME, data)]


def disturbance_system(scenario, board: PortBoard, *, coupling: str = "articulated", vehicle: str = "vehicle"
                       ) -> tuple[list[Component], list[Connection], list[str]]:
    """(components, connections, recorded signals) of the disturbance; nothing without one."""
    d = getattr(scenario, "disturbance", None)
    if d is None:
        return [], [], []
    k = str(len(scenario.model.spec.arms) + 1)  # the port with_disturbance added after the arms'
    cons = board.connect(vehicle, f"QA{k}", NAME, "QA")
    if coupling == "articulated":
        cons += board.connect(NAME, "Ma", vehicle, f"Ma{k}") + board.connect(NAME, "b", vehicle, f"b{k}")
    else:
        cons += board.connect(NAME, "w", vehicle, f"w{k}")
    if d.profile is not None:  # an open-loop input is sampled data: held over the step, as in the monolithic run
        cons = [dataclasses.replace(c, held=True) if c.src == NAME else c for c in cons]
    params = {**{f"force_{i + 1}": float(d.force[i]) for i in range(3)},
              **{f"moment_{i + 1}": float(d.moment[i]) for i in range(3)}, "world": int(d.frame == "world")}
    return ([Component(NAME, str(board.path(NAME)), params)], cons, [f"{NAME}.w_{i}" for i in range(1, 7)])
