"""In-process Python units: a ``Unit`` (``orchestrator.unit``) written as a Python class,
run in the master's process without building an FMU.

A subclass of ``PythonUnit`` declares its variables (``VARIABLES``, a list of
``Variable``) and the inputs each output depends on directly (``DEPENDENCIES``; an output
not listed depends on none), and implements

* ``calculate(self)``: the outputs from the current inputs, parameters and state (called
  before outputs are read whenever an input was set or a step was taken since the last
  call, so an output is current whenever it is read);
* ``do_step(self, t, h)``: advance the state from t to t + h with the inputs held.

Values are ``self["name"]`` (``self.values``: name -> value), starting at each
variable's ``start``. The unit's state is ``self.values`` and ``self.state`` (any object
the subclass keeps there), deep-copied by ``get_state``. ``initialize(self)`` runs as initialization mode is
left. A component uses the class as its unit: ``Component("gain", unit=Gain)``.
"""
from __future__ import annotations

import copy

import numpy as np

from .unit import CAUSALITIES, Capabilities, Transfer, UnitFailure, Variable
from .values import TYPES, start_value_problem


class PythonUnit:
    VARIABLES: list[Variable] = []
    DEPENDENCIES: dict[str, list[str]] = {}
    capabilities = Capabilities(can_get_set_state=True)

    def __init_subclass__(cls, **kw):
        super().__init_subclass__(**kw)
        for v in cls.VARIABLES:
            if v.type not in TYPES or v.causality not in CAUSALITIES:
                raise TypeError(f"{cls.__name__}.VARIABLES: {v.name!r} has type {v.type!r} and causality "
                                f"{v.causality!r}; expected a type of {', '.join(TYPES)} and a causality of "
                                f"{', '.join(CAUSALITIES)}")
        cls.variables = {v.name: v for v in cls.VARIABLES}
        outputs = [v.name for v in cls.VARIABLES if v.causality == "output"]
        bad = [f"{o} -> {i}" for o, ins in cls.DEPENDENCIES.items() for i in ins
               if o not in outputs or cls.variables.get(i) is None or cls.variables[i].causality != "input"]
        if bad:
            raise TypeError(f"{cls.__name__}.DEPENDENCIES: {', '.join(bad)}: expected an output and its inputs")
        cls.dependencies = {o: list(cls.DEPENDENCIES.get(o, [])) for o in outputs}
        if "do_step" in cls.__dict__:  # failures named with the unit and time; outputs stale after a step
            cls.do_step = _wrap_do_step(cls.__dict__["do_step"])

    def __init__(self, name: str):
        self.name, self.time = name, 0.0
        self.values = {v.name: (v.start if v.start is not None else _ZERO[v.type]) for v in self.VARIABLES}
        self.state = None
        self._stale = True

    def __getitem__(self, name: str):
        return self.values[name]

    def __setitem__(self, name: str, value) -> None:
        self.values[name] = value

    # -- for subclasses --------------------------------------------------------------------
    def calculate(self) -> None:
        pass

    def initialize(self) -> None:
        pass

    def do_step(self, t: float, h: float) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    # -- the Unit protocol -------------------------------------------------------------------
    def transfer(self, names) -> Transfer:
        names = list(names)
        for n in names:
            if n not in self.variables:
                raise KeyError(f"unit {self.name!r} has no variable {n!r}")
        types = {self.variables[n].type for n in names}
        if len(types) > 1:
            raise ValueError(f"unit {self.name!r}: one transfer cannot mix types {sorted(types)} ({names})")
        return Transfer(names, types.pop() if types else "Real")

    def get(self, t: Transfer) -> np.ndarray:
        if self._stale:
            self._call("calculate", self.calculate)
            self._stale = False
        v = self.values
        t.values[:] = [v[n] for n in t.names]
        return t.values

    def set(self, t: Transfer) -> None:
        self.values.update(zip(t.names, t.values.tolist()))
        self._stale = True

    def set_start_values(self, values: dict) -> None:
        for n, x in values.items():
            var = self.variables.get(n)
            if var is None:
                raise KeyError(f"unit {self.name!r} has no variable {n!r}")
            problem = start_value_problem(var.type, x)
            if problem:
                raise ValueError(f"unit {self.name!r}: start value of {n!r}: {problem}")
            self.values[n] = x
        self._stale = True

    def setup(self, start_time: float, stop_time: float | None) -> None:
        self.time = start_time

    def reset(self) -> None:
        """As after construction (an event re-initialises the unit: ``orchestrator.events``)."""
        PythonUnit.__init__(self, self.name)

    def enter_init(self) -> None:
        pass

    def exit_init(self) -> None:
        self._call("exitInitializationMode", self.initialize)
        self._stale = True

    def _call(self, what, fn, *args):
        try:
            return fn(*args)
        except UnitFailure:
            raise
        except Exception as exc:
            raise UnitFailure(self.name, self.time, what, [], reason=f"{type(exc).__name__}: {exc}") from None

    def get_state(self):
        return copy.deepcopy((self.values, self.state))

    def set_state(self, state) -> None:
        v, s = copy.deepcopy(state)
        self.values, self.state, self._stale = v, s, True

    def free_state(self, state) -> None:
        pass

    def close(self) -> None:
        pass


_ZERO = {"Real": 0.0, "Integer": 0, "Enumeration": 0, "Boolean": False, "String": ""}


def _wrap_do_step(fn):
    """A subclass's do_step with its failures raised as UnitFailure (unit, time) and the
    outputs marked to be calculated again."""
    def do_step(self, t, h):
        self.time = t
        try:
            fn(self, t, h)
        except UnitFailure:
            raise
        except Exception as exc:
            raise UnitFailure(self.name, t, "doStep", [], reason=f"{type(exc).__name__}: {exc}") from None
        self._stale = True
    do_step.__wrapped__ = fn
    do_step.__doc__ = fn.__doc__
    return do_step
