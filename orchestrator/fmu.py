"""One FMU instance driven through fmpy, with bulk value transfers.

fmpy's high-level getReal/setReal build ctypes arrays on every call (about 10-15 us);
here every transfer group gets preallocated value-reference and value arrays, so a
transfer is one ctypes call. Log messages of the FMU are collected so that a failure
can be reported with the unit's own words.
"""
from __future__ import annotations

import _ctypes
import atexit
import ctypes
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from fmpy.fmi1 import calloc, free
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)

from .fmu_files import CACHE_ROOT, model_description, unpack_once

_STATUS = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]
_DBL_P = ctypes.POINTER(ctypes.c_double)
_U32_P = ctypes.POINTER(ctypes.c_uint32)


class UnitFailure(RuntimeError):
    """An FMU call failed; carries the unit name, the time and the unit's log."""

    def __init__(self, unit: str, time: float, call: str, messages: list[str]):
        self.unit, self.time, self.call, self.messages = unit, time, call, messages
        detail = "; ".join(messages[-3:]) if messages else "no message from the unit"
        super().__init__(f"unit {unit!r} failed in {call} at t = {time:.6g} s: {detail}")


@dataclass
class Transfer:
    """A fixed set of Real variables moved in one call."""

    names: list[str]
    vrs: np.ndarray
    values: np.ndarray = field(init=False)

    def __post_init__(self):
        self.vrs = np.ascontiguousarray(self.vrs, dtype=np.uint32)
        self.values = np.zeros(len(self.vrs))
        self._vp = self.vrs.ctypes.data_as(_U32_P)
        self._dp = self.values.ctypes.data_as(_DBL_P)


_EXTRACTED: dict[tuple, str] = {}


_LIBRARIES: set[str] = set()  # paths of the FMU shared libraries this process loaded


def _unload_fully(path: str) -> None:
    """dlclose a library until the dynamic loader no longer has it (every FMU2Slave
    dlopens it once more)."""
    for _ in range(10000):
        try:
            lib = ctypes.CDLL(path, mode=os.RTLD_NOLOAD | os.RTLD_LAZY)
        except OSError:
            return  # not loaded any more
        _ctypes.dlclose(lib._handle)  # the reference this NOLOAD open took
        _ctypes.dlclose(lib._handle)  # one of the outstanding ones


def _cleanup_extracted():
    # Unload the FMU libraries while Python is still alive. Left loaded until the process
    # exits, the pythonfmu binary's static destructors run after the interpreter is
    # finalised and corrupt the heap ("corrupted double-linked list", about every second
    # run of a long co-simulation).
    import gc

    gc.collect()
    for path in sorted(_LIBRARIES):
        try:
            _unload_fully(path)
        except Exception:
            pass
    _LIBRARIES.clear()


_REGISTERED = []
_ELSEWHERE = []  # another FMI host in this process (libcosim) loaded pythonfmu FMUs


def note_loaded_elsewhere() -> None:
    """Another FMI host of this process (libcosim) loads pythonfmu FMUs: the process must
    end through exit_process as well."""
    _ELSEWHERE.append(True)


def fmus_were_loaded() -> bool:
    return bool(_LIBRARIES) or bool(_REGISTERED) or bool(_ELSEWHERE)


def exit_process(code: int) -> None:
    """End a process that ran pythonfmu FMUs without interpreter finalisation.

    Measured here: after long runs of the 11-unit scenario systems, about one process in
    four aborted *after* all work was done, in the interpreter's final clean-up
    ("corrupted double-linked list"), with the pythonfmu 0.7.0 binaries' known reference
    counting faults as the likely cause (fmus/common/slave.py compensates the one we
    found). Results are complete and flushed by then; this unloads the FMU libraries,
    flushes the standard streams and leaves with ``code`` before that clean-up runs."""
    import sys

    try:
        _cleanup_extracted()
    finally:
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except Exception:
                pass
        os._exit(int(code))


def _register_cleanup():
    # registered at the first FMU load, not at import: atexit runs handlers last-in
    # first-out, and the libraries must go before the handlers of packages imported
    # earlier (numba / llvmlite) run.
    if not _REGISTERED:
        atexit.register(_cleanup_extracted)
        _REGISTERED.append(True)


