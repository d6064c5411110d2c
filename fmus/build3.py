"""The FMI 3.0 build of a unit (``uvmms build-fmus --fmi 3``): pythonfmu3 beside the FMI 2.0
build of ``build.py``, from the same ``UnitSpec`` (``fmi=3``) and the same adapters.

Everything an FMI 2.0 build does the same way is ``build.py``'s (the structure identity,
the cache, the per-system copy, the bundled packages and the bootstrap of the generated
module); this module holds what differs for FMI 3.0:

* the generated module's class is ``fmi3_class`` of the kind (``fmus/common/slave3.py``)
  and names ``Fmi3Slave`` among its bases (pythonfmu3 finds the class by that name);
* the modelDescription is completed for FMI 3.0: UnitDefinitions, the outputs'
  dependencies and InitialUnknowns by value reference (pythonfmu3 writes none), and an
  ``<Annotations><Annotation type="org.uvmms">`` holding the ports (kind, frame, unit,
  size) and each array's element names (its FMI 2.0 scalars), which a master uses to
  run a 3.0 unit in place of a 2.0 one (``orchestrator/fmi3.py``);
* ``terminalsAndIcons/terminalsAndIcons.xml``: one terminal per port;
* the Linux binary is pythonfmu3's export library with its faulty exit destructor dropped
  (``linux_binary``; the Windows DLL as it ships). The binary's other fault that the 2.0
  build mends (``handle_py_exception`` releasing the instance's references twice) is on
  the path of an exception raised into it, which the adapters never do.

The controllers' sampling stays a fixed communication step, not an FMI 3.0 clock:
pythonfmu3 0.3.4 has no Clock variable type and its binary answers fmi3GetClock /
fmi3SetClock with "not implemented" (cppfmu/fmi_functions.cpp), and fmpy's
simulate_fmu drives no clocks of a co-simulation FMU.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

from .common.arrays import arrays

PYTHONFMU3_VERSION = "0.3.4"
ANNOTATION = "org.uvmms"
TERMINALS = "terminalsAndIcons/terminalsAndIcons.xml"
ARRAYS_FORMAT = "uvmms-arrays/1"
# FMI 3.0 capabilities the build declares (pythonfmu3's command-line flags)
FLAGS = ("--handle-state", "--serialize-state")


def script3(u, script2: str, cls: str) -> str:
    """The generated module of ``u`` for pythonfmu3, from build.py's FMI 2.0 text (``cls``:
    the unit kind's adapter class, ``build.SLAVES``)."""
    head = f"class {u.class_name}(_impl.{cls}):\n"
    if head not in script2:
        raise RuntimeError(f"the generated module of {u.kind} {u.name!r} has no class line {head!r}")
    new = ("from fmus.common.slave3 import fmi3_class as _fmi3_class  # noqa: E402\n"
           "from pythonfmu3 import Fmi3Slave  # noqa: E402\n\n"
           f"_Base = _fmi3_class(_impl.{cls})  # (pythonfmu3 finds the class by 'Fmi3Slave' in its bases)\n\n\n"
           f"class {u.class_name}(_Base, Fmi3Slave):\n")
    return script2.replace(head, new)


def build_fmu3(u, out_dir, table, script2: str, cls: str, pkgs: list[str], env: dict,
               default_experiment=None) -> Path:
    import pythonfmu3

    if pythonfmu3.__version__ != PYTHONFMU3_VERSION:
        raise RuntimeError(f"pythonfmu3 {PYTHONFMU3_VERSION} is required for FMI 3.0 builds (found "
                           f"{pythonfmu3.__version__})")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="uvmms_build3_") as tmp:
        script = Path(tmp) / f"{u.module_name}.py"
        script.write_text(script3(u, script2, cls))
        # (terminals written by _postprocess3: pythonfmu3 0.3.4's --terminals stores the binary under that name)
        cmd = [sys.executable, "-m", "pythonfmu3", "build", "-f", str(script), *pkgs, "-d", tmp, *FLAGS]
        res = subprocess.run(cmd, cwd=tmp, env=env, capture_output=True, text=True)
        if res.returncode != 0:
            raise RuntimeError(f"pythonfmu3 build of {u.kind} {u.name!r} failed:\n{res.stdout}\n{res.stderr}")
        built = Path(tmp) / f"{u.class_name}.fmu"
        target = out_dir / f"{u.name}.fmu"
        _postprocess3(built, target, table, default_experiment, u.start_values())
    return target


