"""A scenario's payload unit wired to the arm that carries it (either approach): the
carrier (the arm's unit, or its last link's) gets a port at the end-effector frame; the
payload receives that port's motion and sends its (M_a, b) = (I, b) up, as a link would."""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from fmus.build import UnitSpec, link_name

from fmus.payload.slave import NEVER
from orchestrator.fmu_files import variables
from orchestrator.master import SimulationError
from orchestrator.ports import PortBoard
from orchestrator.system import Component, Connection
from uvmms_physics.spatial import quat_to_rot, rpy_from_rot
from .wiring import hang

NAME = "payload"
FIXTURE_PORT = "payload_fixture"  # the vehicle's port at the fixture frame F (``fixture: vehicle``)
FIXTURE_CODE = {"none": 0, "world": 1, "vehicle": 2}  # the payload FMU's fixture0


def carrier(scenario, refined: bool) -> str:
    p = scenario.payload
    L = len(scenario.model.spec.arms[p.arm].joints)
    return link_name(p.arm_name, L) if refined else p.arm_name


def with_payload(plant: list[UnitSpec], scenario, refined: bool, master_events: bool = True) -> list[UnitSpec]:
    """The plant units with the carrier's end-effector port and the payload unit.
    ``master_events`` False (a system for another host: an SSP package): the unit picks
    the payload up by itself at t1 (``attach_time``: no tolerance check, no impulse on
    the system), as it did before the master's events."""
    p = scenario.payload
    if p is None:
        return plant
    name = carrier(scenario, refined)
    out = []
    _, pos, rpy = p.port(scenario.model)  # the payload's body frame while carried (its grasp frame at the jaw)
    for u in plant:
        if u.name == name:
            d = dict(u.defaults)
            d["ports"] = [{"link": len(d["arm"]["joints"]), "position": [float(v) for v in pos],
                           "rpy": [float(v) for v in rpy]}]
            u = dataclasses.replace(u, defaults=d)
        out.append(u)
    env = plant[0].defaults["environment"]
    d = {"environment": env, "body": p.body_dict, "release_time": min(p.release_time, NEVER)}
    if not p.carried_at_start:  # free (or held) from the start (its start pose: a parameter); the master
        d.update(carried=False, fixture=FIXTURE_CODE[p.fixture])  # picks it up (PayloadEvents), not the
        # unit: attach_time stays "never"
        if not master_events:
            d.update(attach_time=p.pickup_time)
        from uvmms_environment.payload_contact import PayloadContact

        pc = PayloadContact.for_scenario(scenario)  # on the seabed before its pick-up (none: no seabed)
        if pc is not None:
            d["seabed"] = pc.to_data()
    out.append(UnitSpec("payload", NAME, d))
    return out


def held_by_vehicle(scenario) -> bool:
    p = scenario.payload
    return p is not None and p.fixture == "vehicle" and not p.carried_at_start


def with_fixture_port(plant: list[UnitSpec], scenario) -> list[UnitSpec]:
    """The plant units, the vehicle with one more port (its last) at the vehicle fixture's
    frame F when the payload is held there before its pick-up (``fixture: vehicle``)."""
    if not held_by_vehicle(scenario):
        return plant
    pos, rpy = scenario.payload.fixture_frame(scenario.model, scenario.x0())
    port = {"name": FIXTURE_PORT, "position": [float(v) for v in pos], "rpy": [float(v) for v in rpy]}
    return [dataclasses.replace(u, defaults={**u.defaults, "ports": [*u.defaults["ports"], port]})
            if u.kind == "vehicle" else u for u in plant]


def fixture_connections(board: PortBoard, vehicle: str = "vehicle") -> list[Connection]:
    """The vehicle's fixture port F (its last port, ``with_fixture_port``: its motion down,
    the payload's (MaF, bF) up): the payload held in the vehicle's fixture is a body hung
    at that port, as at the jaw."""
    k = sum(1 for n in board.ports(vehicle) if n.startswith("Ma") and n[2:].isdigit())
    cons: list[Connection] = []
    for m in ("v", "a", "Q", "p"):
        cons += board.connect(vehicle, f"{m}A{k}", NAME, f"{m}F")
    cons += board.connect(NAME, "MaF", vehicle, f"Ma{k}") + board.connect(NAME, "bF", vehicle, f"b{k}")
    return cons


