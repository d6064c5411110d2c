"""A scenario's ``tether`` and ``seabed`` as units: the wiring rule.

The vehicle gets a port at the tether's attachment point (vehicle axes) and one at O_0 for
the seabed's contact; each unit hangs there as a massless body (``fmus/environment/
tether.py``, ``seabed.py``): the port's pose and twist down, (M_a, b) = (0, -W) up (or
w = W with the wrench coupling). A tether attached to a link frame hangs at a port C of
the unit that carries that link (the arm's unit, or the link's in the refined approach),
at the point in link axes, as a payload does: (M_a, b) = (0, -W) with either coupling.
The tether also takes the current unit's v_f (the uniform current at the step start), or
the system file's fluid velocity without one; with the scenario's ``flow`` it evaluates
that field at its nodes itself (its build data)."""
from __future__ import annotations

import dataclasses

import numpy as np

from fmus.build import UnitSpec
from orchestrator.ports import PortBoard
from orchestrator.system import Component, Connection
from uvmms_environment.scenario_keys import attachment_start, start_flow  # noqa: F401  (re-exported)

TETHER, SEABED = "tether", "seabed"


def with_environment(units: list[UnitSpec], scenario) -> list[UnitSpec]:
    """The plant units with the vehicle's ports for the tether and the seabed, and those units."""
    te, sb = getattr(scenario, "tether", None), getattr(scenario, "seabed", None)
    if te is None and sb is None:
        return units
    on_vehicle = te is not None and te.body == 0
    ports = ([{"name": TETHER, "position": list(te.r_body), "rpy": [0.0, 0.0, 0.0]}] if on_vehicle else []) \
        + ([{"name": SEABED, "position": [0.0, 0.0, 0.0], "rpy": [0.0, 0.0, 0.0]}] if sb is not None else [])
    out = [dataclasses.replace(u, defaults={**u.defaults, "ports": [*u.defaults["ports"], *ports]})
           if u.kind == "vehicle" else u for u in units]
    if te is not None and not on_vehicle:  # a port C at the point on the carrying unit's link
        name, link = tether_carrier(out, scenario)
        port = {"name": TETHER, "link": link, "position": list(te.r_body), "rpy": [0.0, 0.0, 0.0]}
        out = [dataclasses.replace(u, defaults={**u.defaults, "ports": [*(u.defaults.get("ports") or []), port]})
               if u.name == name else u for u in out]
    if sb is not None:
        out = with_link_contact(out, scenario)
    if te is not None:
        out.append(UnitSpec("tether", TETHER, tether_data(scenario)))
    if sb is not None:
        out.append(UnitSpec("seabed", SEABED, seabed_data(sb)))
    return out


def tether_data(scenario) -> dict:
    te = scenario.tether
    m = te.model
    return {"segments": m.n_segments, "length": m.length, "EA": m.EA, "damping": m.damping,
            "mass_per_length": m.mass_per_length, "volume_per_length": m.volume_per_length,
            "diameter": m.diameter, "Cdn": m.Cdn, "Cdt": m.Cdt, "Can": m.Can, "Cat": m.Cat,
            "fluid_density": m.fluid_density, "gravity": m.gravity, "substep": m.substep,
            "anchor": list(te.anchor), "anchor_velocity": list(te.anchor_velocity),
            "pA0": [float(v) for v in attachment_start(scenario)], "v_f0": [float(v) for v in start_flow(scenario)],
            **flow_data(scenario)}


def flow_data(scenario) -> dict:
    """The tether unit's flow field (the scenario's ``flow``, file form, as the fluid unit's
    build data has it): nothing without one (the unit then takes the current's v_f)."""
    if getattr(scenario, "flow", None) is None:
        return {}
    return {"flow": scenario.flow.to_dict(), "gravity": float(scenario.model.gravity),
            "step_size": float(scenario.step_size)}


def seabed_data(sb) -> dict:
    bed = sb.seabed
    c = sb.contact
    return {"depth": bed.depth, "slope": list(bed.slope),
            "height_map": None if not bed.is_map else {"x": list(bed.grid_x), "y": list(bed.grid_y),
                                                      "depths": [list(r) for r in bed.depths]},
            "contact": {"stiffness": c.stiffness, "damping": c.damping, "friction": c.friction,
                        "slip_velocity": c.slip_velocity},
            "points": np.asarray(sb.points, float).tolist(), "radii": [float(r) for r in sb.radii]}


def tether_carrier(plant: list[UnitSpec], scenario) -> tuple[str, int]:
    """(unit, link within it) that carries the tether's link: the arm's unit and the link's
    number in the arm, or in the refined approach the link's own unit (its link 1)."""
    from fmus.build import link_name

    m, b = scenario.model, scenario.tether.body
    k = int(m.arm_of[b])
    arm, l = m.spec.arms[k].name, b - int(m.arm_lo[k]) + 1
    names = {u.name for u in plant}
    return (link_name(arm, l), 1) if link_name(arm, l) in names else (arm, l)


def contact_arms(scenario) -> list:
    """The arms (ArmSpec) with contact spheres on their links, when the scenario has a seabed."""
    if getattr(scenario, "seabed", None) is None:
        return []
    return [a for a in scenario.model.spec.arms if a.contacts is not None and len(a.contacts)]