def _postprocess3(src: Path, dst: Path, table, default_experiment, start_values: dict) -> None:
    from .cache import temp_name
    from .common.params import START_VALUES_FILE

    tmp = temp_name(dst)
    try:
        with open(tmp, "xb") as fh, zipfile.ZipFile(src) as zin, zipfile.ZipFile(fh, "w", zipfile.ZIP_DEFLATED) as zout:
            for item in zin.infolist():
                if item.filename == TERMINALS:
                    continue
                data = zin.read(item.filename)
                if item.filename.startswith("binaries/x86_64-linux/") and item.filename.endswith(".so"):
                    data = linux_binary(data, item.filename)
                if item.filename == "modelDescription.xml":  # (start values exact: pythonfmu3 cuts long ones)
                    data = with_start_attributes3(complete_model_description3(data, table, default_experiment),
                                                  start_values, str(src))
                zout.writestr(item, data)
            zout.writestr(f"resources/{START_VALUES_FILE}", json.dumps(start_values, sort_keys=True))
            terminals = terminals_xml(table)
            if terminals is not None:
                zout.writestr(TERMINALS, terminals)
        os.replace(tmp, dst)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


BINARY_EDIT = "drop-onLibraryUnload/1"  # part of a 3.0 FMU's identity (build.py's digest)


def linux_binary(data: bytes, name: str) -> bytes:
    """pythonfmu3 0.3.4's Linux export library with its exit destructor dropped from the
    fini array, as pythonfmu 0.7.0's (fmus/export_binary.py): its
    ``(anonymous namespace)::onLibraryUnload()`` resets a static ``std::shared_ptr`` that
    exit() has already destroyed, and a plain fmpy host then aborted at exit with
    "corrupted double-linked list" in 5 of 8 runs of the arm FMU (measured). A binary
    without that function in its fini array is refused (ExportBinaryError)."""
    from .export_binary import drop_fini_function

    return drop_fini_function(data, name)[0]


def complete_model_description3(xml: bytes, table, default_experiment: dict | None) -> bytes:
    """pythonfmu3's modelDescription completed (see the module docstring)."""
    from .common.variables import base_units

    root = ET.fromstring(xml)
    mv = root.find("ModelVariables")
    layout = {a.name: a for a in arrays(table)}
    vr = {sv.get("name"): sv.get("valueReference") for sv in mv}
    by_element = {n: a.name for a in layout.values() for n in a.names}
    by_name = {v.name: v for v in table.vars}
    used = set()
    for sv in mv:
        a = layout.get(sv.get("name"))
        if a is not None and a.unit:
            sv.set("unit", a.unit)
            used.add(a.unit)
        if sv.get("causality") == "output":
            sv.attrib.pop("start", None)
        if sv.get("causality") == "independent":
            sv.set("unit", "s")
            used.add("s")
    cs = root.find("CoSimulation")
    cs.set("canHandleVariableCommunicationStepSize", "true")
    cs.set("canGetAndSetFMUState", "true")
    cs.set("canSerializeFMUState", "true")
    cs.set("hasEventMode", "false")
    ud = ET.Element("UnitDefinitions")
    for unit in sorted(used):
        ue = ET.SubElement(ud, "Unit", {"name": unit})
        ET.SubElement(ue, "BaseUnit", {k: str(e) for k, e in base_units(unit).items()})
    root.insert(list(root).index(cs) + 1, ud)
    if default_experiment:
        de = ET.Element("DefaultExperiment", {k: repr(float(x)) for k, x in default_experiment.items()})
        root.insert(list(root).index(mv), de)
    ms = root.find("ModelStructure")
    for child in list(ms):
        ms.remove(child)
    outs = [a for a in layout.values() if a.causality == "output"]
    for tag in ("Output", "InitialUnknown"):
        for a in outs:
            deps = set()
            for n in a.names:
                d = by_name[n].depends_on
                if d is None:
                    raise RuntimeError(f"output {n} declares no dependencies")
                deps.update(by_element[x] for x in d)
            vrs = sorted(int(vr[x]) for x in deps)
            ET.SubElement(ms, tag, {"valueReference": vr[a.name], "dependencies": " ".join(map(str, vrs)),
                                    "dependenciesKind": " ".join(["dependent"] * len(vrs))})
    root.append(annotations(table))
    ET.indent(root, "  ")
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True)


