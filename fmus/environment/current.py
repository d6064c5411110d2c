"""Current FMU: the ocean current of a scenario (``uvmms_physics.current``) on the
communication grid, as the plant units' fluid inputs. Over the step [t_k, t_k + h] it
outputs v_f = V(t_k) and a_f = (V(t_k + h) - V(t_k)) / h (world frame): the current is
linear over each step. The outputs depend on time only."""
from __future__ import annotations

from uvmms_physics.current import CurrentSampler, make_current

from ..common.params import nested_numbers, with_nested_numbers
from ..common.slave import BulkSlave, UnitError
from ..common.variables import Table

# SI unit of each number of a current's description (uvmms_physics.current's to_dict)
_UNITS = {"velocity": "m/s", "times": "s", "mean": "m/s", "std": "m/s", "mu": "1/s", "initial": "m/s",
          "min": "m/s", "max": "m/s"}
_WHAT = {"velocity": "velocity, world frame", "times": "time of a table row", "mean": "mean velocity, world frame",
         "std": "stationary standard deviation of the Gauss-Markov process",
         "mu": "inverse time constant of the Gauss-Markov process", "initial": "initial velocity, world frame",
         "min": "lower velocity bound (-1e300: none)", "max": "upper velocity bound (1e300: none)"}


def current_table(d: dict) -> Table:
    t = Table()
    t.add("step_size", "step_size", "parameter", "s",
          "sampling step of the current: the communication step size the master uses", d["step_size"])
    if d["current"]["type"] == "gauss_markov":
        t.add("seed", "seed", "parameter", "1", "seed of the Gauss-Markov process's random generator (PCG64)",
              d["current"]["seed"], type="Integer")
    for name, key, value in nested_numbers(d["current"], skip=("seed",)):  # every number a parameter
        t.add(name, name, "parameter", _UNITS[key], f"current ({d['current']['type']}): {_WHAT[key]}", value)
    t.add("v_f", ["v_f_1", "v_f_2", "v_f_3"], "output", "m/s", "current (fluid) velocity at the step start, world frame",
          depends_on=(), kind="linear_velocity", frame="world")
    t.add("a_f", ["a_f_1", "a_f_2", "a_f_3"], "output", "m/s2",
          "current (fluid) acceleration over the coming step, world frame", depends_on=(),
          kind="linear_acceleration", frame="world")
    return t


class CurrentSlave(BulkSlave):
    """UVMMS ocean current: constant, a table of (t, V) or a first-order Gauss-Markov process,
    linear over each communication step."""

    @classmethod
    def table(cls, defaults):
        return current_table(defaults)

    def initialize(self):
        p = {v.name: float(self.r[i]) for i, v in enumerate(self.tab.reals()) if v.causality == "parameter"}
        spec = with_nested_numbers(self.DEFAULTS["current"], p, skip=("seed",))  # its numbers: the parameters
        if "seed" in self.ints:
            if self.ints["seed"] < 0:
                raise UnitError(f"parameter seed: expected a non-negative integer, got {self.ints['seed']}")
            spec["seed"] = self.ints["seed"]
        model = make_current(spec, "current")
        h = float(self.g("step_size")[0])
        if not h > 0:
            raise UnitError(f"parameter step_size: expected a positive number (s), got {h!r}")
        self.sampler = CurrentSampler(model, self._t_start, h)

    def step(self, t, dt):
        h = self.sampler.h
        if abs(dt - h) > 1e-9 * h:
            raise UnitError(f"communication step {dt!r} s differs from parameter step_size {h!r} s (the current "
                            "is sampled on that grid)")

    def compute_outputs(self):
        v_f, a_f = self.sampler.inputs(self.sampler.index(self._time))
        self.g("v_f")[:] = v_f
        self.g("a_f")[:] = a_f
