"""Vehicle controller FMU: the PD of Figure 10 (Table 4) with thruster allocation within the
per-thruster limits (``uvmms_control.VehiclePD``): parameter ``allocation`` 0 = the
pseudo-inverse of T(alpha) with saturation (the paper's), 1 = bounded least squares. The
outputs ``alloc_residual_*`` are T u minus the demanded body wrench (0 when reachable)."""
from __future__ import annotations

import numpy as np

from uvmms_control import signal_names as sn
from uvmms_control.allocation import ALLOC_ROWS
from uvmms_control.vehicle_pd import ALLOCATIONS, VehiclePD

from ..common.slave import BulkSlave, UnitError
from ..common.variables import TWIST, Table

DOFS = ("x", "y", "z", "roll", "pitch", "yaw")
POSE_UNITS = ("m", "m", "m", "rad", "rad", "rad")
RATE_UNITS = ("m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s")
MODES = ("full", "world_depth")


def vehicle_controller_table(d: dict) -> Table:
    t = Table()
    T = np.asarray(d["thruster_matrix"], float)
    n = T.shape[1]
    t.add("kp", [f"kp_{x}" for x in DOFS], "parameter", ("N/m",) * 3 + ("N.m/rad",) * 3,
          "proportional gain (Table 4)", list(d["kp"]))
    t.add("kd", [f"kd_{x}" for x in DOFS], "parameter", ("N.s/m",) * 3 + ("N.m.s/rad",) * 3,
          "derivative gain (Table 4)", list(d["kd"]))
    t.add("mask", [f"control_{x}" for x in DOFS], "parameter", "1", "1: this DOF is controlled, 0: not",
          [1.0 if m else 0.0 for m in d["dof_mask"]])
    t.add("mode", "mode", "parameter", "1", "0: full PD; 1: world_depth (world-frame vertical force only, 6.5)",
          MODES.index(d["mode"]), type="Integer")
    t.add("allocation", "allocation", "parameter", "1",
          "thruster allocation: 0: pseudo-inverse and saturation (paper); 1: bounded least squares",
          ALLOCATIONS.index(d.get("allocation", "pseudo-inverse")), type="Integer")
    rows = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]
    for i in range(6):
        t.add(f"T_{i + 1}", [f"T_{i + 1}_{j + 1}" for j in range(n)], "parameter", "m" if i >= 3 else "1",
              f"thruster configuration matrix T(alpha), row {rows[i]} (eq. 38)", list(T[i]))
    t.add("u_min", [f"u_min_{j + 1}" for j in range(n)], "parameter", "N", "thruster force lower limit",
          list(d["thrust_min"]))
    t.add("u_max", [f"u_max_{j + 1}" for j in range(n)], "parameter", "N", "thruster force upper limit",
          list(d["thrust_max"]))
    t.add("p", ["p_1", "p_2", "p_3"], "input", "m", "vehicle position, world NED", kind="position", frame="body")
    t.add("Q", ["Q_1", "Q_2", "Q_3", "Q_4"], "input", "1", "vehicle attitude quaternion (w, x, y, z)", [1, 0, 0, 0],
          kind="attitude", frame="body")
    t.add("nu", [f"nu_{i}" for i in range(1, 7)], "input", TWIST, "vehicle body twist [omega; v]",
          kind="twist", frame="body")
    t.add("eta_d", [sn.vehicle_reference(x) for x in DOFS], "input", POSE_UNITS, "reference pose (world position, ZYX angles)",
          kind="pose", frame="body")
    t.add("eta_d_dot", [sn.vehicle_reference_rate(x) for x in DOFS], "input", RATE_UNITS, "reference pose rate (analytic)",
          kind="pose_rate", frame="body")
    deps = tuple(t.group_names("p", "Q", "nu", "eta_d", "eta_d_dot"))
    t.add("u", [f"u_{j + 1}" for j in range(n)], "output", "N", "thruster force command (saturated)",
          depends_on=deps, kind="thruster_force", frame="thruster")
    t.add("alloc_residual", [f"alloc_residual_{r}" for r in ALLOC_ROWS], "output", ("N",) * 3 + ("N.m",) * 3,
          "allocation residual T u - w: body wrench the thrusters fail to produce (0: demand reachable)",
          depends_on=deps)
    return t


class VehicleControllerSlave(BulkSlave):
    """UVMMS vehicle PD controller with thruster allocation and saturation (paper Figure 10)."""

    @classmethod
    def table(cls, defaults):
        return vehicle_controller_table(defaults)

    def initialize(self):
        n = len(self.tab.names("u"))
        T = np.array([[self.r[self.tab.groups[f"T_{i}"]][j] for j in range(n)] for i in range(1, 7)])
        mode = self.ints["mode"]
        if mode not in (0, 1):
            raise UnitError(f"parameter mode: expected 0 (full) or 1 (world_depth), got {mode}")
        alloc = self.ints["allocation"]
        if alloc not in (0, 1):
            raise UnitError(f"parameter allocation: expected 0 (pseudo-inverse) or 1 (bounded), got {alloc}")
        if np.any(self.g("u_min") > self.g("u_max")):
            raise UnitError("parameters u_min_* / u_max_*: a lower limit exceeds its upper limit")
        self.pd = VehiclePD(T, self.g("kp").copy(), self.g("kd").copy(), self.g("u_min").copy(),
                            self.g("u_max").copy(), dof_mask=self.g("mask") > 0.5, mode=MODES[mode],
                            allocation=ALLOCATIONS[alloc])

    def step(self, t, dt):
        pass  # no state: a PD sampled at each communication point

    def compute_outputs(self):
        # the two outputs alone (the same arithmetic as evaluate()'s, without its other diagnostics)
        u, residual = self.pd.thrust_and_residual(self.g("p"), self.g("Q"), self.g("nu"), self.g("eta_d"),
                                                  self.g("eta_d_dot"))
        self.g("u")[:] = u
        self.g("alloc_residual")[:] = residual
