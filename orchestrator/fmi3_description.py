"""What an FMI 3.0 modelDescription says to the master: every array element as one of
its scalars (named by its FMI 2.0 name where the uvmms annotation gives one, else
``y[2]`` / ``A[1,3]``), each element's place in its array, the outputs' dependencies
and the unit's capabilities.

Its own module because both the FMI 3.0 unit (``fmi3.py``) and the FMU file readers
(``fmu_files.py``, which the FMI 2.0 unit uses too) stand on it.
"""
from __future__ import annotations

import numpy as np

from .unit import Capabilities, Variable

_MASTER_TYPE = {"Float64": "Real", "Float32": "Real", "Int32": "Integer", "Int16": "Integer", "Int8": "Integer",
                "UInt16": "Integer", "UInt8": "Integer", "Boolean": "Boolean", "String": "String",
                "Enumeration": "Enumeration"}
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
