"""Connections of the project's units, port to port (``orchestrator.ports``): every rule
names the ports it joins; their kinds, frames and sizes are checked and the scalar
connections come from the ports' serialisation in the FMUs."""
from __future__ import annotations

from orchestrator.ports import Port, PortBoard
from orchestrator.system import Connection

SYM6 = tuple(f"{i}{j}" for i in range(1, 7) for j in range(i, 7))
MOTION = ("v", "a", "Q", "p")  # the motion of a frame sent down: twist, acceleration, attitude, origin


def table_ports(unit) -> dict[str, Port]:
    """The ports our adapter for ``unit`` (a UnitSpec) declares, made in this process from
    its variable table: what a user's FMU standing in for it is expected to offer."""
    from fmus.build import slave_type

    tab = slave_type(unit).table(unit.defaults)
    out = {}
    for g, d in tab.ports.items():
        vs = tab.reals()[tab.groups[g]]
        out[g] = Port(g, vs[0].causality, d.kind, d.frame, tuple(v.unit for v in vs), tuple(v.name for v in vs))
    return out


def hang(board: PortBoard, parent: str, port: str, child: str, *, coupling: str = "articulated"
         ) -> list[Connection]:
    """``child`` hung at ``parent``'s port ``port`` ("1" .. on the vehicle: its attachment
    frame A_k; "C1" .. on a link or arm: its port frame C_p): the motion of that frame
    down to the child's base A, the child's articulated inertia and bias wrench up
    ("articulated"; paper Section 5.3) or its reaction wrench ("wrench": the naive
    acceleration-for-wrench exchange, vehicle ports only)."""
    on_link = port.startswith("C")
    down = [f"{m}C{port[1:]}" if on_link else f"{m}A{port}" for m in MOTION]
    cons: list[Connection] = []
    for out, inp in zip(down, (f"{m}A" for m in MOTION)):
        cons += board.connect(parent, out, child, inp)
    if coupling == "articulated":
        cons += board.connect(child, "Ma", parent, f"Ma{port}")
        cons += board.connect(child, "b", parent, f"b{port}")
    elif coupling == "wrench" and not on_link:
        cons += board.connect(child, "w", parent, f"w{port}")
    else:
        raise ValueError(f"Unknown coupling {coupling!r}. Must be one of 'articulated', 'wrench'"
                         + (" (a link's port: 'articulated' only)" if on_link else "") + ".")
    return cons


def plant_connections(board: PortBoard, vehicle: str, arms: list[str], *, coupling: str = "articulated"
                      ) -> list[Connection]:
    """Vehicle <-> arm k (port k = position in ``arms``, 1-based), by ``hang``."""
    cons: list[Connection] = []
    for k, arm in enumerate(arms, 1):
        cons += hang(board, vehicle, str(k), arm, coupling=coupling)
    return cons


def current_connections(board: PortBoard, current: str, plants: list[str]) -> list[Connection]:
    """The current unit's fluid velocity and acceleration (world frame) to every plant unit
    (the vehicle and each arm, to each of its bodies: ``flow_wiring``): the same current
    for all, linear over each step."""
    from .flow_wiring import uniform_flow_connections

    return uniform_flow_connections(board, current, plants)


def vehicle_controller_connections(board: PortBoard, *, references: str = "references",
                                   vehicle: str = "vehicle", controller: str = "vehicle_controller",
                                   thrusters: str | None = None, state: str | None = None) -> list[Connection]:
    """References -> vehicle PD (pose and its rate), vehicle -> PD (p, Q, nu), and the PD's
    thruster forces to the vehicle, through the thruster unit if there is one. ``state``:
    the unit whose p_hat, Q_hat, nu_hat the PD reads instead (an estimator)."""
    cons = board.connect(references, "eta_d", controller, "eta_d")
    cons += board.connect(references, "eta_d_dot", controller, "eta_d_dot")
    for port in ("p", "Q", "nu"):
        cons += board.connect(vehicle if state is None else state, port if state is None else f"{port}_hat",
                              controller, port)
    if thrusters is not None:  # demand -> thrusters -> force on the vehicle
        return cons + board.connect(controller, "u", thrusters, "u") + board.connect(thrusters, "f", vehicle, "u")
    return cons + board.connect(controller, "u", vehicle, "u")
