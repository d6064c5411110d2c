"""The FMI 2.0 implementation of the ``Unit`` protocol (``orchestrator.unit``): one FMU
instance driven through fmpy, with bulk value transfers. Everything specific to FMI 2.0
(and to fmpy's FMI 2.0 binding) is in this module; the FMI 3.0 one sits beside it (``fmi3.py``).

fmpy's high-level getReal/setReal build ctypes arrays on every call (about 10-15 us);
here every transfer group (variables of one type: Real, Integer, Enumeration, Boolean
or String) gets preallocated value-reference and value arrays, so a transfer is one
ctypes call. The last log messages of the FMU are kept so that a failure can be
reported with the unit's own words (fmpy's logger callback receives the message the
FMU passes; printf-style arguments after it cannot be expanded by a Python host, so an
FMU that logs "x = %g", x shows the format text).
"""
from __future__ import annotations

import collections
import ctypes
import os
from pathlib import Path

import numpy as np
from fmpy.fmi1 import FMICallException, calloc, free
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)

from .fmu_files import CACHE_ROOT, model_description, unpack_once
from .unit import Capabilities, UnitFailure
from .unit import Transfer as _Transfer
from .unit import transfers as _transfers
from .values import C_SUFFIX, as_type, start_value_problem

_STATUS = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]
_DBL_P = ctypes.POINTER(ctypes.c_double)
_INT_P = ctypes.POINTER(ctypes.c_int)
_U32_P = ctypes.POINTER(ctypes.c_uint32)
LOG_LINES = 200  # log messages kept per unit (the last ones; a chatty FMU logs every step)


class Transfer(_Transfer):
    """A transfer (``orchestrator.unit.Transfer``) with the FMI value references of its
    variables and the ctypes pointers of one fmi2Get/Set call."""

    def __init__(self, names: list[str], vrs: np.ndarray, type: str = "Real"):
        self.names, self.type = list(names), type
        self.vrs = np.ascontiguousarray(vrs, dtype=np.uint32)
        n = len(self.vrs)
        self._vp = self.vrs.ctypes.data_as(_U32_P)
        self._after_get = None  # conversion after the C call (Boolean, String)
        self._before_set = None
        if self.type == "Real":
            self.values = np.zeros(n)
            self._dp = self.values.ctypes.data_as(_DBL_P)
        elif self.type == "String":
            self.values = np.full(n, "", dtype=object)
            self._dp = (ctypes.c_char_p * n)()
            self._after_get, self._before_set = self._decode, self._encode
        else:  # fmi2Integer and fmi2Boolean are C ints
            self.values = np.zeros(n, dtype=np.int32)
            self._dp = self.values.ctypes.data_as(_INT_P)
            if self.type == "Boolean":
                self._after_get = self._normalise
        self.n = n

    def _decode(self):
        self.values[:] = [b.decode("utf-8", errors="replace") if b is not None else "" for b in self._dp]

    def _encode(self):
        self._dp[:] = [str(x).encode("utf-8") for x in self.values]

    def _normalise(self):  # any non-zero fmi2Boolean is true
        np.not_equal(self.values, 0, out=self.values, casting="unsafe")


_EXTRACTED: dict[tuple, str] = {}


UNPACK_ROOT = Path(os.environ.get("UVMMS_FMU_UNPACK_DIR") or CACHE_ROOT / "fmu")


def _extract_once(path: str) -> str:
    """One unzip directory per FMU content, kept across processes (UNPACK_ROOT/<sha1>).

    Kept because numba caches the compiled kernels next to the sources it compiled: in a
    fresh directory every run of a process compiled them again (measured: 40 s before the
    first step of a scenario). Instances share a loaded library, which stays loaded until
    the process ends (close() frees the instance, not the library: the pythonfmu binary
    cannot be loaded twice in one process, and the dynamic loader keeps it anyway)."""
    st = os.stat(path)
    key = (os.path.realpath(path), st.st_size, st.st_mtime_ns)
    d = _EXTRACTED.get(key)
    if d is None or not os.path.isdir(d):
        d = _EXTRACTED[key] = str(unpack_once(path, UNPACK_ROOT))
    return d


