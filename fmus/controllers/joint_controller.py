"""Joint controller FMU for one arm: PID per joint (Table 5) with torque saturation,
sampled data with a forward-Euler integrator (``uvmms_control.JointPID``)."""
from __future__ import annotations

from uvmms_control.joint_pid import JointPID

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
    t.add("q", names("q"), "input", qu, "measured joint position")
    t.add("qd", names("qd"), "input", [u + "/s" for u in qu], "measured joint rate")
    t.add("q_d", names("q_d"), "input", qu, "reference joint position")
    t.add("qd_d", names("qd_d"), "input", [u + "/s" for u in qu], "reference joint rate (analytic)")
    deps = tuple(t.group_names("q", "qd", "q_d", "qd_d"))
    t.add("tau", names("tau"), "output", tu, "joint torque/force command (saturated)", depends_on=deps)
    return t


class JointControllerSlave(BulkSlave):
    """UVMMS joint PID controller for one arm (paper Figure 10, Table 5)."""

    @classmethod
    def table(cls, defaults):
        return joint_controller_table(defaults)

    def initialize(self):
        self.pid = JointPID(self.g("kp").copy(), self.g("ki").copy(), self.g("kd").copy(), self.g("tau_max").copy())

    def step(self, t, dt):
        # the torque held over this step was computed from the integral before it (ZOH);
        # then I_{k+1} = I_k + e_k h, with e_k the error at the start of the step
        self.pid.advance(self.g("q"), self.g("q_d"), dt)

    def compute_outputs(self):
        self.g("tau")[:] = self.pid.torque(self.g("q"), self.g("qd"), self.g("q_d"), self.g("qd_d"))

    def extra_state(self):
        return self.pid.get_state()

    def restore_extra_state(self, s):
        if s is not None:
            self.pid.set_state(s)