def _start_parameters(scenario) -> dict:
    """The payload FMU's initial pose and twist parameters (a payload free from the start)."""
    p = scenario.payload
    if p.carried_at_start:
        return {}
    x = p.free_start(scenario.model, scenario.x0())
    rpy = rpy_from_rot(quat_to_rot(x[3:7]))
    return {**{f"p0_{i + 1}": float(x[i]) for i in range(3)}, **{f"rpy0_{i + 1}": float(rpy[i]) for i in range(3)},
            **{f"Q0_{i + 1}": float(x[3 + i]) for i in range(4)}, **{f"nu0_{i + 1}": float(x[7 + i]) for i in range(6)}}


def release_connection(scenario, components: list[Component], by_master: bool = False) -> list[Connection]:
    """The ``release_signal`` output -> the payload's ``release`` input; ValueError naming the
    scenario's field when no unit of the run has that output. ``by_master``: our payload
    unit, released by the master's event (``PayloadEvents`` reads the signal): checked,
    not connected."""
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
    return [] if by_master else [Connection(unit, var, NAME, "release")]


def payload_system(scenario, board: PortBoard, refined: bool, n_sub: int, replaced: bool = False
                   ) -> tuple[list[Component], list[Connection], list[str]]:
    """(components, connections, recorded signals) of the payload; nothing without one.
    ``board``: the run's units and their ports; the payload hangs at its carrier's port C1.
    ``replaced``: a user's FMU stands in for ours (its parameters are its own)."""
    if scenario.payload is None:
        return [], [], []
    cons = hang(board, carrier(scenario, refined), "C1", NAME)
    if held_by_vehicle(scenario):
        cons += fixture_connections(board)
    signals = [f"{NAME}.p_{i}" for i in (1, 2, 3)] + [f"{NAME}.nu_{i}" for i in range(1, 7)] + [f"{NAME}.carried"]
    signals += [f"{NAME}.impulse_{i}" for i in range(1, 7)] if not scenario.payload.carried_at_start else []
    if not scenario.payload.carried_at_start and getattr(scenario, "seabed", None) is not None and not replaced:
        from uvmms_environment.payload_contact import PayloadContact

        if PayloadContact.for_scenario(scenario) is not None:
            signals += [f"{NAME}.F_c_{i}" for i in (1, 2, 3)] + [f"{NAME}.fn_c"]
    params = {} if replaced else {"n_substeps": n_sub, **_start_parameters(scenario)}
    return [Component(NAME, str(board.path(NAME)), params)], cons, signals