def describe(md) -> tuple[dict, dict, Capabilities]:
    """(variables, dependencies, capabilities) of the ``Unit`` protocol from an FMI 2.0
    modelDescription (fmpy's): the variables are fmpy's ModelVariables (the attributes
    ``orchestrator.unit.Variable`` names); an output whose dependencies are not given (no
    attribute, or not listed in ModelStructure at all, as pythonfmu writes it) may depend
    on every input (None)."""
    variables = {v.name: v for v in md.modelVariables}
    declared = {out.variable.name: (None if out.dependencies is None else [d.name for d in out.dependencies])
                for out in md.outputs}
    dependencies = {v.name: declared.get(v.name) for v in md.modelVariables if v.causality == "output"}
    cs, de = md.coSimulation, md.defaultExperiment
    caps = Capabilities(can_get_set_state=bool(cs.canGetAndSetFMUstate),
                        can_interpolate_inputs=bool(cs.canInterpolateInputs),
                        can_handle_variable_step=bool(cs.canHandleVariableCommunicationStepSize),
                        default_step=float(de.stepSize) if de is not None and de.stepSize else None)
    return variables, dependencies, caps


class FmuInstance:
    """An FMI 2.0 co-simulation FMU as a ``Unit``; ``md`` is its fmpy ModelDescription."""

    def __init__(self, name: str, path: str, *, unzip_dir: str | None = None):
        self.name = name
        self.path = str(path)
        self.md = model_description(self.path)
        self.unzip_dir = unzip_dir or _extract_once(self.path)
        if self.md.coSimulation is None:
            raise ValueError(f"unit {name!r}: {self.path} is not a co-simulation FMU (model exchange only); "
                             "the orchestrator runs FMI 2.0 co-simulation FMUs")
        self.variables, self.dependencies, self.capabilities = describe(self.md)
        self.messages: collections.deque[str] = collections.deque(maxlen=LOG_LINES)
        self.time = 0.0

        def _log(env, instance, status, category, message):
            text = message.decode(errors="replace") if message else ""
            self.messages.append(f"[{_STATUS[status] if 0 <= status < 6 else status}] {text}")

        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(_log)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self._cb, self._logfn = cb, _log
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.unzip_dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self._call("instantiate", lambda: self.fmu.instantiate(callbacks=cb, loggingOn=True))
        self._comp = self.fmu.component
        self._do_step = self._c("fmi2DoStep")

    @property
    def can_get_set_state(self) -> bool:
        return self.capabilities.can_get_set_state

    # -- helpers ---------------------------------------------------------------------------
    def vr(self, name: str) -> int:
        try:
            return self.variables[name].valueReference
        except KeyError:
            raise KeyError(f"unit {self.name!r} has no variable {name!r}") from None

    def type_of(self, name: str) -> str:
        self.vr(name)
        return self.variables[name].type

    def transfer(self, names: list[str]) -> Transfer:
        """A transfer of variables that all have one type (see ``transfers`` for mixed)."""
        names = list(names)
        types = {self.type_of(n) for n in names}
        if len(types) > 1:
            raise ValueError(f"unit {self.name!r}: one transfer cannot mix types {sorted(types)} ({names})")
        vtype = types.pop() if types else "Real"
        if vtype not in C_SUFFIX:
            raise ValueError(f"unit {self.name!r}: variables of type {vtype} cannot be transferred ({names})")
        t = Transfer(names, np.array([self.vr(n) for n in names], dtype=np.uint32), vtype)
        suffix = C_SUFFIX[vtype]
        t._cget, t._cset = self._c(f"fmi2Get{suffix}"), self._c(f"fmi2Set{suffix}")
        t.get_call, t.set_call = f"fmi2Get{suffix}", f"fmi2Set{suffix}"
        return t

    def derivative_transfer(self, names: list[str]) -> Transfer:
        """First time derivatives of Real inputs, set with fmi2SetRealInputDerivatives (an
        FMU with canInterpolateInputs="true" extrapolates the inputs over the step)."""
        t = self.transfer(names)
        if t.type != "Real" or any(self.variables[n].causality != "input" for n in names):
            raise ValueError(f"unit {self.name!r}: input derivatives are for Real inputs ({names})")
        order = np.ones(t.n, dtype=np.int32)
        op, setd = order.ctypes.data_as(_INT_P), self._c("fmi2SetRealInputDerivatives")
        t._order = order  # kept alive with the transfer
        t._cset = lambda comp, vp, n, dp: setd(comp, vp, n, op, dp)
        t._cget, t.set_call = None, "fmi2SetRealInputDerivatives"
        return t

    def transfers(self, names: list[str]) -> list[Transfer]:
        """One transfer per variable type, in the order the types first occur in ``names``."""
        return _transfers(self, names)

    def _c(self, name: str):
        """The FMI function ``name`` of the loaded library as fmpy declared it (argument and
        return types), called directly: it returns the fmi2Status, which ``_check`` turns
        into fmpy's exception text (fmpy's own wrapper adds a Python call per transfer)."""
        return getattr(self.fmu.dll, name)

    def _check(self, status: int, what: str) -> None:
        if status > 1:  # above fmi2Warning, as fmpy raises
            raise UnitFailure(self.name, self.time, what, self.messages, reason=str(FMICallException(what, status)))

    def _call(self, what, fn):
        try:
            return fn()
        except Exception as exc:
            raise UnitFailure(self.name, self.time, what, self.messages, reason=str(exc)) from None

    # -- lifecycle -------------------------------------------------------------------------
    def set_start_values(self, values: dict) -> None:
        """Start values (parameters, inputs) of any type, checked against the variable's
        type first: a wrong one raises ValueError naming the unit and the variable."""
        groups: dict[str, dict] = {}
        for n, v in values.items():
            var = self.variables.get(n)
            if var is None:
                raise KeyError(f"unit {self.name!r} has no variable {n!r}")
            problem = start_value_problem(var.type, v)
            if problem:
                raise ValueError(f"unit {self.name!r}: start value of {n!r}: {problem}")
            groups.setdefault(C_SUFFIX[var.type], {})[var.valueReference] = as_type(var.type, v)
        for suffix, vals in groups.items():
            setter = getattr(self.fmu, f"set{suffix}")
            self._call(f"fmi2Set{suffix}", lambda: setter(list(vals), list(vals.values())))

    def setup(self, start_time: float, stop_time: float | None) -> None:
        self.time = start_time
        self._call("setupExperiment", lambda: self.fmu.setupExperiment(startTime=start_time, stopTime=stop_time))

    def reset(self) -> None:
        """fmi2Reset: back to the state after instantiation (an event re-initialises it)."""
        self._call("fmi2Reset", self.fmu.reset)

    def enter_init(self) -> None:
        self._call("enterInitializationMode", self.fmu.enterInitializationMode)

    def exit_init(self) -> None:
        self._call("exitInitializationMode", self.fmu.exitInitializationMode)
        self._check_errors("exitInitializationMode")

    def _check_errors(self, what):
        if any(m.startswith("[ERROR]") or m.startswith("[FATAL]") for m in self.messages):
            raise UnitFailure(self.name, self.time, what, self.messages)

    # -- data transfer -----------------------------------------------------------------------
    def get(self, t: Transfer) -> np.ndarray:
        status = t._cget(self._comp, t._vp, t.n, t._dp)
        if status > 1:
            self._check(status, t.get_call)
        if self.messages and self.messages[-1].startswith("[ERROR]"):
            raise UnitFailure(self.name, self.time, t.get_call, self.messages)
        if t._after_get is not None:
            t._after_get()
        return t.values

    def set(self, t: Transfer) -> None:
        if t._before_set is not None:
            t._before_set()
        status = t._cset(self._comp, t._vp, t.n, t._dp)
        if status > 1:
            self._check(status, t.set_call)

    def do_step(self, t: float, h: float) -> None:
        self.time = t
        status = self._do_step(self._comp, t, h, 1)  # noSetFMUStatePriorToCurrentPoint true, as fmpy's doStep
        if status > 1:
            raise UnitFailure(self.name, t, "doStep", self.messages, reason=str(FMICallException("fmi2DoStep", status)))

    def get_state(self):
        return self._call("getFMUstate", self.fmu.getFMUState)

    def set_state(self, state) -> None:
        self._call("setFMUstate", lambda: self.fmu.setFMUState(state))

    def free_state(self, state) -> None:
        self.fmu.freeFMUState(state)

    def close(self) -> None:
        fmu, self.fmu = self.fmu, None
        if fmu is not None:
            release(fmu, fmu.fmi2FreeInstance)

def release(fmu, free_instance) -> None:
    """Terminate an fmpy slave and free its instance with ``free_instance`` (fmi2 or fmi3
    FreeInstance), not fmpy's freeInstance(), which also unloads the library; a unit that
    fails to terminate is still freed."""
    try:
        fmu.terminate()
    except Exception:
        pass
    try:
        free_instance(fmu.component)
    except Exception:
        pass


Fmi2Unit = FmuInstance  # the name by version, beside a future fmi3.Fmi3Unit
