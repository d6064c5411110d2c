"""The pythonfmu3 0.3.4 binding of the unit adapters (``adapter.py``): the thin layer that
makes a ``UnitAdapter`` an FMI 3.0 co-simulation ``Fmi3Slave``, beside the FMI 2.0 one
(``slave.py``).

* Variables: the array layout of ``arrays.py`` (vectors and matrices as Float64 arrays,
  the rest scalars under their FMI 2.0 names), Integers as Int32, and the independent
  variable ``time``. Values move in bulk: a tuple of value references is turned once into
  the buffer indices of its elements, and the adapter's own bulk access does the rest.
* Errors: the adapter never raises into the binary (there an exception is fatal); a
  failed step returns status fmi3Error with the adapter's message logged at error level
  (FMI 2.0's binding returns fmi2Discard, all pythonfmu 0.7.0 can return).
* FMU state: the adapter's, serialised as ``fmu_state``'s plain arrays (never pickle,
  nor pythonfmu3's default JSON of every variable); a buffer this FMU did not write is
  refused with a logged error and no change.

The unit kinds (``fmus/vehicle/slave.py`` ...) are written against the FMI 2.0 binding's
base classes ``BulkSlave`` / ``PlantSlave``, which add nothing but the binding to the
adapter; ``fmi3_class`` makes a kind's FMI 3.0 class by putting this module's bases in
their place (each class between the kind and the binding copied with its own methods:
the kinds use no ``super()`` and nothing of pythonfmu).

pythonfmu and pythonfmu3 FMUs share one process (measured: fmpy runs a 2.0 and a 3.0 FMU
in either order in one process); what they must not share is a slave module name (the
binaries import the module by name, so the second FMU would get the first one's class:
fmi3GetFloat64 then fails with "object has no attribute 'get_float64'"). The build's
module names carry the FMI version in their hash (``fmus/build.py``).
"""
from __future__ import annotations

import sys

import numpy as np
from pythonfmu3 import Fmi3Slave
from pythonfmu3.enums import Fmi3Causality, Fmi3Status, Fmi3Variability
from pythonfmu3.fmi3slave import Fmi3StepResult
from pythonfmu3.variables import Dimension, Float64, Int32

from . import fmu_state
from .adapter import PlantAdapter, UnitAdapter
from .arrays import arrays
from .params import with_start_values
from .slave import BulkSlave, PlantSlave


class RejectedState:
    """What _fmu_state_from_bytes returns for a buffer it refuses (an exception there is
    fmi3Fatal): fmi3SetFMUState of this object logs the reason as an error, changes nothing."""

    def __init__(self, reason: str):
        self.rejected = reason

_CAUSALITY = {"parameter": Fmi3Causality.parameter, "input": Fmi3Causality.input,
              "output": Fmi3Causality.output}
_STEP_OK = Fmi3StepResult(status=Fmi3Status.ok)
_STEP_ERROR = Fmi3StepResult(status=Fmi3Status.error)