class PayloadEvents:
    """The payload's events for the master (``orchestrator.events``): the pick-up (at t1,
    or from t1 on with ``pickup: {after: ...}``, when the jaw's frame is within the grasp
    tolerance of the payload's grasp frame) as an inelastic impact of the whole system
    (``uvmms_physics.impulse.capture``: the vehicle's and every joint's velocity jump, the
    payload takes the port's twist), and the release at t2 (the payload leaves as a free
    body with the port's pose and twist, no jump). Each re-initialises the units it changes
    at that communication point. ``log``: one entry per event (time, jaw distance and
    angle, impulse, energy lost, the vehicle's and the joints' jumps); ``notes``: what
    the run says once (a pick-up that did not happen and why)."""

    def __init__(self, scenario, refined: bool, H: float):
        from uvmms_physics.payload import PayloadUnit

        self.sc, self.refined, self.H = scenario, refined, float(H)
        self.p = p = scenario.payload
        self.model = scenario.model
        self.port = p.port(self.model)[1:]
        self.I_p = PayloadUnit(self.model.spec, p.body).I
        self.carried = p.carried_at_start
        self.picked = p.carried_at_start
        self.released = False
        self.closest = None  # (distance, angle, t) before a pick-up
        self.log: list[dict] = []
        self.notes: list[str] = []
        self._tr = None

    # -- reading the units --------------------------------------------------------------
    def _plant_names(self):
        from fmus.build import link_name

        out = []
        for a in self.model.spec.arms:
            L = len(a.joints)
            out.append([(link_name(a.name, l), 1) for l in range(1, L + 1)] if self.refined
                       else [(a.name, l) for l in range(1, L + 1)])
        return out

    def _transfers(self, ex):
        if self._tr is None:
            u = ex.units
            veh = u[ex.index["vehicle"]]
            tv = veh.transfer([f"p_{i}" for i in (1, 2, 3)] + [f"Q_{i}" for i in (1, 2, 3, 4)]
                              + [f"nu_{i}" for i in range(1, 7)])
            joints = []
            for arm in self._plant_names():
                for unit, l in arm:
                    joints.append((unit, l, u[ex.index[unit]].transfer([f"q_{l}", f"qd_{l}"])))
            pl = u[ex.index[NAME]].transfer([f"p_{i}" for i in (1, 2, 3)] + [f"Q_{i}" for i in (1, 2, 3, 4)]
                                           + [f"nu_{i}" for i in range(1, 7)])
            self._tr = (tv, joints, pl)
        return self._tr

    def _state(self, ex):
        """(whole-system state x (13 + 2nq), payload state (13)) from the units at their time."""
        tv, joints, pl = self._transfers(ex)
        xv = ex.units[ex.index["vehicle"]].get(tv).copy()
        qq = np.array([ex.units[ex.index[unit]].get(t).copy() for unit, _, t in joints]).reshape(-1, 2)
        xp = ex.units[ex.index[NAME]].get(pl).copy()
        return np.r_[xv, qq[:, 0], qq[:, 1]], xp

    def _reinit_plant(self, x) -> dict:
        """Start values of the vehicle and every joint unit for whole-system state x."""
        from uvmms_physics.spatial import quat_to_rot, rpy_from_rot

        rpy = rpy_from_rot(quat_to_rot(x[3:7] / np.linalg.norm(x[3:7])))
        out = {"vehicle": {**{f"p0_{i + 1}": float(x[i]) for i in range(3)},
                           **{f"rpy0_{i + 1}": float(rpy[i]) for i in range(3)},
                           **{f"nu0_{i + 1}": float(x[7 + i]) for i in range(6)}}}
        nq = self.model.nq
        j = 0
        for arm in self._plant_names():
            for unit, l in arm:
                out.setdefault(unit, {}).update({f"q0_{l}": float(x[13 + j]), f"qd0_{l}": float(x[13 + nq + j])})
                j += 1
        return out

    @staticmethod
    def _free_values(xp, *, carried: bool) -> dict:
        from uvmms_physics.spatial import quat_to_rot, rpy_from_rot

        rpy = rpy_from_rot(quat_to_rot(xp[3:7] / np.linalg.norm(xp[3:7])))
        return {"carried0": int(carried), **{f"p0_{i + 1}": float(xp[i]) for i in range(3)},
                **{f"rpy0_{i + 1}": float(rpy[i]) for i in range(3)},
                **{f"Q0_{i + 1}": float(xp[3 + i]) for i in range(4)},
                **{f"nu0_{i + 1}": float(xp[7 + i]) for i in range(6)}}

    # -- the event source -----------------------------------------------------------------
    def check(self, ex, t: float):
        p, eps = self.p, 1e-9 * self.H
        if not self.picked and t >= p.pickup_time - eps and t < p.release_time - eps:
            x, xp = self._state(ex)
            dist, ang = p.grasp_offset(self.model, x, xp)
            if self.closest is None or dist < self.closest[0]:
                self.closest = (dist, ang, t)
            if p.within(dist, ang):
                return self._capture(t, x, xp, dist, ang)
            if not p.pickup_after:  # at t1 only: said once, not picked up
                self.picked = True  # no further attempt
                self._missed(t, dist, ang)
            return None
        if self.carried and not self.released and (t >= p.release_time - eps or self._signalled(ex)):
            x, xp = self._state(ex)  # carried: the payload's outputs are the port's pose and twist
            self.carried, self.released = False, True
            self.log.append({"event": "release", "time": t, "energy_lost": 0.0, "impulse": [0.0] * 6})
            return {NAME: {**self._free_values(xp, carried=False), "fixture0": 0}}
        return None

    def _signalled(self, ex) -> bool:
        """The ``release_signal`` output (after the sweep at this point) above 0.5."""
        sig = self.p.release_signal
        if sig is None:
            return False
        if getattr(self, "_sig", None) is None:
            self._sig = ex.units[ex.index[sig[0]]].transfer([sig[1]])
        return bool(ex.units[ex.index[sig[0]]].get(self._sig)[0] > 0.5)

    def _missed(self, t, dist, ang):
        p = self.p
        from uvmms_physics.payload import missed_pickup_message

        msg = missed_pickup_message(p, t, dist, ang)
        self.log.append({"event": "missed pick-up", "time": t, "distance": dist, "angle": ang})
        if p.strict:
            raise PickupMissed(msg, t)
        self.notes.append(msg)

    def finish(self, t_end: float) -> None:
        """At the end of a run: a pick-up ``after`` t1 that never happened is said (or raised)."""
        p = self.p
        if not self.picked and p.pickup_after and self.closest is not None:
            self.picked = True
            d, a, t = self.closest
            self._missed(t, d, a)

    def _capture(self, t, x, xp, dist, ang):
        from uvmms_physics.impulse import capture, joint_names

        c = capture(self.model, x, self.p.arm, self.port, self.I_p, xp)
        self.picked = self.carried = True
        nq = self.model.nq
        self.log.append({"event": "pick-up", "time": t, "distance": dist, "angle": ang,
                         "impulse": (-c.impulse).tolist(),  # the payload's momentum change, at C
                         "energy_before": c.energy_before,
                         "energy_lost": c.energy_lost, "vehicle_jump": c.du[:6].tolist(),
                         "joint_jump": c.du[6:6 + nq].tolist(), "joints": joint_names(self.model)})
        out = self._reinit_plant(c.x)
        out[NAME] = {"carried0": 1, **{f"J0_{i + 1}": float(-c.impulse[i]) for i in range(6)}}
        return out


