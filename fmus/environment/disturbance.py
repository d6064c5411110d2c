"""Disturbance FMU: a constant external wrench on the vehicle (``uvmms_physics.disturbance``).

It hangs at a port of the vehicle at O_0 (vehicle axes) as a massless body would: M_a = 0
and b = -W (the vehicle exerts M_a aA + b on it, so it exerts W on the vehicle), or, with
the wrench coupling, w = W. A world-frame wrench is turned into the vehicle axes with the
port's attitude QA at each communication point and held over the step; the outputs have
no state."""
from __future__ import annotations

import numpy as np

from uvmms_physics.disturbance import body_wrench

from ..common.input_checks import bad_quaternion
from ..common.slave import BulkSlave, UnitError
from ..common.variables import MA6, SYM6, WRENCH, Table


def disturbance_table(d: dict) -> Table:
    t = Table()
    t.add("force", ["force_1", "force_2", "force_3"], "parameter", "N",
          "force on the vehicle at O_0, world axes (world = 1) or vehicle axes", list(d["force"]))
    t.add("moment", ["moment_1", "moment_2", "moment_3"], "parameter", "N.m",
          "moment on the vehicle, world axes (world = 1) or vehicle axes", list(d["moment"]))
    t.add("world", "world", "parameter", "1",
          "1: force and moment constant in the world frame; 0: in the vehicle frame", int(d["frame"] == "world"),
          type="Integer")
    t.add("QA", [f"QA_{i}" for i in range(1, 5)], "input", "1", "attitude of the port (vehicle axes at O_0), "
          "quaternion (w, x, y, z), to world", [1, 0, 0, 0], kind="attitude", frame="attachment")
    qa = tuple(t.names("QA"))
    t.add("Ma", [f"Ma_{ij}" for ij in SYM6], "output", MA6, "articulated inertia at the port: 0 (massless)",
          depends_on=(), kind="articulated_inertia", frame="attachment")
    t.add("b", [f"b_{i}" for i in range(1, 7)], "output", WRENCH,
          "bias wrench at the port: minus the wrench on the vehicle [n (N.m); f (N)], vehicle axes", depends_on=qa,
          kind="wrench", frame="attachment")
    t.add("w", [f"w_{i}" for i in range(1, 7)], "output", WRENCH,
          "wrench on the vehicle at the port [n (N.m); f (N)], vehicle axes (wrench coupling)", depends_on=qa,
          kind="wrench", frame="attachment")
    return t


class DisturbanceSlave(BulkSlave):
    """UVMMS disturbance: a constant force and moment on the vehicle, in the world or the
    vehicle frame."""

    @classmethod
    def table(cls, defaults):
        return disturbance_table(defaults)

    def initialize(self):
        if self.ints["world"] not in (0, 1):
            raise UnitError(f"parameter world: expected 0 (vehicle frame) or 1 (world frame), got {self.ints['world']}")
        self._W = np.empty(6)
        prof = self.DEFAULTS.get("profile")  # the build data (UnitSpec defaults)
        self._profile = None
        if prof:  # open loop: the components given as reference shapes, evaluated at each communication point
            from uvmms_control.references import make_reference
            self._profile = [None if p is None else make_reference(p, f"profile[{i}]") for i, p in enumerate(prof)]

    def step(self, t, dt):  # no state: the outputs follow the port's attitude at each point
        pass

    def compute_outputs(self):
        Q = self.g("QA")
        n = float(np.linalg.norm(Q))
        if not (np.isfinite(n) and n > 0):
            raise UnitError(bad_quaternion("QA", Q, "the attitude of the vehicle's port at O_0",
                                           "the vehicle's QA<K+1>_* output"))
        f, m = self.g("force").copy(), self.g("moment").copy()
        if self._profile is not None:
            t = self._time
            for i, r in enumerate(self._profile):
                if r is not None:
                    (f if i < 3 else m)[i % 3] = r.value(t)
        body_wrench(f, m, bool(self.ints["world"]), Q / n, self._W)
        self.g("Ma")[:] = 0.0
        self.g("b")[:] = -self._W
        self.g("w")[:] = self._W
