"""Thrusters FMU: the thruster model of ``uvmms_physics.thrusters`` between the vehicle
controller (its demanded forces u_j) and the vehicle (the forces f_j). Per thruster a
first-order lag (tau_j), force limits (f_min_j, f_max_j); one thrust curve for all
(curve_command_i -> curve_thrust_i, linear between points). The forces are the state at
the communication point (no direct feedthrough); the commands follow the demand."""
from __future__ import annotations

import numpy as np

from uvmms_physics.thrusters import COMMAND_MAPS, ThrustCurve, ThrusterBank, ThrusterModel

from ..common.slave import BulkSlave, UnitError
from ..common.variables import Table


def thrusters_table(d: dict) -> Table:
    t = Table()
    n = len(d["time_constant"])
    curve = d["curve"]
    idx = range(1, n + 1)
    t.add("tau", [f"tau_{j}" for j in idx], "parameter", "s", "time constant of the thrust's first-order lag",
          list(d["time_constant"]))
    t.add("f_min", [f"f_min_{j}" for j in idx], "parameter", "N", "thrust lower limit (full reverse or less)",
          list(d["f_min"]))
    t.add("f_max", [f"f_max_{j}" for j in idx], "parameter", "N", "thrust upper limit (full forward or less)",
          list(d["f_max"]))
    t.add("command_map", "command_map", "parameter", "1",
          "demand to command: 0: the curve's inverse; 1: linear (u / full thrust of its side)",
          COMMAND_MAPS.index(d["command_map"]), type="Integer")
    k = range(1, len(curve["command"]) + 1)
    t.add("curve_command", [f"curve_command_{i}" for i in k], "parameter", "1",
          f"thrust curve {curve.get('name', 'table')!r}: normalised command (-1 .. 1) of each point",
          list(curve["command"]))
    t.add("curve_thrust", [f"curve_thrust_{i}" for i in k], "parameter", "N",
          f"thrust curve {curve.get('name', 'table')!r}: steady thrust of each point", list(curve["thrust"]))
    t.add("u", [f"u_{j}" for j in idx], "input", "N", "demanded thruster force (the allocation's output)",
          kind="thruster_force", frame="thruster")
    t.add("f", [f"f_{j}" for j in idx], "output", "N", "thruster force (lagged, within the curve and limits)",
          depends_on=(), kind="thruster_force", frame="thruster")
    t.add("cmd", [f"cmd_{j}" for j in idx], "output", "1", "normalised thruster command (-1 .. 1; PWM 1500 + 400 cmd us)",
          depends_on=tuple(t.names("u")), kind="signal", frame="thruster")
    return t


class ThrustersSlave(BulkSlave):
    """UVMMS thrusters: thrust curve, limits and first-order lag per thruster."""

    @classmethod
    def table(cls, defaults):
        return thrusters_table(defaults)

    def initialize(self):
        cmap = self.ints["command_map"]
        if cmap not in range(len(COMMAND_MAPS)):
            raise UnitError(f"parameter command_map: expected 0 (inverse) or 1 (linear), got {cmap}")
        curve = ThrustCurve(self.g("curve_command").copy(), self.g("curve_thrust").copy(),
                            self.DEFAULTS["curve"].get("name", "table"))
        self.bank = ThrusterBank(ThrusterModel(curve, self.g("tau").copy(), self.g("f_min").copy(),
                                               self.g("f_max").copy(), COMMAND_MAPS[cmap]))

    def step(self, t, dt):
        self.bank.advance(self.g("u"), dt)

    def compute_outputs(self):
        cmd, f = self.bank.outputs(self.g("u"))
        self.g("cmd")[:] = cmd
        self.g("f")[:] = f

    def extra_state(self):
        return self.bank.get_state()

    def restore_extra_state(self, s):
        if s is not None:
            self.bank.set_state(np.asarray(s))