class PickupMissed(SimulationError):
    """A pick-up with ``strict`` that did not happen (the jaw too far from the grasp frame)."""

    def __init__(self, message: str, time: float | None = None):
        super().__init__(message, NAME, time)


def events(scenario, ss, info: dict) -> list:
    """The event sources of a run of ``scenario`` (system ``ss``): [PayloadEvents] with our
    payload unit, else none (a user's tool FMU keeps its own switching). ``info`` gets the
    events' log (``info["events"]``) and the notes."""
    p = scenario.payload
    if p is None or NAME not in ss.specs:
        return []
    ev = PayloadEvents(scenario, bool(ss.aliases), ss.step_size)
    info["events"] = ev.log
    info.setdefault("notes", [])
    return [ev]


def finished(sources: list, result, t_end: float):
    """The run's result, with what the event sources say at the end in its notes."""
    for ev in sources:
        ev.finish(t_end)
        notes = result.info.setdefault("notes", [])
        notes += [n for n in ev.notes if n not in notes]
        result.info["events"] = ev.log
    return result


def _feedforward_arm(scenario):
    """The carrying arm's spec if its controller's gravity feed-forward is to include the
    payload (``feedforward: gravity`` and the payload's ``feedforward`` not false), else None."""
    p = scenario.payload
    if p is None or not p.feedforward:
        return None
    a = next((a for a in scenario.arms if a.index == p.arm), None)
    return a if a is not None and getattr(a, "feedforward", "none") == "gravity" else None


def with_payload_feedforward(ctrl: list[UnitSpec], scenario) -> list[UnitSpec]:
    """The controller units, the carrying arm's joint controller told of the payload (its
    body and port: the feed-forward holds it while its ``carried`` input is 1)."""
    a = _feedforward_arm(scenario)
    if a is None:
        return ctrl
    from uvmms_control.arm_modes import controller_name

    p = scenario.payload
    _, pos, rpy = p.port(scenario.model)
    out = []
    for u in ctrl:
        if u.name == controller_name(a.name) and u.defaults.get("feedforward") == "gravity":
            d = dict(u.defaults)
            d["payload"] = {"body": p.body_dict, "position": [float(v) for v in pos], "rpy": [float(v) for v in rpy],
                            "carried_at_start": bool(p.carried_at_start)}
            u = dataclasses.replace(u, defaults=d)
        out.append(u)
    return out


def feedforward_connection(scenario, ctrl: list[UnitSpec]) -> list[Connection]:
    """payload.carried -> the carrying arm's joint controller's ``carried`` input."""
    a = _feedforward_arm(scenario)
    if a is None:
        return []
    from uvmms_control.arm_modes import controller_name

    name = controller_name(a.name)
    if not any(u.name == name and "payload" in u.defaults for u in ctrl):
        return []
    return [Connection(NAME, "carried", name, "carried")]
