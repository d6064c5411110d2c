"""Joint controller FMU for one arm: PID per joint (Table 5) with torque saturation,
sampled data with a forward-Euler integrator (``uvmms_control.JointPID``). Options:
gravity and buoyancy feed-forward (inputs: the vehicle attitude ``Q_*``;
``uvmms_control.feedforward``), and an initial integrator state ``I0_*`` (a start at
static equilibrium)."""
from __future__ import annotations

from uvmms_control.feedforward import GravityFeedforward
from uvmms_control.joint_pid import JointPID
from uvmms_physics import build_model, parse_system

from ..common.slave import BulkSlave
from ..common.variables import Table


def joint_controller_table(d: dict) -> Table:
    t = Table()
    types = d["joint_types"]
    L = len(types)
    qu = ["rad" if j == "revolute" else "m" for j in types]
    tu = ["N.m" if j == "revolute" else "N" for j in types]
    names = lambda p: [f"{p}_{l}" for l in range(1, L + 1)]  # noqa: E731
    t.add("kp", names("kp"), "parameter", [f"{a}/{b}" for a, b in zip(tu, qu)], "proportional gain (Table 5)",
          list(d["kp"]))
    t.add("ki", names("ki"), "parameter", [f"{a}/{b}/s" for a, b in zip(tu, qu)], "integral gain (Table 5)",
          list(d["ki"]))
    t.add("kd", names("kd"), "parameter", [f"{a}.s/{b}" for a, b in zip(tu, qu)], "derivative gain (Table 5)",
          list(d["kd"]))
    t.add("tau_max", names("tau_max"), "parameter", tu, "torque/force saturation", list(d["effort_limit"]))
    if "integral0" in d:
        t.add("I0", names("I0"), "parameter", [f"{u}.s" for u in qu],
              "initial integrator state (start at static equilibrium: K_I I0 = static torque)", list(d["integral0"]))
    t.add("q", names("q"), "input", qu, "measured joint position", kind="joint_position", frame="none")
    t.add("qd", names("qd"), "input", [u + "/s" for u in qu], "measured joint rate",
          kind="joint_velocity", frame="none")
    t.add("q_d", names("q_d"), "input", qu, "reference joint position", kind="joint_position", frame="none")
    t.add("qd_d", names("qd_d"), "input", [u + "/s" for u in qu], "reference joint rate (analytic)",
          kind="joint_velocity", frame="none")
    groups = ("q", "qd", "q_d", "qd_d")
    if d.get("feedforward") == "gravity":
        t.add("Q", [f"Q_{i}" for i in range(1, 5)], "input", "1",
              "vehicle attitude quaternion (w, x, y, z), vehicle to world (gravity feed-forward)", [1.0, 0, 0, 0],
              kind="attitude", frame="body")
        groups += ("Q",)
        if "payload" in d:  # a payload this arm carries: its weight and buoyancy too, while carried
            t.add("carried", "carried", "input", "1", "1 while this arm carries the payload (the payload unit's "
                  "carried output): the feed-forward includes it", float(d["payload"]["carried_at_start"]),
                  kind="signal", frame="none")
            groups += ("carried",)
    deps = tuple(t.group_names(*groups))
    t.add("tau", names("tau"), "output", tu, "joint torque/force command (saturated)", depends_on=deps,
          kind="joint_effort", frame="none")
    return t


class JointControllerSlave(BulkSlave):
    """UVMMS joint PID controller for one arm (paper Figure 10, Table 5)."""

    @classmethod
    def table(cls, defaults):
        return joint_controller_table(defaults)

    def initialize(self):
        d = self.DEFAULTS
        I0 = self.g("I0").copy() if "integral0" in d else None
        self.pid = JointPID(self.g("kp").copy(), self.g("ki").copy(), self.g("kd").copy(), self.g("tau_max").copy(),
                            integral=I0)
        self.ff = None
        if d.get("feedforward") == "gravity":
            model = build_model(parse_system(d["system"], f"{self.instance_name} system"))
            carrying = None
            if "payload" in d:
                from uvmms_physics.payload import merged_last_link, payload_body

                pl = d["payload"]
                carrying = build_model(merged_last_link(model.spec, d["arm_index"], payload_body(pl["body"]),
                                                        (pl["position"], pl["rpy"])))
            self.ff = GravityFeedforward(model, d["arm_index"], carrying)

    def step(self, t, dt):
        # the torque held over this step was computed from the integral before it (ZOH);
        # then I_{k+1} = I_k + e_k h, with e_k the error at the start of the step
        self.pid.advance(self.g("q"), self.g("q_d"), dt)

    def compute_outputs(self):
        if self.ff is not None and self.ff.carrying is not None:
            self.ff.carried = bool(self.g("carried")[0] > 0.5)
        tau_ff = None if self.ff is None else self.ff.torque(self.g("Q"), self.g("q"))
        self.g("tau")[:] = self.pid.torque(self.g("q"), self.g("qd"), self.g("q_d"), self.g("qd_d"), tau_ff)

    def extra_state(self):
        return self.pid.get_state()

    def restore_extra_state(self, s):
        if s is not None:
            self.pid.set_state(s)
