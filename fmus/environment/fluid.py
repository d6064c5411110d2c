"""Fluid FMU: the scenario's flow field (``uvmms_environment``: currents, depth profiles, waves)
evaluated at the bodies it serves. Inputs: each body's centre of buoyancy p_<i>_1..3 (m, world
NED; the plant units' ``p_b`` outputs). Outputs, over the step [t_k, t_k + h]: the fluid velocity
v_f_<i>_1..3 and acceleration a_f_<i>_1..3 there (world frame; a_f the material acceleration
dv/dt + (v . grad) v), and the wave elevation eta_<i> above the body (m, up). Body i is
``bodies[i - 1]`` of the build data (the vehicle, then every arm link). Probes (``probes``:
each arm's end effector) only watch the flow: inputs p_ee_<j>_1..3, outputs v_f_ee_<j>_1..3 and
eta_ee_<j>. The same ``FlowSampler`` serves the monolithic reference, so both see the same field."""
from __future__ import annotations

import numpy as np

from uvmms_environment.flow import FlowSampler
from uvmms_environment.flow_spec import FlowSpecError, make_flow

from ..common.slave import BulkSlave, UnitError
from ..common.variables import Table


def irregular_parts(spec: dict) -> list[int]:
    """1-based indices of the flow's irregular seas: each has an Integer parameter seed_<p>."""
    return [p for p, part in enumerate(spec["parts"], 1) if part["type"] == "irregular_sea"]


def fluid_table(d: dict) -> Table:
    t = Table()
    t.add("step_size", "step_size", "parameter", "s",
          "sampling step of the flow: the communication step size the master uses", d["step_size"])
    for p in irregular_parts(d["flow"]):
        t.add(f"seed_{p}", f"seed_{p}", "parameter", "1",
              f"seed of irregular sea flow.parts[{p - 1}] (PCG64: phases, frequencies, directions)",
              d["flow"]["parts"][p - 1]["seed"], type="Integer")
    for i, body in enumerate(d["bodies"], 1):
        t.add(f"p{i}", [f"p_{i}_{c}" for c in (1, 2, 3)], "input", "m",
              f"centre of buoyancy of {body}, world NED (where the flow is evaluated)", 0.0,
              kind="position", frame="body")
    for i, body in enumerate(d["bodies"], 1):
        dep = tuple(f"p_{i}_{c}" for c in (1, 2, 3))
        t.add(f"v_f{i}", [f"v_f_{i}_{c}" for c in (1, 2, 3)], "output", "m/s",
              f"fluid velocity at {body}, world frame, at the step start", depends_on=dep,
              kind="linear_velocity", frame="world")
        t.add(f"a_f{i}", [f"a_f_{i}_{c}" for c in (1, 2, 3)], "output", "m/s2",
              f"fluid acceleration at {body} (material: dv/dt + (v.grad)v), world frame", depends_on=dep,
              kind="linear_acceleration", frame="world")
        t.add(f"eta{i}", f"eta_{i}", "output", "m", f"wave elevation above the still-water level at {body}",
              depends_on=dep[:2])
    for j, probe in enumerate(d.get("probes", ()), 1):
        t.add(f"p_ee{j}", [f"p_ee_{j}_{c}" for c in (1, 2, 3)], "input", "m", f"position of {probe}, world NED",
              0.0, kind="position", frame="end_effector")
    for j, probe in enumerate(d.get("probes", ()), 1):
        dep = tuple(f"p_ee_{j}_{c}" for c in (1, 2, 3))
        t.add(f"v_f_ee{j}", [f"v_f_ee_{j}_{c}" for c in (1, 2, 3)], "output", "m/s",
              f"fluid velocity at {probe} (a probe: no body is fed from it), world frame", depends_on=dep)
        t.add(f"eta_ee{j}", f"eta_ee_{j}", "output", "m", f"wave elevation above the still-water level at {probe}",
              depends_on=dep[:2])
    return t


class FluidSlave(BulkSlave):
    """UVMMS flow field: uniform currents, depth profiles and linear waves, evaluated at each
    body's centre of buoyancy once per communication step."""

    @classmethod
    def table(cls, defaults):
        return fluid_table(defaults)

    def initialize(self):
        d = self.DEFAULTS
        spec = {**d["flow"], "parts": [dict(p) for p in d["flow"]["parts"]]}
        for p in irregular_parts(spec):
            spec["parts"][p - 1]["seed"] = self.ints[f"seed_{p}"]
        try:
            flow = make_flow(spec, "flow", gravity=d["gravity"])
        except FlowSpecError as exc:
            raise UnitError(f"parameters: {exc}") from None
        h = float(self.g("step_size")[0])
        if not h > 0:
            raise UnitError(f"parameter step_size: expected a positive number (s), got {h!r}")
        self.sampler = FlowSampler(flow, self._t_start, h)
        n, m = len(d["bodies"]), len(d.get("probes", ()))
        grp = self.tab.groups

        def rows(fmt, k):
            return [np.arange(grp[fmt.format(i)].start, grp[fmt.format(i)].stop) for i in range(1, k + 1)]
        self._n = n
        self._p = np.array(rows("p{}", n) + rows("p_ee{}", m), dtype=np.intp).reshape(n + m, 3)
        self._v = np.array(rows("v_f{}", n) + rows("v_f_ee{}", m), dtype=np.intp).reshape(n + m, 3)
        self._a = np.array(rows("a_f{}", n), dtype=np.intp).reshape(n, 3)
        self._e = np.array([grp[f"eta{i}"].start for i in range(1, n + 1)] +
                           [grp[f"eta_ee{j}"].start for j in range(1, m + 1)], dtype=np.intp)

    def step(self, t, dt):
        h = self.sampler.h
        if abs(dt - h) > 1e-9 * h:
            raise UnitError(f"communication step {dt!r} s differs from parameter step_size {h!r} s (the flow "
                            "is sampled on that grid)")

    def compute_outputs(self):
        v_f, a_f, eta = self.sampler.inputs(self.r[self._p], self.sampler.index(self._time))
        self.r[self._v] = v_f
        self.r[self._a] = a_f[:self._n]
        self.r[self._e] = eta
