"""Payload / tool FMU: one rigid body carried at an arm's port (its end effector) and
released at a time or on an input (a thin adapter over ``uvmms_physics.payload``)."""
from __future__ import annotations

import math

import numpy as np

from uvmms_physics.layout import SL_NU, SL_P, SL_Q
from uvmms_environment.payload_contact import PayloadContact
from uvmms_physics.payload import CARRIED, FREE, HELD, PayloadUnit, payload_body
from uvmms_physics.spatial import quat_from_rpy
from uvmms_physics.system_file import parse_system

from ..common.input_checks import bad_quaternion
from ..common.slave import PlantSlave, UnitError
from ..common.variables import MA6, SPATIAL_ACC, SYM6, TWIST, WRENCH, Table, per_second

_IU = np.array([int(ij[0]) - 1 for ij in SYM6])
_JU = np.array([int(ij[1]) - 1 for ij in SYM6])
NEVER = 1e30  # release_time / attach_time start value for "never" (XML doubles cannot be inf)


def payload_table(d: dict) -> Table:
    t = Table()
    env = d["environment"]
    t.add("g", "g", "parameter", "m/s2", "gravitational acceleration along world z (NED, down)", env["gravity"])
    t.add("rho", "rho", "parameter", "kg/m3", "fluid density", env["fluid_density"])
    t.add("release_time", "release_time", "parameter", "s", f"release at this time ({NEVER:g}: never)",
          d.get("release_time", NEVER))
    t.add("attach_time", "attach_time", "parameter", "s",
          f"picked up (inelastic attachment) at this time if free ({NEVER:g}: never)", d.get("attach_time", NEVER))
    t.add("carried0", "carried0", "parameter", "1", "1: carried at the port from the start; 0: free",
          int(d.get("carried", True)), type="Integer")
    t.add("fixture0", "fixture0", "parameter", "1", "0: free when not carried; 1: held fixed in the world (a fixture) "
          "until picked up; 2: held in the vehicle's fixture (its frame: the port F) until picked up",
          int(d.get("fixture", 0)), type="Integer")
    t.add("n_substeps", "n_substeps", "parameter", "1", "RK4 steps per communication step (free)", 1,
          type="Integer")
    t.add("p0", ["p0_1", "p0_2", "p0_3"], "parameter", "m", "initial position if free (carried0 = 0), world NED")
    t.add("rpy0", ["rpy0_1", "rpy0_2", "rpy0_3"], "parameter", "rad", "initial roll, pitch, yaw if free")
    t.add("Q0", [f"Q0_{i}" for i in range(1, 5)], "parameter", "1",
          "initial attitude quaternion (w, x, y, z) if free; all 0: from rpy0 (which cannot give every "
          "attitude at pitch +-90 deg)", [0, 0, 0, 0])
    t.add("nu0", [f"nu0_{i}" for i in range(1, 7)], "parameter", TWIST, "initial twist if free, body axes")
    t.add("J0", [f"J0_{i}" for i in range(1, 7)], "parameter", ["N.m.s"] * 3 + ["N.s"] * 3,
          "the impulse output from the start: the momentum change of the pick-up that started this carry (the "
          "master sets it when it re-initialises the unit at the pick-up)")
    t.add("vA", [f"vA_{i}" for i in range(1, 7)], "input", TWIST, "twist of the port frame C in C axes",
          kind="twist", frame="attachment")
    t.add("aA", [f"aA_{i}" for i in range(1, 7)], "input", SPATIAL_ACC, "spatial acceleration of C in C axes",
          kind="spatial_acceleration", frame="attachment")
    t.add("QA", [f"QA_{i}" for i in range(1, 5)], "input", "1", "attitude of C, quaternion (w, x, y, z), C to world",
          [1, 0, 0, 0], kind="attitude", frame="attachment")
    t.add("pA", [f"pA_{i}" for i in range(1, 4)], "input", "m", "origin of C in the world",
          kind="position", frame="attachment")
    t.add("release", "release", "input", "1", "> 0.5: released at the next communication point",
          kind="signal", frame="none")
    t.add("v_f", ["v_f_1", "v_f_2", "v_f_3"], "input", "m/s", "fluid velocity, world frame", list(env["fluid_velocity"]),
          kind="linear_velocity", frame="world")
    t.add("a_f", ["a_f_1", "a_f_2", "a_f_3"], "input", "m/s2", "fluid acceleration, world frame",
          list(env["fluid_acceleration"]), kind="linear_acceleration", frame="world")
    # the rates make the port's motion an interpolated (coupled) input: the corrector's
    # exchange at t+H then brings this unit's (Ma, b) at t+H to the carrier (second order;
    # without them the carrier interpolated a b evaluated at the port's motion of t)
    t.add("vA_rate", [f"vA_{i}_rate" for i in range(1, 7)], "input", per_second(TWIST),
          "time rate of vA_* over the coming step", kind="twist_rate", frame="attachment")
    t.add("aA_rate", [f"aA_{i}_rate" for i in range(1, 7)], "input", per_second(SPATIAL_ACC),
          "time rate of aA_* over the coming step", kind="spatial_acceleration_rate", frame="attachment")
    t.add("QA_rate", [f"QA_{i}_rate" for i in range(1, 5)], "input", "1/s", "time rate of QA_* over the coming step",
          kind="attitude_rate", frame="attachment")
    # the vehicle fixture's frame F (a port of the vehicle): the payload's frame while held there
    t.add("vF", [f"vF_{i}" for i in range(1, 7)], "input", TWIST, "twist of the vehicle fixture's frame F in F axes",
          kind="twist", frame="attachment")
    t.add("aF", [f"aF_{i}" for i in range(1, 7)], "input", SPATIAL_ACC, "spatial acceleration of F in F axes",
          kind="spatial_acceleration", frame="attachment")
    t.add("QF", [f"QF_{i}" for i in range(1, 5)], "input", "1", "attitude of F, quaternion (w, x, y, z), F to world",
          [1, 0, 0, 0], kind="attitude", frame="attachment")
    t.add("pF", [f"pF_{i}" for i in range(1, 4)], "input", "m", "origin of F in the world",
          kind="position", frame="attachment")
    t.add("vF_rate", [f"vF_{i}_rate" for i in range(1, 7)], "input", per_second(TWIST),
          "time rate of vF_* over the coming step", kind="twist_rate", frame="attachment")
    t.add("aF_rate", [f"aF_{i}_rate" for i in range(1, 7)], "input", per_second(SPATIAL_ACC),
          "time rate of aF_* over the coming step", kind="spatial_acceleration_rate", frame="attachment")
    t.add("QF_rate", [f"QF_{i}_rate" for i in range(1, 5)], "input", "1/s", "time rate of QF_* over the coming step",
          kind="attitude_rate", frame="attachment")
    motion = tuple(t.group_names("vA", "QA", "pA", "vF", "QF", "pF"))
    t.add("Ma", [f"Ma_{ij}" for ij in SYM6], "output", MA6,
          "articulated inertia at C: I_RB + M_A while carried, 0 once free (upper triangle)", depends_on=(),
          kind="articulated_inertia", frame="attachment")
    t.add("b", [f"b_{i}" for i in range(1, 7)], "output", WRENCH,
          "bias wrench at C: the port exerts Ma aC + b on the payload [n (N.m); f (N)]",
          depends_on=motion + tuple(t.group_names("v_f", "a_f")), kind="wrench", frame="attachment")
    t.add("MaF", [f"MaF_{ij}" for ij in SYM6], "output", MA6,
          "inertia at the vehicle fixture's frame F: I_RB + M_A while held there, else 0 (upper triangle)",
          depends_on=(), kind="articulated_inertia", frame="attachment")
    t.add("bF", [f"bF_{i}" for i in range(1, 7)], "output", WRENCH,
          "bias wrench at F while held there (else 0): the vehicle exerts MaF aF + bF on the payload",
          depends_on=motion + tuple(t.group_names("v_f", "a_f")), kind="wrench", frame="attachment")
    t.add("p", ["p_1", "p_2", "p_3"], "output", "m", "payload frame origin, world NED", depends_on=motion,
          kind="position", frame="body")
    t.add("Q", [f"Q_{i}" for i in range(1, 5)], "output", "1", "payload attitude quaternion (w, x, y, z)",
          [1, 0, 0, 0], depends_on=motion, kind="attitude", frame="body")
    t.add("nu", [f"nu_{i}" for i in range(1, 7)], "output", TWIST, "payload twist, body axes", depends_on=motion,
          kind="twist", frame="body")
    t.add("p_b", ["p_b_1", "p_b_2", "p_b_3"], "output", "m",
          "centre of buoyancy of the payload, world NED: where its fluid inputs v_f_*, a_f_* are meant",
          depends_on=motion, kind="position", frame="body")
    t.add("carried", "carried", "output", "1", "1 while carried at the port, 0 once free", depends_on=(),
          kind="signal", frame="none")
    if d.get("seabed") is not None:  # the free payload's seabed contact (uvmms_environment.payload_contact)
        t.add("F_c", ["F_c_1", "F_c_2", "F_c_3"], "output", "N",
              "seabed contact force on the free payload, world NED (sampled here, held over the coming step)",
              depends_on=())
        t.add("fn_c", "fn_c", "output", "N", "sum of the seabed's normal forces on the payload's contact spheres",
              depends_on=())
    t.add("impulse", [f"impulse_{i}" for i in range(1, 7)], "output", ["N.m.s"] * 3 + ["N.s"] * 3,
          "momentum change of the payload at the last pick-up, port axes [N.m.s; N.s]", depends_on=())
    return t


