"""Open-loop joint torques for one arm (arm mode ``torque``): each joint's torque/force
is a reference shape of time (``uvmms_control.torque_mode``), evaluated at every
communication point and held over the step. No inputs, no state."""
from __future__ import annotations

import numpy as np

from uvmms_control.references import make_reference

from ..common.slave import BulkSlave
from ..common.variables import Table


def torque_profile_table(d: dict) -> Table:
    t = Table()
    tu = ["N.m" if j == "revolute" else "N" for j in d["joint_types"]]
    t.add("tau", [f"tau_{l}" for l in range(1, len(tu) + 1)], "output", tu,
          "joint torque/force, open loop: the scenario's reference at this communication point", depends_on=(),
          kind="joint_effort", frame="none")
    return t


class TorqueProfileSlave(BulkSlave):
    """UVMMS open-loop joint torques of one arm (reference shapes of time)."""

    @classmethod
    def table(cls, defaults):
        return torque_profile_table(defaults)

    def initialize(self):
        self.refs = [make_reference(p, f"torque[{i}]") for i, p in enumerate(self.DEFAULTS["profile"])]

    def step(self, t, dt):  # no state: the output is the reference at the unit's time
        pass

    def compute_outputs(self):
        self.g("tau")[:] = np.array([r.value(self._time) for r in self.refs])
