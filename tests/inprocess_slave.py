"""An FMU adapter of ``fmus/`` instantiated in this process, without building the FMU.

pythonfmu 0.7.0's binary does little more than this: it imports the generated module,
takes its class (a subclass of the adapter with the unit's data as ``DEFAULTS``),
constructs it with ``instance_name`` (and resources, visible) as keyword arguments, and
forwards each FMI call to the method of the same meaning (fmi2SetReal -> set_real,
fmi2DoStep -> do_step, fmi2GetFMUstate -> _get_fmu_state, ...). Driving the class here
exercises the adapter code of the project's own sources, where the mutation run reaches
it; the tests of the built FMUs through fmpy (tests/test_fmu_units.py) stay as they are.
"""
from __future__ import annotations

import numpy as np

from fmus.build import UnitSpec, slave_type


class InProcessSlave:
    """``InProcessSlave(unit_spec, "vehicle")``: the adapter of ``unit_spec.kind`` with
    ``unit_spec.defaults``, and the FMI calls by variable name."""

    def __init__(self, u: UnitSpec, instance_name: str | None = None):
        self.slave = slave_type(u)(instance_name=instance_name or u.name)
        self.vr = {v.name: vr for vr, v in self.slave.vars.items()}

    def set_start_values(self, values: dict) -> None:
        for name, x in values.items():
            self.slave.vars[self.vr[name]].setter(x)

    def initialize(self, start_time: float = 0.0) -> None:
        s = self.slave
        s.setup_experiment(start_time, None, None)
        s.enter_initialization_mode()
        s.exit_initialization_mode()

    def set(self, names, values) -> None:
        self.slave.set_real([self.vr[n] for n in names], list(np.asarray(values, float)))

    def get(self, names) -> np.ndarray:
        return np.array(self.slave.get_real([self.vr[n] for n in names]))

    def do_step(self, t: float, h: float) -> bool:
        return self.slave.do_step(t, h)

    def errors(self) -> list[str]:
        """The messages the unit logged with status error, in order."""
        from pythonfmu.enums import Fmi2Status

        return [m.msg for m in self.slave.log_queue if m.status == Fmi2Status.error]
