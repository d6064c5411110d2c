"""The FMI 3.0 implementation of the ``Unit`` protocol (``orchestrator.unit``): one FMI 3.0
co-simulation FMU instance driven through fmpy, beside ``fmi2.py``.

The master works with scalars; FMI 3.0 has arrays. Every element of an array variable
is one ``Variable`` of the unit, named as FMI 3.0's structured naming writes it
(``y[2]``, ``A[1,3]``; 1-based, row-major). An FMU that annotates its arrays with their
elements' FMI 2.0 names (``<Annotation type="org.uvmms"><Arrays>``, written by uvmms's
FMI 3.0 build) names its elements by those instead: such a unit is described to the
master exactly as the FMI 2.0 build of the same unit (same names, types, units and
dependencies), so a system mixes 2.0 and 3.0 units freely.

Types as the master knows them: Float64 and Float32 are Real, Int32 (and smaller, and
UInt* up to 32 bits) Integer, Boolean Boolean, String String. A transfer reads or
writes whole variables in one fmi3Get/Set call (FMI 3.0 moves arrays whole): a get takes
the arrays it touches and picks its elements; a set of part of an array first reads the
array's current values (FMI 3.0 allows reading inputs and parameters).

Array sizes given by a structural parameter (``<Dimension valueReference>``) are the
parameter's start value (a unit's structure is fixed once the master plans).
"""
from __future__ import annotations

import collections
import ctypes

import numpy as np
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave

from .fmi2 import LOG_LINES, _extract_once, release
from .fmi3_description import _MASTER_TYPE, ANNOTATION, _Element, describe3  # noqa: F401
from .fmu_files import model_description
from .unit import Capabilities, UnitFailure, Variable
from .unit import Transfer as _Transfer
from .unit import transfers as _transfers

_STATUS = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL"]
_C_TYPE = {"Float64": ctypes.c_double, "Float32": ctypes.c_float, "Int32": ctypes.c_int32,
           "Int16": ctypes.c_int16, "Int8": ctypes.c_int8, "UInt16": ctypes.c_uint16, "UInt8": ctypes.c_uint8,
           "Boolean": ctypes.c_bool, "Enumeration": ctypes.c_int64}
_FN = {"Enumeration": "Int64"}
class Transfer3(_Transfer):
    """A transfer of one master type: the FMI 3.0 variables it touches (one fmi3Get/Set
    call), the buffer of their values and where each element of the transfer sits in it."""

    def __init__(self, names, type, fmi_type, vars_, sizes, pick):
        self.names, self.type, self.n = list(names), type, len(names)
        self.fmi_type = fmi_type
        self.vrs = (ctypes.c_uint32 * len(vars_))(*[v.valueReference for v in vars_])
        self.nvr = len(vars_)
        self.total = int(sum(sizes))
        self.buf = (_C_TYPE[fmi_type] * self.total)() if fmi_type != "String" else (ctypes.c_char_p * self.total)()
        self.np_buf = (np.ctypeslib.as_array(self.buf) if fmi_type not in ("String", "Boolean") else None)
        self.pick = np.asarray(pick, dtype=np.intp)
        self.whole = bool(np.array_equal(np.sort(self.pick), np.arange(self.total)))
        self.values = np.zeros(self.n) if type == "Real" else (
            np.full(self.n, "", dtype=object) if type == "String" else np.zeros(self.n, dtype=np.int32))


