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

from .fmi2 import LOG_LINES, _extract_once
from .fmu_files import model_description
from .unit import Capabilities, UnitFailure, Variable
from .unit import Transfer as _Transfer
from .unit import transfers as _transfers

_STATUS = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL"]
_MASTER_TYPE = {"Float64": "Real", "Float32": "Real", "Int32": "Integer", "Int16": "Integer", "Int8": "Integer",
                "UInt16": "Integer", "UInt8": "Integer", "Boolean": "Boolean", "String": "String",
                "Enumeration": "Enumeration"}
_C_TYPE = {"Float64": ctypes.c_double, "Float32": ctypes.c_float, "Int32": ctypes.c_int32,
           "Int16": ctypes.c_int16, "Int8": ctypes.c_int8, "UInt16": ctypes.c_uint16, "UInt8": ctypes.c_uint8,
           "Boolean": ctypes.c_bool, "Enumeration": ctypes.c_int64}
_FN = {"Enumeration": "Int64"}
ANNOTATION = "org.uvmms"


def _element_names(name: str, dims: tuple[int, ...]) -> list[str]:
    if not dims:
        return [name]
    idx = np.indices(dims).reshape(len(dims), -1).T + 1
    return [f"{name}[{','.join(map(str, i))}]" for i in idx]


def _annotated_arrays(path: str, what: str = "variables") -> dict[str, list[str]]:
    """array name -> its elements' names (``what="units"``: their units), from the FMU's
    org.uvmms annotation (or {})."""
    import xml.etree.ElementTree as ET
    import zipfile

    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    out = {}
    an = root.find("Annotations")
    for a in (an if an is not None else ()):
        if a.get("type") == ANNOTATION:
            for arr in a.iter("Array"):
                out[arr.get("name")] = (arr.get(what) or "").split()
    return out


def _start_list(v, size: int) -> list:
    s = v.start
    if s is None:
        return [None] * size
    parts = str(s).split() if size > 1 or isinstance(s, str) else [s]
    return [p for p in parts] + [None] * (size - len(parts))


def _convert(vtype: str, x):
    if x is None:
        return None
    if vtype in ("Float64", "Float32"):
        return float(x)
    if vtype == "Boolean":
        return x in (True, 1, "true", "1") if isinstance(x, (str, bool, int)) else bool(x)
    if vtype == "String":
        return str(x)
    return int(x)


class _Element:
    __slots__ = ("var", "offset", "size")

    def __init__(self, var, offset, size):
        self.var, self.offset, self.size = var, offset, size  # fmpy variable, offset in it, its size


def describe3(md, path: str):
    """(variables, elements, dependencies, capabilities) of an FMI 3.0 modelDescription:
    ``variables`` element name -> ``Variable``; ``elements`` element name -> (fmpy
    variable, offset in it)."""
    by_vr = {v.valueReference: v for v in md.modelVariables}
    names, units = _annotated_arrays(path), _annotated_arrays(path, "units")
    variables, elements, of_var = {}, {}, {}
    for v in md.modelVariables:
        if v.causality == "independent" or v.type not in _MASTER_TYPE:
            continue
        dims = tuple(int(d.start) if d.start is not None else int(by_vr[d.valueReference].start) for d in v.dimensions)
        size = int(np.prod(dims)) if dims else 1
        el = names.get(v.name) if dims else None
        if el is None or len(el) != size:
            el = _element_names(v.name, dims)
        starts = _start_list(v, size)
        of_var[v.name] = el
        el_units = units.get(v.name) if dims else None
        for k, n in enumerate(el):
            unit = el_units[k] if el_units and len(el_units) == size else (getattr(v, "unit", None) or None)
            variables[n] = Variable(n, _MASTER_TYPE[v.type], v.causality, unit,
                                    _convert(v.type, starts[k]), v.description or "")
            elements[n] = _Element(v, k, size)
    dependencies = {}
    declared = {o.variable.name: o.dependencies for o in md.outputs}
    for v in md.modelVariables:
        if v.causality != "output" or v.name not in of_var:
            continue
        deps = declared.get(v.name)
        names_in = None if deps is None else [n for d in deps for n in of_var.get(d.name, [])]
        for n in of_var[v.name]:
            dependencies[n] = names_in
    # an annotated unit's outputs depend element-wise as its FMI 2.0 build says: the ports
    # annotation does not carry that, so per array is what FMI 3.0 can say (a superset)
    cs, de = md.coSimulation, md.defaultExperiment
    caps = Capabilities(can_get_set_state=bool(getattr(cs, "canGetAndSetFMUstate", False)),
                        can_interpolate_inputs=False,
                        can_handle_variable_step=bool(cs.canHandleVariableCommunicationStepSize),
                        default_step=float(de.stepSize) if de is not None and de.stepSize else None)
    return variables, elements, dependencies, caps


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
            try:
                fmu.terminate()
            except Exception:
                pass
            try:
                fmu.fmi3FreeInstance(fmu.component)  # not freeInstance(): that unloads the library
            except Exception:
                pass


Fmi3Unit = Fmu3Instance
__all__ = ["Fmu3Instance", "Fmi3Unit", "describe3"]
