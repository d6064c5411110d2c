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


class SlaveUnit:
    """The adapter class of a built uvmms FMU, instantiated in this process as an
    orchestrator ``Unit`` (``orchestrator.unit``): the calls pythonfmu's binary makes for
    each FMI function, made directly (values as Python lists, as the binary passes them).
    Its description (variables, dependencies, capabilities) is the FMU's modelDescription,
    which the same class wrote, so the unit can stand in the FMU's place in a system."""

    def __init__(self, name: str, u: UnitSpec, fmu_path):
        from orchestrator.fmi2 import describe
        from orchestrator.fmu_files import model_description

        self.name, self.time = name, 0.0
        self.slave = slave_type(u)(instance_name=name)
        self.variables, self.dependencies, self.capabilities = describe(model_description(fmu_path))
        if self.capabilities.can_interpolate_inputs:
            raise ValueError(f"{name}: input derivatives are not forwarded in process")
        self._vr = {n: v.valueReference for n, v in self.variables.items()}
        kinds = {"Real": "real", "Integer": "integer", "Enumeration": "integer", "Boolean": "boolean",
                 "String": "string"}
        self._calls = {t: (getattr(self.slave, f"get_{k}"), getattr(self.slave, f"set_{k}")) for t, k in kinds.items()}

    def transfer(self, names):
        from orchestrator.unit import Transfer

        types = {self.variables[n].type for n in names}
        assert len(types) == 1, names
        t = Transfer(names, types.pop())
        t.vrs = [self._vr[n] for n in names]
        t.get_call, t.set_call = self._calls[t.type]
        return t

    def _failure(self, call):
        from orchestrator.unit import UnitFailure

        return UnitFailure(self.name, self.time, call, self.errors())

    def errors(self) -> list[str]:
        from pythonfmu.enums import Fmi2Status

        return [m.msg for m in self.slave.log_queue if m.status == Fmi2Status.error]

    def get(self, t):
        t.values[:] = t.get_call(t.vrs)
        if self.errors():
            raise self._failure(f"fmi2Get{t.type}")
        return t.values

    def set(self, t):
        t.set_call(t.vrs, t.values.tolist())

    def set_start_values(self, values: dict) -> None:
        from orchestrator.values import as_type

        for n, x in values.items():
            vtype = self.variables[n].type
            self._calls[vtype][1]([self._vr[n]], [as_type(vtype, x)])

    def setup(self, start_time, stop_time):
        self.time = start_time
        self.slave.setup_experiment(start_time, stop_time, None)

    def enter_init(self):
        self.slave.enter_initialization_mode()

    def exit_init(self):
        self.slave.exit_initialization_mode()
        if self.errors():
            raise self._failure("exitInitializationMode")

    def do_step(self, t, h):
        self.time = t
        if not self.slave.do_step(t, h):
            raise self._failure("doStep")

    def get_state(self):
        return self.slave._get_fmu_state()

    def set_state(self, state):
        if self.slave._set_fmu_state(state) is False:
            raise self._failure("setFMUstate")

    def free_state(self, state):
        pass

    def close(self):
        self.slave.terminate()


class SlaveFactory:
    """``Component(name, unit=SlaveFactory(spec, fmu_path))``: a SlaveUnit per instance,
    with the FMU's variables known before (the system's checks)."""

    def __init__(self, u: UnitSpec, fmu_path):
        from orchestrator.fmu_files import variables

        self.spec, self.fmu_path = u, fmu_path
        self.variables = variables(fmu_path)
        self.made: list[SlaveUnit] = []

    def __call__(self, name: str) -> SlaveUnit:
        unit = SlaveUnit(name, self.spec, self.fmu_path)
        self.made.append(unit)
        return unit