def annotations(table) -> ET.Element:
    """``<Annotations><Annotation type="org.uvmms">``: the ports (as FMI 2.0's
    VendorAnnotations of fmus/common/ports.py) and the element names of every array."""
    from .common.ports import port_annotations

    an = ET.Element("Annotations")
    a = ET.SubElement(an, "Annotation", {"type": ANNOTATION})
    va = port_annotations(table)
    if va is not None:
        a.append(va.find("Tool").find("Ports"))
    ae = ET.SubElement(a, "Arrays", {"format": ARRAYS_FORMAT})
    for x in arrays(table):
        if x.dims:
            ET.SubElement(ae, "Array", {"name": x.name, "dimensions": " ".join(map(str, x.dims)),
                                        "units": " ".join(x.units), "variables": " ".join(x.names)})
    return an


def terminals_xml(table) -> bytes | None:
    """terminalsAndIcons.xml: one terminal per port of ``table``, its member the port's
    array (terminalKind ``org.uvmms.<kind>``; the frame in the terminal's annotation)."""
    if not table.ports:
        return None
    layout = {a.name: a for a in arrays(table)}
    root = ET.Element("fmiTerminalsAndIcons", {"fmiVersion": "3.0"})
    ts = ET.SubElement(root, "Terminals")
    for group, decl in table.ports.items():
        a = layout.get(group)
        if a is None:  # an empty or one-element group (a scalar under its own name)
            sl = table.groups[group]
            if sl.stop == sl.start:
                continue
            a = next(x for x in layout.values() if x.first == sl.start)
        t = ET.SubElement(ts, "Terminal", {"name": group, "matchingRule": "plug",
                                           "terminalKind": f"org.uvmms.{decl.kind}",
                                           "description": f"{decl.kind} port in frame {decl.frame}, "
                                                          f"{a.causality} [{' '.join(a.units)}]"})
        ET.SubElement(t, "TerminalMemberVariable", {"variableName": a.name, "memberName": group,
                                                    "variableKind": "signal"})
        an = ET.SubElement(ET.SubElement(t, "Annotations"), "Annotation", {"type": ANNOTATION})
        ET.SubElement(an, "Port", {"kind": decl.kind, "frame": decl.frame, "size": str(a.size)})
    ET.indent(root, "  ")
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True)


def with_start_attributes3(xml: bytes, values: dict, what: str) -> bytes:
    """A 3.0 modelDescription with ``values`` (FMI 2.0 scalar names -> number) as start values."""
    root = ET.fromstring(xml)
    el = {}
    for an in root.iter("Array"):
        for k, n in enumerate(an.get("variables").split()):
            el[n] = (an.get("name"), k)
    by_var: dict[str, dict] = {}
    for n, x in values.items():
        var, k = el.get(n, (n, None))
        by_var.setdefault(var, {})[k] = x
    seen = set()
    for sv in root.find("ModelVariables"):
        got = by_var.get(sv.get("name"))
        if got is None:
            continue
        if None in got:
            x = got[None]
            sv.set("start", f"{float(x):.16g}" if sv.tag == "Float64" else str(int(x)))
        else:
            size = 1
            for d in sv.findall("Dimension"):
                size *= int(d.get("start"))
            old = sv.get("start", "").split()  # (pythonfmu3 cuts a start text over 1000 characters to one)
            if len(old) != size:
                old = ["0"] * size
            vals = [got.get(k, float(old[k])) for k in range(size)]
            sv.set("start", " ".join(f"{float(x):.16g}" for x in vals))
        seen.add(sv.get("name"))
    if seen != set(by_var):
        raise RuntimeError(f"{what}: not an FMU of this unit's structure (no variable {sorted(set(by_var) - seen)[:3]})")
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True)
