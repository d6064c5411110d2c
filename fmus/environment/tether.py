"""Tether FMU: a lumped-mass cable (``uvmms_environment.tether``) from a surface point to an
attachment port of the vehicle (or a port C of the unit carrying a link, for a link frame),
as ``uvmms_environment.attached.TetherRun``.

Inputs: the port's pose (pA, QA) and twist vA (port axes), the flow velocity v_f (world)
at the step start: they drive the step. With the scenario's flow field (build data
``flow``, the scenario-file form, and ``gravity``), the unit has no v_f input: it evaluates
the same field (``FlowSampler``, the fluid unit's) at its nodes at each step start. Outputs (of the state, and the port's attitude
for the wrench's axes): the wrench on the vehicle at the port, as a massless body
(M_a = 0, b = -W) or with the wrench coupling (w = W); the tensions at both ends and the
node positions (the shape). The cable's state (node positions and velocities) advances
over each step with the attachment moving at vA (held), the anchor at its velocity."""
from __future__ import annotations

import numpy as np

from uvmms_environment.attached import TetherRun
from uvmms_environment.scenario_keys import TetherSpec
from uvmms_environment.tether import TetherModel

from ..common.input_checks import bad_quaternion
from ..common.slave import BulkSlave, UnitError
from ..common.variables import MA6, SYM6, TWIST, WRENCH, Table

# the model's numbers: parameter name, TetherModel field, unit, description
_PARAMS = (("length", "length", "m", "unstretched length L"), ("EA", "EA", "N", "axial stiffness"),
           ("damping", "damping", "N.s", "axial damping (tension per strain rate)"),
           ("mass_per_length", "mass_per_length", "kg/m", "mass per unstretched length"),
           ("volume_per_length", "volume_per_length", "m3/m", "displaced volume per unstretched length"),
           ("diameter", "diameter", "m", "drag and added-mass diameter"),
           ("Cdn", "Cdn", "1", "normal drag coefficient"), ("Cdt", "Cdt", "1", "tangential drag coefficient"),
           ("Can", "Can", "1", "normal added-mass coefficient"),
           ("Cat", "Cat", "1", "tangential added-mass coefficient"),
           ("fluid_density", "fluid_density", "kg/m3", "fluid density"), ("gravity", "gravity", "m/s2", "gravity"),
           ("substep", "substep", "s", "integration substep (0: the accuracy default, l0 / (2 sqrt(EA / mu)))"))


def tether_table(d: dict) -> Table:
    n = int(d["segments"])
    t = Table()
    for name, _, unit, what in _PARAMS:
        t.add(name, name, "parameter", unit, f"tether: {what}", float(d[name]))
    t.add("anchor", [f"anchor_{i}" for i in (1, 2, 3)], "parameter", "m", "surface point at the start, world NED",
          list(d["anchor"]))
    t.add("anchor_velocity", [f"anchor_velocity_{i}" for i in (1, 2, 3)], "parameter", "m/s",
          "prescribed velocity of the surface point, world", list(d["anchor_velocity"]))
    t.add("pA0", [f"pA0_{i}" for i in (1, 2, 3)], "parameter", "m",
          "attachment point at the start (the static shape's end), world", list(d["pA0"]))
    t.add("v_f0", [f"v_f0_{i}" for i in (1, 2, 3)], "parameter", "m/s", "flow velocity for the starting static shape",
          list(d["v_f0"]))
    t.add("QA", [f"QA_{i}" for i in range(1, 5)], "input", "1",
          "attitude of the port, quaternion (w, x, y, z), to world",
          [1, 0, 0, 0], kind="attitude", frame="attachment")
    t.add("pA", [f"pA_{i}" for i in (1, 2, 3)], "input", "m", "attachment point (port origin), world",
          list(d["pA0"]), kind="position", frame="attachment")
    t.add("vA", [f"vA_{i}" for i in range(1, 7)], "input", TWIST, "twist of the port [omega; v], port axes",
          kind="twist", frame="attachment")
    if d.get("flow") is None:
        t.add("v_f", [f"v_f_{i}" for i in (1, 2, 3)], "input", "m/s", "flow velocity at the step start, world (uniform)",
              list(d["v_f0"]), kind="linear_velocity", frame="world")
    else:  # the scenario's flow field, evaluated by the unit at its nodes (as the fluid unit does at the bodies)
        t.add("step_size", "step_size", "parameter", "s",
              "sampling step of the flow field: the communication step size the master uses", d["step_size"])
    dep = tuple(t.names("QA"))  # the force is the state's; the attitude turns it into port axes
    t.add("Ma", [f"Ma_{ij}" for ij in SYM6], "output", MA6, "articulated inertia at the port: 0 (massless)",
          depends_on=(), kind="articulated_inertia", frame="attachment")
    t.add("b", [f"b_{i}" for i in range(1, 7)], "output", WRENCH, "bias wrench at the port: minus the cable's wrench",
          depends_on=dep, kind="wrench", frame="attachment")
    t.add("w", [f"w_{i}" for i in range(1, 7)], "output", WRENCH,
          "the cable's wrench on the vehicle at the port [n; f], port axes (wrench coupling)", depends_on=dep,
          kind="wrench", frame="attachment")
    t.add("F", [f"F_{i}" for i in (1, 2, 3)], "output", "N", "the cable's force on the vehicle, world", depends_on=())
    t.add("T_anchor", "T_anchor", "output", "N", "tension of the first segment (at the surface point)", depends_on=())
    t.add("T_vehicle", "T_vehicle", "output", "N", "magnitude of the cable's force on the vehicle", depends_on=())
    t.add("x_node", [f"x_node_{i}_{c}" for i in range(n + 1) for c in (1, 2, 3)], "output", "m",
          "node positions (the shape), world", depends_on=())
    t.add("segments", "segments", "parameter", "1", "number of segments N (fixed by the build)", n, type="Integer")
    return t


