"""The pythonfmu 0.7.0 binding of the unit adapters (``adapter.py``): the thin layer that
makes a ``UnitAdapter`` an ``Fmi2Slave``.

It registers the adapter's variable table as pythonfmu variables (Reals and Integers with
their causality, variability and description), forwards each FMI call the binary makes
to the adapter (get_real/set_real in bulk, do_step, the initialization mode, the FMU
state), turns the adapter's errors into log messages with status error, and holds the
two workarounds the pythonfmu 0.7.0 binary needs:

* the reference-count guard (``_balance_module_dict_ref``);
* a refused FMU state raises, and only there: serialised state is plain arrays with a
  header and checks (fmu_state.py), never pickle; a buffer this FMU did not write, or a
  state another FMU gave, is refused with the reason (logged, then raised); our edit of
  the binary (fmus/export_binary.py) keeps the instance alive through the exception and
  returns fmi2Error from fmi2DeSerializeFMUstate and fmi2SetFMUstate. Everywhere else
  nothing raises into the binary (doStep reports through its status).

Everything else (the buffer, the lazy evaluation's state machine, the lifecycle, the
grid, the error reports) is the adapter's and knows nothing of pythonfmu.
"""
from __future__ import annotations

import sys

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.enums import Fmi2Status

from . import fmu_state
from .params import with_start_values
from .adapter import Freshness, PlantAdapter, UnitAdapter, UnitError  # noqa: F401  (re-exported)

_MODULE_DICT_REFS: list = []


def _balance_module_dict_ref(cls) -> None:
    """Compensate a reference-count bug of the pythonfmu 0.7.0 binary.

    On every instantiation its findClass() takes the slave module's namespace with
    PyModule_GetDict (a borrowed reference) and later Py_DECREFs it. Each instantiation
    thus takes one reference it never owned; once the count reaches zero the module's
    namespace is freed while still in use: a crash on a later instantiation, or heap
    corruption found at exit ("corrupted double-linked list"). One extra reference per
    instantiation, held for the life of the process, restores the balance (the generated
    module also holds one of its own, so the count never reaches zero in between)."""
    mod = sys.modules.get(cls.__module__)
    if mod is not None:
        _MODULE_DICT_REFS.append(mod.__dict__)


_CAUSALITY = {"parameter": Fmi2Causality.parameter, "input": Fmi2Causality.input, "output": Fmi2Causality.output}


class BulkSlave(UnitAdapter, Fmi2Slave):
    author = "uvmms"
    license = "MIT"
    version = "0.1.0"

    def __init__(self, **kwargs):
        Fmi2Slave.__init__(self, **kwargs)
        _balance_module_dict_ref(type(self))
        doc = self.__class__.__doc__
        self.description = " ".join(doc.strip().split("\n\n")[0].split()) if doc else None  # first paragraph
        # (an FMU's per-system copy carries its own start values in its resources)
        self._init_adapter(self.instance_name, with_start_values(self.table(self.DEFAULTS), kwargs.get("resources")))
        vr_to_real = {}
        ri = 0
        for v in self.tab.vars:
            var_kw = dict(causality=_CAUSALITY[v.causality], description=f"{v.description} [{v.unit}]")
            if v.causality == "parameter":
                var_kw["variability"] = Fmi2Variability.fixed
            if v.type == "Real":
                sv = Real(v.name, getter=(lambda i=ri: float(self.r[i])),
                          setter=(lambda x, i=ri: self.set_one(i, x)), **var_kw)
                self.register_variable(sv, nested=False)
                vr_to_real[sv.value_reference] = ri
                ri += 1
            else:
                sv = Integer(v.name, getter=(lambda n=v.name: self.ints[n]),
                             setter=(lambda x, n=v.name: self.set_int(n, x)), **var_kw)
                self.register_variable(sv, nested=False)
        self._map_value_references(vr_to_real)

    def _log_error(self, msg: str) -> None:
        self.log(msg, Fmi2Status.error)

    # -- FMI calls the binary makes ------------------------------------------------------
    # The three per-step calls are the adapter's own methods under pythonfmu's names (a
    # forwarding method would be one more Python call per unit and exchange: 5 % of the
    # trivial-FMU floor)
    set_real = UnitAdapter.set_reals
    get_real = UnitAdapter.get_reals
    do_step = UnitAdapter.step_to

    def setup_experiment(self, start_time, stop_time=None, tolerance=None):
        self.setup(start_time)

    def enter_initialization_mode(self):
        self.enter_init()

    def exit_initialization_mode(self):
        self.exit_init()

    # -- FMU state: none of these may raise (fmi2Fatal) ----------------------------------
    @classmethod
    def _state_layout(cls) -> tuple[bytes, int, int]:
        """(fingerprint, number of Reals, number of Integers) of this FMU's state."""
        lay = cls.__dict__.get("_STATE_LAYOUT")
        if lay is None:
            tab = cls.table(cls.DEFAULTS)
            names = [v.name for v in tab.vars]
            lay = (fmu_state.fingerprint(cls.__module__, cls.__name__, names), len(tab.reals()),
                   len(names) - len(tab.reals()))
            cls._STATE_LAYOUT = lay
        return lay

    def _get_fmu_state(self):
        state = self.get_state()
        state["fp"] = self._STATE_LAYOUT[0] if "_STATE_LAYOUT" in type(self).__dict__ else self._state_layout()[0]
        return state

    def _set_fmu_state(self, state):
        # a refusal raises: our edit of pythonfmu's binary (fmus/export_binary.py) keeps the
        # instance alive through the exception and makes fmi2SetFMUstate return fmi2Error;
        # the reason is logged first, as an [ERROR] line of its own
        if not isinstance(state, dict) or state.get("fp") != self._state_layout()[0]:
            why = (f"{self.instance_name} at t = {self._time:.6g} s: fmi2SetFMUstate: the state was not taken "
                   "from this FMU (another FMU's?); nothing changed")
            self.log(why, Fmi2Status.error)
            raise ValueError(why)
        return self.set_state(state)

    @staticmethod
    def _fmu_state_to_bytes(state) -> bytes:
        return fmu_state.encode(state["fp"], state["time"], state["r"], state["ints"], state["extra"])

    @classmethod
    def _fmu_state_from_bytes(cls, data: bytes):
        # a refused buffer raises: fmi2DeSerializeFMUstate returns fmi2Error with the reason
        # (the binary's edit, as in _set_fmu_state); nothing in the buffer is executed
        fp, n_real, n_int = cls._state_layout()
        try:
            state = fmu_state.decode(data, fp, n_real, n_int)
        except fmu_state.StateRejected as exc:
            raise ValueError(f"{cls.__name__}: fmi2DeSerializeFMUstate: {exc}") from None
        except Exception as exc:  # noqa: BLE001 - any other fault of a buffer is a refusal too
            raise ValueError(f"{cls.__name__}: fmi2DeSerializeFMUstate: {exc!r}") from None
        state["fp"] = fp
        return state


class PlantSlave(PlantAdapter, BulkSlave):
    """The pythonfmu binding of a ``PlantAdapter`` (the vehicle, arm, link and payload units)."""