class PayloadSlave(PlantSlave):
    """UVMMS payload or tool: a rigid body with its hydrodynamics, carried at an arm's port
    (sends its (M_a, b) up) until released, then a free 6-DOF body (recorded pose, twist)."""

    @classmethod
    def table(cls, defaults):
        return payload_table(defaults)

    MONITOR_GROUPS = ("p_b",)  # computed when read: the flow field's input, free without one

    def initialize(self):
        d = self.DEFAULTS
        p = {v.name: float(self.r[i]) for i, v in enumerate(self.tab.reals()) if v.causality == "parameter"}
        system = {"format": "uvmms-system/1", "name": self.instance_name,
                  "environment": {"gravity": p["g"], "fluid_density": p["rho"]},
                  "vehicle": {"body": {"mass": 1.0, "inertia": [1.0, 1.0, 1.0], "center_of_gravity": [0, 0, 0],
                                       "volume": 0.0}}}
        spec = parse_system(system, f"{self.instance_name} parameters")
        body = payload_body(d["body"], f"{self.instance_name} body")
        never = lambda x: math.inf if x >= NEVER else x  # noqa: E731
        Q0 = self.g("Q0")
        Q0 = Q0 / np.linalg.norm(Q0) if np.any(Q0) else quat_from_rpy(*self.g("rpy0"))
        x0 = np.r_[self.g("p0"), Q0, self.g("nu0")]
        self.unit = PayloadUnit(spec, body, carried=bool(self.ints["carried0"]),
                                release_time=never(p["release_time"]), attach_time=never(p["attach_time"]),
                                n_substeps=max(1, self.ints["n_substeps"]), x0=x0, fixed=self.ints["fixture0"] == 1,
                                held=self.ints["fixture0"] == 2 and not self.ints["carried0"],
                                contact=None if d.get("seabed") is None else PayloadContact.from_data(d["seabed"]))
        self.unit.impulse[:] = self.g("J0")
        self._load_inputs(rates=False)

    def _load_inputs(self, rates: bool):
        u = self.unit
        u.vA[:], u.aA[:], u.QA[:], u.pA[:] = self.g("vA"), self.g("aA"), self.g("QA"), self.g("pA")
        if not float(u.QA @ u.QA) > 0.25:
            raise UnitError(bad_quaternion("QA", u.QA, "the attitude of the carrier's grasp frame",
                                           "the carrying arm's QC_* output"))
        u.vF[:], u.aF[:], u.QF[:], u.pF[:] = self.g("vF"), self.g("aF"), self.g("QF"), self.g("pF")
        if u.mode == HELD and not float(u.QF @ u.QF) > 0.25:
            raise UnitError(bad_quaternion("QF", u.QF, "the attitude of the vehicle fixture's frame",
                                           "the vehicle's QA_* output of the fixture's port"))
        u.release = bool(self.g("release")[0] > 0.5)
        u.v_f[:], u.a_f[:] = self.g("v_f"), self.g("a_f")

    def step(self, t, dt):
        self._load_inputs(rates=True)
        self.unit.t = t
        self.unit.step(dt)

    def compute_outputs(self):
        u = self.unit
        self._load_inputs(rates=False)
        u.evaluate()
        if not np.all(np.isfinite(u.b)):
            raise UnitError("payload bias wrench is not finite (diverging coupling?)")
        self.g("Ma")[:] = u.Ma[_IU, _JU]
        self.g("b")[:] = u.b
        self.g("MaF")[:] = u.MaF[_IU, _JU]
        self.g("bF")[:] = u.bF
        self.g("p")[:], self.g("Q")[:], self.g("nu")[:] = u.x[SL_P], u.x[SL_Q], u.x[SL_NU]
        self.g("carried")[:] = float(u.mode == CARRIED)
        self.g("impulse")[:] = u.impulse
        if u.contact is not None:
            on = u.mode == FREE and not u.fixed
            self.g("F_c")[:] = u.contact.force if on else 0.0
            self.g("fn_c")[:] = u.contact.normal if on else 0.0

    def compute_monitors(self):
        self.g("p_b")[:] = self.unit.cob_position()