class BulkSlave3(UnitAdapter, Fmi3Slave):
    author = "uvmms"
    license = "MIT"
    version = "0.1.0"

    def __init__(self, **kwargs):
        Fmi3Slave.__init__(self, **kwargs)
        self.author, self.license, self.version = type(self).author, type(self).license, type(self).version
        doc = self.__class__.__doc__
        self.description = " ".join(doc.strip().split("\n\n")[0].split()) if doc else None
        self._init_adapter(self.instance_name, with_start_values(self.table(self.DEFAULTS), kwargs.get("resources")))
        self.time = 0.0
        self.register_variable(Float64("time", causality=Fmi3Causality.independent,
                                       variability=Fmi3Variability.continuous, description="simulation time [s]",
                                       getter=lambda: self._time), nested=False)
        self._index_of_vr: dict[int, np.ndarray] = {}  # value reference -> buffer indices of its elements
        for a in arrays(self.tab):
            kw = dict(causality=_CAUSALITY[a.causality], description=a.description, unit=a.unit)
            if a.causality == "parameter":
                kw["variability"] = Fmi3Variability.fixed
            sl = a.index
            if a.dims:
                sv = Float64(a.name, dimensions=[Dimension(start=str(n)) for n in a.dims],
                             getter=(lambda s=sl: self.r[s].tolist()), setter=(lambda x, s=sl: self._set_range(s, x)),
                             **kw)
            else:
                sv = Float64(a.name, getter=(lambda i=sl.start: float(self.r[i])),
                             setter=(lambda x, i=sl.start: self.set_one(i, x)), **kw)
            self.register_variable(sv, nested=False)
            self._index_of_vr[sv.value_reference] = np.arange(sl.start, sl.stop, dtype=np.intp)
        for v in self.tab.vars:
            if v.type != "Real":
                sv = Int32(v.name, causality=_CAUSALITY[v.causality], description=f"{v.description} [{v.unit}]",
                           variability=Fmi3Variability.fixed if v.causality == "parameter" else None,
                           getter=(lambda n=v.name: self.ints[n]), setter=(lambda x, n=v.name: self.set_int(n, x)))
                self.register_variable(sv, nested=False)
        # the adapter's bulk access is by "value reference": here the buffer index itself
        self._map_value_references({i: i for i in range(self.r.size)})
        self._elements: dict[tuple, tuple] = {}

    def _set_range(self, sl: slice, x) -> None:
        self.set_reals(tuple(range(sl.start, sl.stop)), x)

    def _log_error(self, msg: str) -> None:
        self.log(msg, Fmi3Status.error)

    def _buffer_indices(self, vrs) -> tuple:
        key = tuple(vrs)
        idx = self._elements.get(key)
        if idx is None:
            parts = [self._index_of_vr.get(vr) for vr in key]
            if any(p is None for p in parts):
                raise TypeError(f"{self.instance_name}: value reference is not a Float64 in {key}")
            idx = self._elements[key] = tuple(np.concatenate(parts).tolist()) if parts else ()
        return idx

    # -- FMI calls the binary makes ------------------------------------------------------
    def get_float64(self, vrs):
        if len(vrs) == 1 and vrs[0] == 0:
            return [self._time]
        return self.get_reals(self._buffer_indices(vrs))

    def set_float64(self, vrs, values):
        self.set_reals(self._buffer_indices(vrs), values)

    def setup_experiment(self, start_time):
        self.setup(start_time)

    def enter_initialization_mode(self):
        self.enter_init()

    def exit_initialization_mode(self):
        self.exit_init()

    def do_step(self, current_time, step_size):
        return _STEP_OK if self.step_to(current_time, step_size) else _STEP_ERROR

    # -- FMU state: none of these may raise (fmi3Fatal) ----------------------------------
    _state_layout = BulkSlave.__dict__["_state_layout"]

    def _get_fmu_state(self):
        state = self.get_state()
        state["fp"] = self._state_layout()[0]
        return state

    def _set_fmu_state(self, state):
        if isinstance(state, RejectedState):
            self.log(f"{self.instance_name}: fmi3SetFMUState: {state.rejected}", Fmi3Status.error)
            return False
        if not isinstance(state, dict) or state.get("fp") != self._state_layout()[0]:
            self.log(f"{self.instance_name} at t = {self._time:.6g} s: fmi3SetFMUState: the state was not taken "
                     "from this FMU (another FMU's?); nothing changed", Fmi3Status.error)
            return False
        return self.set_state(state)

    @staticmethod
    def _fmu_state_to_bytes(state) -> bytes:
        return fmu_state.encode(state["fp"], state["time"], state["r"], state["ints"], state["extra"])

    @classmethod
    def _fmu_state_from_bytes(cls, data: bytes):
        try:
            fp, n_real, n_int = cls._state_layout()
            state = fmu_state.decode(data, fp, n_real, n_int)
            state["fp"] = fp
            return state
        except fmu_state.StateRejected as exc:
            why = f"fmi3DeserializeFMUState: {exc}"
        except Exception as exc:  # never raise through the C layer
            why = f"fmi3DeserializeFMUState: {exc!r}"
        return RejectedState(why)


class PlantSlave3(PlantAdapter, BulkSlave3):
    """The pythonfmu3 binding of a ``PlantAdapter`` (the vehicle, arm, link and payload units)."""


_REBASE = {PlantSlave: PlantSlave3, BulkSlave: BulkSlave3}
_MADE: dict = {}


def fmi3_class(cls):
    """The FMI 3.0 class of unit kind ``cls`` (a subclass of the FMI 2.0 binding's
    ``BulkSlave`` or ``PlantSlave``): the same class with this module's binding in place
    of the FMI 2.0 one (made once per class and process)."""
    if cls in _REBASE:
        return _REBASE[cls]
    made = _MADE.get(cls)
    if made is None:
        if len(cls.__bases__) != 1:
            raise TypeError(f"{cls.__qualname__}: an FMI 3.0 class needs a single base class")
        base = fmi3_class(cls.__bases__[0])
        body = {k: v for k, v in cls.__dict__.items() if k not in ("__dict__", "__weakref__", "_STATE_LAYOUT")}
        made = _MADE[cls] = type(cls.__name__, (base,), body)
        made.__module__ = cls.__module__
        made.__qualname__ = cls.__qualname__ + "3"
        mod = sys.modules.get(cls.__module__)
        if mod is not None:  # importable by name too (the generated module subclasses it)
            setattr(mod, made.__qualname__, made)
    return made
