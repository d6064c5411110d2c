"""References FMU: the reference trajectories of a scenario (vehicle pose and every
controlled arm's joints, with analytic rates), including the inverse kinematics of
task-space arms (eq. 44). Outputs depend on time only."""
from __future__ import annotations

import numpy as np

from uvmms_control.ik import ArmIK
from uvmms_control.references import make_reference
from uvmms_physics import build_model, parse_system

from ..common.slave import BulkSlave
from ..common.variables import Table
from .vehicle_controller import DOFS, POSE_UNITS, RATE_UNITS


def references_table(d: dict) -> Table:
    t = Table()
    t.add("eta_d", [f"eta_d_{x}" for x in DOFS], "output", POSE_UNITS, "reference pose (world position, ZYX angles)",
          depends_on=())
    t.add("eta_d_dot", [f"eta_d_dot_{x}" for x in DOFS], "output", RATE_UNITS, "reference pose rate (analytic)",
          depends_on=())
    for arm in d["arms"]:
        qu = ["rad" if j == "revolute" else "m" for j in arm["joint_types"]]
        L = len(qu)
        k = arm["name"]
        t.add(f"{k}_q_d", [f"{k}_q_d_{l}" for l in range(1, L + 1)], "output", qu,
              f"reference joint position of {k}" + (" (inverse kinematics of eq. 44)" if arm["mode"] == "task" else ""),
              depends_on=())
        t.add(f"{k}_qd_d", [f"{k}_qd_d_{l}" for l in range(1, L + 1)], "output", [u + "/s" for u in qu],
              f"reference joint rate of {k}", depends_on=())
    return t


class ReferencesSlave(BulkSlave):
    """UVMMS scenario references: windowed sines, ramps, the 6.6 spiral and task-space IK."""

    @classmethod
    def table(cls, defaults):
        return references_table(defaults)

    def initialize(self):
        d = self.DEFAULTS
        self.vref = [make_reference(d["vehicle"][x], f"vehicle_reference.{x}") for x in DOFS]
        self.arms = []
        model = None
        for a in d["arms"]:
            if a["mode"] == "task":
                if model is None:
                    model = build_model(parse_system(d["system"], f"{self.instance_name} system"))
                refs = [make_reference(r, f"arms.{a['name']}.reference") for r in a["task_reference"]]
                ik = ArmIK(model, a["index"], q0=np.array(a["q0"]), **a.get("ik_options", {}))
                self.arms.append((a["name"], "task", refs, ik))
            else:
                refs = [make_reference(r, f"arms.{a['name']}.reference") for r in a["joint_reference"]]
                self.arms.append((a["name"], "joint", refs, None))

    def step(self, t, dt):
        pass

    def compute_outputs(self):
        t = self._time
        self.g("eta_d")[:] = [r.value(t) for r in self.vref]
        self.g("eta_d_dot")[:] = [r.rate(t) for r in self.vref]
        for name, mode, refs, ik in self.arms:
            if mode == "task":
                q, qd = ik.solve_with_rate(np.array([r.value(t) for r in refs]), np.array([r.rate(t) for r in refs]))
            else:
                q, qd = [r.value(t) for r in refs], [r.rate(t) for r in refs]
            self.g(f"{name}_q_d")[:] = q
            self.g(f"{name}_qd_d")[:] = qd

    def extra_state(self):
        return [ik.get_state() for _, _, _, ik in self.arms if ik is not None]

    def restore_extra_state(self, s):
        iks = [ik for _, _, _, ik in self.arms if ik is not None]
        for ik, st in zip(iks, s or []):
            ik.set_state(st)