def with_link_contact(units: list[UnitSpec], scenario) -> list[UnitSpec]:
    """The manipulator units of arms with contact spheres get the seabed's parameters: they
    compute the contact on their links themselves (fmus/manipulator/slave.py)."""
    names = {a.name for a in contact_arms(scenario)}
    if not names:
        return units
    if any(u.kind == "link" for u in units):
        raise ValueError(f"the seabed's contact on arm links ({', '.join(sorted(names))}) is not implemented for the "
                         "refined approach (one unit per link): run the intermediate approach")
    bed = {k: v for k, v in seabed_data(scenario.seabed).items() if k not in ("points", "radii")}
    return [dataclasses.replace(u, defaults={**u.defaults, "seabed": bed})
            if u.kind == "manipulator" and u.name in names else u for u in units]


def _port_index(plant: list[UnitSpec], name: str) -> str:
    veh = next(u for u in plant if u.kind == "vehicle")
    return str(1 + [p["name"] for p in veh.defaults["ports"]].index(name))


def environment_system(scenario, board: PortBoard, plant: list[UnitSpec], *, coupling: str = "articulated",
                       current: str | None = None, vehicle: str = "vehicle"
                       ) -> tuple[list[Component], list[Connection], list[str]]:
    """(components, connections, recorded signals) of the tether and the seabed; nothing without them."""
    comps, cons = [], []
    for name, spec in ((TETHER, getattr(scenario, "tether", None)), (SEABED, getattr(scenario, "seabed", None))):
        if spec is None:
            continue
        if name == TETHER and spec.body != 0:  # at its port C of the unit carrying its link
            carrier, _ = tether_carrier(plant, scenario)
            cp = next(u for u in plant if u.name == carrier).defaults["ports"]
            c = str(1 + [p.get("name") for p in cp].index(TETHER))
            for port in ("QA", "pA", "vA"):
                cons += board.connect(carrier, f"{port[0]}C{c}", name, port)
            cons += board.connect(name, "Ma", carrier, f"MaC{c}") + board.connect(name, "b", carrier, f"bC{c}")
            comps.append(Component(name, str(board.path(name)), {}))
            continue
        k = _port_index(plant, name)
        for port in ("QA", "pA", "vA"):
            cons += board.connect(vehicle, f"{port}{k}", name, port)
        if coupling == "articulated":
            cons += board.connect(name, "Ma", vehicle, f"Ma{k}") + board.connect(name, "b", vehicle, f"b{k}")
        else:
            cons += board.connect(name, "w", vehicle, f"w{k}")
        comps.append(Component(name, str(board.path(name)), {}))
    if scenario.tether is not None and current is not None:
        cons += board.connect(current, "v_f", TETHER, "v_f")
    return comps, cons, environment_signals(scenario)


def environment_signals(scenario) -> list[str]:
    """The recorded signals of the tether and the seabed units."""
    sig = []
    if getattr(scenario, "tether", None) is not None:
        n = scenario.tether.model.n_segments
        sig += [f"{TETHER}.T_anchor", f"{TETHER}.T_vehicle"] + [f"{TETHER}.F_{i}" for i in (1, 2, 3)] \
            + [f"{TETHER}.x_node_{i}_{c}" for i in range(n + 1) for c in (1, 2, 3)]
    if getattr(scenario, "seabed", None) is not None:
        n = len(scenario.seabed.radii)
        sig += [f"{SEABED}.w_{i}" for i in range(1, 7)] + [f"{SEABED}.f_n_{i}" for i in range(1, n + 1)] \
            + [f"{SEABED}.slip_{i}" for i in range(1, n + 1)]
    for a in contact_arms(scenario):  # the links' contact spheres, in the arm's unit
        n = len(a.contacts)
        sig += [f"{a.name}.f_n_{i}" for i in range(1, n + 1)] + [f"{a.name}.slip_{i}" for i in range(1, n + 1)]
    return sig


def environment_columns(scenario, res) -> list[tuple[str, np.ndarray, str]]:
    """The monolithic result's tether and seabed records (``res.info["environment"]``) under
    the units' signal names: (name, values (rows,), unit)."""
    env = res.info.get("environment") or {}
    out = []
    te = env.get("tether")
    if te is not None:
        out += [(f"{TETHER}.T_anchor", te["T_anchor"], "N"), (f"{TETHER}.T_vehicle", te["T_vehicle"], "N")]
        out += [(f"{TETHER}.F_{i + 1}", te["F"][:, i], "N") for i in range(3)]
        X = te["x_node"].reshape(len(te["x_node"]), -1, 3)
        out += [(f"{TETHER}.x_node_{i}_{c + 1}", X[:, i, c], "m") for i in range(X.shape[1]) for c in range(3)]
    sb = env.get("seabed")
    if sb is not None:
        out += [(f"{SEABED}.w_{i + 1}", sb["w"][:, i], ("N.m", "N")[i >= 3]) for i in range(6)]
        out += [(f"{SEABED}.f_n_{i + 1}", sb["f_n"][:, i], "N") for i in range(sb["f_n"].shape[1])]
        out += [(f"{SEABED}.slip_{i + 1}", sb["slip"][:, i], "m/s") for i in range(sb["slip"].shape[1])]
    for name, rec in (env.get("links") or {}).items():
        out += [(f"{name}.f_n_{i + 1}", rec["f_n"][:, i], "N") for i in range(rec["f_n"].shape[1])]
        out += [(f"{name}.slip_{i + 1}", rec["slip"][:, i], "m/s") for i in range(rec["slip"].shape[1])]
    return out