UNPACK_ROOT = Path(os.environ.get("UVMMS_FMU_UNPACK_DIR") or CACHE_ROOT / "fmu")


def _extract_once(path: str) -> str:
    """One unzip directory per FMU content, kept across processes (UNPACK_ROOT/<sha1>).

    Kept because numba caches the compiled kernels next to the sources it compiled: in a
    fresh directory every run of a process compiled them again (measured: 40 s before the
    first step of a scenario). The pythonfmu binary must not be unloaded and loaded again
    in one process (the second load fails inside Python's C API), so libraries stay
    loaded until exit and instances share them."""
    st = os.stat(path)
    key = (os.path.realpath(path), st.st_size, st.st_mtime_ns)
    d = _EXTRACTED.get(key)
    if d is None or not os.path.isdir(d):
        d = _EXTRACTED[key] = str(unpack_once(path, UNPACK_ROOT))
    return d


class FmuInstance:
    def __init__(self, name: str, path: str, *, unzip_dir: str | None = None):
        self.name = name
        self.path = str(path)
        self.md = model_description(self.path)
        self.unzip_dir = unzip_dir or _extract_once(self.path)
        self.variables = {v.name: v for v in self.md.modelVariables}
        self.messages: list[str] = []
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
        _LIBRARIES.add(self.fmu.dll._name)
        _register_cleanup()
        self._getr = self.fmu.fmi2GetReal
        self._setr = self.fmu.fmi2SetReal
        self._comp = self.fmu.component
        self.can_get_set_state = bool(self.md.coSimulation.canGetAndSetFMUstate)

    # -- helpers ---------------------------------------------------------------------------
    def vr(self, name: str) -> int:
        try:
            return self.variables[name].valueReference
        except KeyError:
            raise KeyError(f"unit {self.name!r} has no variable {name!r}") from None

    def transfer(self, names: list[str]) -> Transfer:
        return Transfer(list(names), np.array([self.vr(n) for n in names], dtype=np.uint32))

    def _call(self, what, fn):
        try:
            return fn()
        except Exception as exc:
            raise UnitFailure(self.name, self.time, what, self.messages or [str(exc)]) from None

    # -- lifecycle -------------------------------------------------------------------------
    def set_start_values(self, values: dict) -> None:
        reals, ints = {}, {}
        for n, v in values.items():
            var = self.variables.get(n)
            if var is None:
                raise KeyError(f"unit {self.name!r} has no variable {n!r}")
            (reals if var.type == "Real" else ints)[var.valueReference] = v
        if reals:
            self._call("setReal", lambda: self.fmu.setReal(list(reals), [float(x) for x in reals.values()]))
        if ints:
            self._call("setInteger", lambda: self.fmu.setInteger(list(ints), [int(x) for x in ints.values()]))

    def setup(self, start_time: float, stop_time: float | None) -> None:
        self.time = start_time
        self._call("setupExperiment", lambda: self.fmu.setupExperiment(startTime=start_time, stopTime=stop_time))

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
        status = self._getr(self._comp, t._vp, len(t.vrs), t._dp)
        if status != 0:
            raise UnitFailure(self.name, self.time, "getReal", self.messages)
        if self.messages and self.messages[-1].startswith("[ERROR]"):
            raise UnitFailure(self.name, self.time, "getReal", self.messages)
        return t.values

    def set(self, t: Transfer) -> None:
        status = self._setr(self._comp, t._vp, len(t.vrs), t._dp)
        if status != 0:
            raise UnitFailure(self.name, self.time, "setReal", self.messages)

    def do_step(self, t: float, h: float) -> None:
        self.time = t
        try:
            self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        except Exception:
            raise UnitFailure(self.name, t, "doStep", self.messages) from None

    def get_state(self):
        return self._call("getFMUstate", self.fmu.getFMUState)

    def set_state(self, state) -> None:
        self._call("setFMUstate", lambda: self.fmu.setFMUState(state))

    def free_state(self, state) -> None:
        self.fmu.freeFMUState(state)

    def close(self) -> None:
        fmu, self.fmu = self.fmu, None
        if fmu is not None:
            try:
                fmu.terminate()
            except Exception:
                pass
            try:
                fmu.fmi2FreeInstance(fmu.component)  # not freeInstance(): that unloads the library
            except Exception:
                pass