class TetherSlave(BulkSlave):
    """UVMMS tether: a lumped-mass cable from a surface point to a port of the vehicle."""

    @classmethod
    def table(cls, defaults):
        return tether_table(defaults)

    def initialize(self):
        n = self.ints["segments"]
        if n != int(self.DEFAULTS["segments"]):
            raise UnitError(f"parameter segments: fixed at {self.DEFAULTS['segments']} by the build, got {n}")
        kw = {f: float(self.g(name)[0]) for name, f, _, _ in _PARAMS}
        model = TetherModel(n_segments=n, **kw)
        probs = model.validate()
        if probs:
            raise UnitError("; ".join(f"parameter {f}: {m}" for f, m in probs))
        spec = TetherSpec(model, tuple(self.g("anchor")), tuple(self.g("anchor_velocity")), "vehicle", (0.0, 0.0, 0.0))
        flow, h = None, None
        if self.DEFAULTS.get("flow") is not None:
            from uvmms_environment.flow_spec import FlowSpecError, make_flow
            try:
                flow = make_flow(self.DEFAULTS["flow"], "flow", gravity=float(self.DEFAULTS["gravity"]))
            except FlowSpecError as exc:
                raise UnitError(f"parameters: {exc}") from None
            h = float(self.g("step_size")[0])
            if not h > 0:
                raise UnitError(f"parameter step_size: expected a positive number (s), got {h!r}")
        self.run = TetherRun(spec, self._t_start, flow, h)
        try:
            self.run.start(self.g("pA0").copy(), self.g("v_f0").copy())
        except ValueError as exc:
            raise UnitError(str(exc)) from None

    def _inputs(self):
        Q = self.g("QA")
        n = float(np.linalg.norm(Q))
        if not (np.isfinite(n) and n > 0):
            raise UnitError(bad_quaternion("QA", Q, "the attitude of the tether's port",
                                           "the vehicle's QA<k>_* output"))
        v_f = self.g("v_f").copy() if self.run.flow is None else None
        return self.g("pA").copy(), Q / n, self.g("vA").copy(), v_f

    def step(self, t, dt):
        if self.run.flow is not None and abs(dt - self.run.sampler.h) > 1e-9 * self.run.sampler.h:
            raise UnitError(f"communication step {dt!r} s differs from parameter step_size "
                            f"{self.run.sampler.h!r} s (the flow field is sampled on that grid)")
        self.run.advance(t, dt, *self._inputs())

    def compute_outputs(self):
        W = self.run.wrench(self._inputs()[1])
        if not np.all(np.isfinite(W)):
            raise UnitError(f"the tether's force is not finite at t = {self._time:g} s (the cable diverged: "
                            f"lower parameter substep)")
        rec = self.run.record()
        self.g("Ma")[:] = 0.0
        self.g("b")[:] = -W
        self.g("w")[:] = W
        self.g("F")[:] = rec["F"]
        self.g("T_anchor")[:] = rec["T_anchor"]
        self.g("T_vehicle")[:] = rec["T_vehicle"]
        self.g("x_node")[:] = self.run.data.x.ravel()

    def extra_state(self):
        return self.run.get_state()

    def restore_extra_state(self, s):
        if s is not None:
            self.run.set_state(s)
