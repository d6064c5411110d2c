"""The fluid unit of a scenario with a ``flow`` (``fmus/environment/fluid.py``) and its wiring:
every body's CoB position (the plant units' ``p_b`` outputs) into the fluid unit, and the
fluid at that body (``v_f``, ``a_f``) back into the body's own flow inputs
(``flow_wiring.body_flow_ports``). Body i of the fluid unit is ``fluid_bodies``'s row i: the
vehicle, then every link of every arm (``uvmms_physics.flow.body_names``), then a payload's CoB
(free or carried: the payload unit's own ``p_b``, ``v_f``, ``a_f``)."""
from __future__ import annotations

import numpy as np

from fmus.build import UnitSpec, link_name
from orchestrator.ports import PortBoard
from orchestrator.system import Component, Connection
from uvmms_physics.flow import body_names

from .flow_wiring import body_flow_ports

NAME = "fluid"
PAYLOAD = "payload"  # the fluid unit's name of a payload's body (the payload unit's, payload_wiring.NAME)


def fluid_bodies(scenario) -> list[str]:
    """The bodies the fluid unit serves, in its row order: the model's (``body_names``), then
    the payload's with a ``payload``."""
    return body_names(scenario.model) + ([PAYLOAD] if getattr(scenario, "payload", None) is not None else [])


def fluid_unit(scenario) -> UnitSpec | None:
    """The fluid unit's build data (None without a ``flow``)."""
    if scenario.flow is None:
        return None
    return UnitSpec("fluid", NAME, {"flow": scenario.flow.to_dict(), "gravity": float(scenario.model.gravity),
                                    "step_size": float(scenario.step_size),
                                    "bodies": fluid_bodies(scenario),
                                    "probes": [f"{a.name}.end_effector" for a in scenario.model.spec.arms]})


def fluid_system(scenario, board: PortBoard, plants: list[str], step_size: float):
    """(components, connections, recorded signals) of the fluid unit serving ``plants`` (the
    vehicle first, then the arm or link units in model order, then the payload unit)."""
    if scenario.flow is None:
        return [], [], []
    bodies = [b for plant in plants for b in body_flow_ports(board, plant)]
    blind = [f"{b.unit}.{b.v_f}" for b in bodies if b.p_b is None]
    if blind:
        raise ValueError(f"flow: the units {', '.join(blind)} take a fluid input but give no CoB position "
                         "(p_b): the flow field cannot be evaluated there")
    names = fluid_bodies(scenario)
    if len(bodies) != len(names):
        raise ValueError(f"flow: the plant units have {len(bodies)} bodies with flow inputs, the model "
                         f"{len(names)} ({', '.join(names)})")
    cons: list[Connection] = []
    for i, b in enumerate(bodies, 1):
        cons += board.connect(b.unit, b.p_b, NAME, f"p{i}")
        cons += board.connect(NAME, f"v_f{i}", b.unit, b.v_f)
        cons += board.connect(NAME, f"a_f{i}", b.unit, b.a_f)
    arms = [a.name for a in scenario.model.spec.arms]
    for j, arm in enumerate(arms, 1):  # the end effectors, watched (the last link unit's, refined)
        src = arm if arm in plants else link_name(arm, len(scenario.model.spec.arms[j - 1].joints))
        cons += board.connect(src, "p_ee", NAME, f"p_ee{j}")
    signals = flow_signals(len(names), len(arms))
    return [Component(NAME, str(board.path(NAME)), {"step_size": step_size})], cons, signals


def flow_signals(n_bodies: int, n_probes: int) -> list[str]:
    """The fluid unit's recorded outputs: eta, v_f, a_f per body, then eta and v_f per probe."""
    return [f"{NAME}.eta_{i}" for i in range(1, n_bodies + 1)] + \
        [f"{NAME}.{v}_{i}_{c}" for v in ("v_f", "a_f") for i in range(1, n_bodies + 1) for c in (1, 2, 3)] + \
        [f"{NAME}.eta_ee_{j}" for j in range(1, n_probes + 1)] + \
        [f"{NAME}.v_f_ee_{j}_{c}" for j in range(1, n_probes + 1) for c in (1, 2, 3)]


def monolithic_flow_columns(scenario, flow_log: dict, p_ee: np.ndarray):
    """(column, values, unit) of the fluid unit's outputs from a monolithic run: ``flow_log`` the
    field at the bodies at the record times (``BodyFlowSampler.at``), p_ee (N, K, 3) m the end
    effectors there, where the same field is evaluated (the probes)."""
    from uvmms_environment.flow import FlowSampler

    out = []
    eta, v, a = flow_log["eta"], flow_log["v_f"], flow_log["a_f"]
    n = eta.shape[1]
    for i in range(n):
        out.append((f"{NAME}.eta_{i + 1}", eta[:, i], "m"))
    for name, arr, unit in (("v_f", v, "m/s"), ("a_f", a, "m/s2")):
        out += [(f"{NAME}.{name}_{i + 1}_{c + 1}", arr[:, i, c], unit) for i in range(n) for c in range(3)]
    s = FlowSampler(scenario.flow, scenario.start_time, scenario.step_size)
    probe = [s.inputs(p_ee[r], s.index(float(t))) for r, t in enumerate(flow_log["t"])]
    K = p_ee.shape[1]
    out += [(f"{NAME}.eta_ee_{j + 1}", np.array([pr[2][j] for pr in probe]), "m") for j in range(K)]
    out += [(f"{NAME}.v_f_ee_{j + 1}_{c + 1}", np.array([pr[0][j, c] for pr in probe]), "m/s")
            for j in range(K) for c in range(3)]
    return out