class Fmu3Instance:
    """An FMI 3.0 co-simulation FMU as a ``Unit``; ``md`` is its fmpy ModelDescription."""

    def __init__(self, name: str, path: str, *, unzip_dir: str | None = None):
        self.name = name
        self.path = str(path)
        self.md = md = model_description(self.path)
        if md.coSimulation is None:
            raise ValueError(f"unit {name!r}: {self.path} is not a co-simulation FMU; the orchestrator runs FMI 3.0 "
                             "co-simulation FMUs")
        self.unzip_dir = unzip_dir or _extract_once(self.path)
        self.variables, self._elements, self.dependencies, self.capabilities = describe3(md, self.path)
        self.messages: collections.deque[str] = collections.deque(maxlen=LOG_LINES)
        self.time = 0.0
        self._stop = None

        def _log(env, status, category, message):
            text = message.decode(errors="replace") if message else ""
            self.messages.append(f"[{_STATUS[status] if 0 <= status < 5 else status}] {text}")

        self._logfn = _log
        self.fmu = FMU3Slave(guid=md.guid, unzipDirectory=self.unzip_dir,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self._call("fmi3InstantiateCoSimulation", lambda: self.fmu.instantiate(loggingOn=True, logMessage=_log))
        self._comp = self.fmu.component
        self._do_step = self.fmu.dll.fmi3DoStep
        self._flags = [ctypes.c_bool(), ctypes.c_bool(), ctypes.c_bool()]
        self._last = ctypes.c_double()
        self._refs = [ctypes.byref(f) for f in self._flags] + [ctypes.byref(self._last)]

    @property
    def can_get_set_state(self) -> bool:
        return self.capabilities.can_get_set_state

    # -- helpers ---------------------------------------------------------------------------
    def _element(self, name):
        try:
            return self._elements[name]
        except KeyError:
            raise KeyError(f"unit {self.name!r} has no variable {name!r}") from None

    def type_of(self, name: str) -> str:
        self._element(name)
        return self.variables[name].type

    def transfer(self, names) -> Transfer3:
        names = list(names)
        els = [self._element(n) for n in names]
        ftypes = {e.var.type for e in els}
        if len(ftypes) > 1:
            raise ValueError(f"unit {self.name!r}: one transfer cannot mix types {sorted(ftypes)} ({names})")
        ftype = ftypes.pop() if ftypes else "Float64"
        if ftype not in _C_TYPE and ftype != "String":
            raise ValueError(f"unit {self.name!r}: variables of type {ftype} cannot be transferred ({names})")
        vars_, sizes, first = [], [], {}
        for e in els:
            if e.var.valueReference not in first:
                first[e.var.valueReference] = sum(sizes)
                vars_.append(e.var)
                sizes.append(e.size)
        pick = [first[e.var.valueReference] + e.offset for e in els]
        t = Transfer3(names, _MASTER_TYPE.get(ftype, "Integer"), ftype, vars_, sizes, pick)
        fn = _FN.get(ftype, ftype)
        t._cget, t._cset = getattr(self.fmu.dll, f"fmi3Get{fn}"), getattr(self.fmu.dll, f"fmi3Set{fn}")
        t.get_call, t.set_call = f"fmi3Get{fn}", f"fmi3Set{fn}"
        return t

    def transfers(self, names):
        return _transfers(self, names)

    def _check(self, status: int, what: str) -> None:
        if status > 1:
            raise UnitFailure(self.name, self.time, what, self.messages, reason=str(FMICallException(what, status)))

    def _call(self, what, fn):
        try:
            return fn()
        except Exception as exc:
            raise UnitFailure(self.name, self.time, what, self.messages, reason=str(exc)) from None

    def _read(self, t: Transfer3) -> None:
        status = t._cget(self._comp, t.vrs, t.nvr, t.buf, t.total)
        if status > 1:
            self._check(status, t.get_call)
        if self.messages and self.messages[-1].startswith("[ERROR]"):
            raise UnitFailure(self.name, self.time, t.get_call, self.messages)

    # -- data transfer -----------------------------------------------------------------------
    def get(self, t: Transfer3) -> np.ndarray:
        self._read(t)
        if t.np_buf is not None:
            t.values[:] = t.np_buf[t.pick]
        elif t.fmi_type == "Boolean":
            t.values[:] = [int(t.buf[i]) for i in t.pick]
        else:
            t.values[:] = [(t.buf[i] or b"").decode("utf-8", errors="replace") for i in t.pick]
        return t.values

    def set(self, t: Transfer3) -> None:
        if not t.whole:
            self._read(t)  # the elements this transfer does not set keep their values
        if t.np_buf is not None:
            t.np_buf[t.pick] = t.values
        elif t.fmi_type == "Boolean":
            for i, x in zip(t.pick, t.values):
                t.buf[i] = bool(x)
        else:
            for i, x in zip(t.pick, t.values):
                t.buf[i] = str(x).encode("utf-8")
        status = t._cset(self._comp, t.vrs, t.nvr, t.buf, t.total)
        if status > 1:
            self._check(status, t.set_call)

    # -- lifecycle -------------------------------------------------------------------------
    def set_start_values(self, values: dict) -> None:
        from .values import start_value_problem

        for n, v in values.items():
            var = self.variables.get(n)
            if var is None:
                raise KeyError(f"unit {self.name!r} has no variable {n!r}")
            problem = start_value_problem(var.type, v)
            if problem:
                raise ValueError(f"unit {self.name!r}: start value of {n!r}: {problem}")
        by_type: dict[str, list] = {}
        for n in values:
            by_type.setdefault(self._elements[n].var.type, []).append(n)
        for names in by_type.values():
            t = self.transfer(names)
            t.values[:] = [values[n] for n in names]
            self.set(t)

    def setup(self, start_time: float, stop_time: float | None) -> None:
        self.time, self._stop = start_time, stop_time

    def reset(self) -> None:
        """fmi3Reset: back to the state after instantiation (an event re-initialises it)."""
        self._call("fmi3Reset", self.fmu.reset)

    def enter_init(self) -> None:
        self._call("fmi3EnterInitializationMode",
                   lambda: self.fmu.enterInitializationMode(startTime=self.time, stopTime=self._stop))

    def exit_init(self) -> None:
        self._call("fmi3ExitInitializationMode", self.fmu.exitInitializationMode)
        if any(m.startswith("[ERROR]") or m.startswith("[FATAL]") for m in self.messages):
            raise UnitFailure(self.name, self.time, "fmi3ExitInitializationMode", self.messages)

    def do_step(self, t: float, h: float) -> None:
        self.time = t
        r = self._refs
        status = self._do_step(self._comp, t, h, True, r[0], r[1], r[2], r[3])
        if status > 1:
            raise UnitFailure(self.name, t, "fmi3DoStep", self.messages, reason=str(FMICallException("fmi3DoStep", status)))
        if self._flags[1].value:
            raise UnitFailure(self.name, t, "fmi3DoStep", self.messages, reason="the FMU asked to terminate the simulation")

    def get_state(self):
        return self._call("fmi3GetFMUState", self.fmu.getFMUState)

    def set_state(self, state) -> None:
        self._call("fmi3SetFMUState", lambda: self.fmu.setFMUState(state))
        if self.messages and self.messages[-1].startswith("[ERROR]"):
            raise UnitFailure(self.name, self.time, "fmi3SetFMUState", self.messages)

    def free_state(self, state) -> None:
        self.fmu.freeFMUState(state)

    def close(self) -> None:
        fmu, self.fmu = self.fmu, None
        if fmu is not None:
            release(fmu, fmu.fmi3FreeInstance)


Fmi3Unit = Fmu3Instance
__all__ = ["Fmu3Instance", "Fmi3Unit", "describe3"]
