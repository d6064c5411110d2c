"""SSP 1.0 packages: a SystemStructure written as ``.ssp`` and read back from any ``.ssp``,
``.ssd`` or SSP folder (MAP-SSP 1.0, ssp-standard.org).

Written (``write_ssp``):
  SystemStructure.ssd   one ssd:System; a ssd:Component per FMU (source resources/<name>.fmu)
                        with its inputs, outputs and parameters as connectors (ssc:Real with
                        the FMU's unit, ssc:Integer, ssc:Boolean, ssc:String; a connector
                        that is part of a port the FMU declares (orchestrator/ports.py) carries
                        an ``org.uvmms.port`` annotation: port name, kind, frame, size and
                        its element index); the connections; a ParameterBinding per
                        component to resources/<name>.ssv; ssd:Units (the base-unit
                        exponents of every unit used); a ssd:DefaultExperiment with the
                        OSP fixed-step annotation (what libcosim reads for its step); and a
                        ``org.uvmms`` annotation with the run settings and the recorded
                        signals (other tools ignore it), and OMSimulator's fixed-step
                        master annotation on the system.
  resources/*.fmu, resources/*.ssv
  OspSystemStructure.xml  the same system in the Open Simulation Platform's own format
                        (optional; libcosim reads either).

Read (``read_ssp``): the subset above, from files we did not write as well. Tool
annotations other than the OSP step and ours are ignored (SSP makes them optional for
every tool). Everything else is refused with the place it was found, never ignored:
nested systems, system-level connectors, signal dictionaries, parameter mappings,
connection transformations, non-FMU components, Enumeration/Binary connectors, several
ParameterBindings whose set must be chosen by name. Declared connectors are checked against each FMU's
modelDescription (existence, kind, type, unit) and connections by SystemStructure.validate.

libcosim parses the XML without namespace resolution, so the element prefixes here are
exactly ``ssd``, ``ssc``, ``ssv`` and ``osp``.
"""
from __future__ import annotations

import hashlib
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

from .archive import ArchiveError
from .fmu_files import CACHE_ROOT, model_description, unpack_once, variables
from .ports import Port, fmu_ports
from .system import Component, Connection, SystemStructure

SSD = "http://ssp-standard.org/SSP1/SystemStructureDescription"
SSC = "http://ssp-standard.org/SSP1/SystemStructureCommon"
SSV = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"
OSP = "http://opensimulationplatform.com/SSP/OSPAnnotations"
UVMMS = "https://github.com/uvmms/uvmms/ssp-annotations"
OMS = "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"
OSP_CONFIG = "http://opensimulationplatform.com/MSMI/OSPSystemStructure"
for _p, _u in (("ssd", SSD), ("ssc", SSC), ("ssv", SSV), ("osp", OSP), ("oms", OMS), ("uvmms", UVMMS)):
    ET.register_namespace(_p, _u)

FMU_TYPE = "application/x-fmu-sharedlibrary"
SSV_TYPE = "application/x-ssp-parameter-set"


class SspError(ValueError):
    """An SSP file that cannot be run as it is: every problem, each with its place."""

    def __init__(self, path, problems: list[str]):
        self.path, self.problems = str(path), list(problems)
        super().__init__(f"{path}:\n  " + "\n  ".join(self.problems))


@dataclass
class SspExperiment:
    start_time: float = 0.0
    stop_time: float | None = None
    step_size: float | None = None  # the OSP fixed-step annotation, if present
    algorithm: str | None = None  # uvmms annotation
    corrections: int | None = None
    record_interval: float | None = None
    signals: list[str] = field(default_factory=list)

    def settings(self, path, system: SystemStructure, *, step_size=None, stop_time=None, signals=None,
                 record_interval=None) -> tuple[float, float, list[str], float]:
        """(step, stop time, signals, record interval) of a run: what is given, else the
        package's, else the FMUs' own DefaultExperiment (the smallest stepSize they
        declare; a stopTime they agree on); signals default to the recorded ones, else
        every connected output, else every output (a package with one FMU)."""
        steps, stops = _fmu_defaults(system)
        H = step_size or self.step_size or (min(steps) if steps else None)
        if H is None:
            raise ValueError(f"{path}: no step size in the package (osp:FixedStepAlgorithm baseStepSize) nor in its "
                             "FMUs' DefaultExperiment; give one")
        t_end = stop_time if stop_time is not None else self.stop_time
        if t_end is None and len(stops) == 1:
            t_end = stops.pop()
        if t_end is None:
            raise ValueError(f"{path}: no stopTime in ssd:DefaultExperiment"
                             + (f" and its FMUs' DefaultExperiments differ ({sorted(stops)})" if stops else "")
                             + "; give one")
        sig = list(signals or self.signals or sorted({f"{c.src}.{c.src_var}" for c in system.connections})
                   or [f"{c.name}.{v.name}" for c in system.components
                       for v in variables(c.fmu).values() if v.causality == "output"])
        return H, t_end, sig, record_interval or self.record_interval or H


def _fmu_defaults(system: SystemStructure) -> tuple[set, set]:
    """The stepSize and stopTime values the FMUs' DefaultExperiments declare."""
    steps, stops = set(), set()
    for c in system.components:
        de = model_description(c.fmu).defaultExperiment
        if de is not None and de.stepSize:
            steps.add(float(de.stepSize))
        if de is not None and de.stopTime:
            stops.add(float(de.stopTime))
    return steps, stops


def _q(ns, tag):
    return f"{{{ns}}}{tag}"


def _fmt(x) -> str:
    return repr(float(x)) if isinstance(x, float) else str(x)


# ---------------------------------------------------------------------------------------
# writing
def _base_unit_attrs(unit_def) -> dict:
    bu = unit_def.baseUnit if unit_def is not None else None
    attrs = {}
    if bu is not None:
        for k in ("kg", "m", "s", "A", "K", "mol", "cd", "rad"):
            e = getattr(bu, k, 0) or 0
            if e:
                attrs[k] = str(int(e))
        if getattr(bu, "factor", 1.0) not in (None, 1.0):
            attrs["factor"] = _fmt(float(bu.factor))
        if getattr(bu, "offset", 0.0) not in (None, 0.0):
            attrs["offset"] = _fmt(float(bu.offset))
    return attrs


def _ssv_text(ptype: str, value) -> str:
    """A value as SSV/OSP write it: Real repr, whole numbers, true/false, text."""
    if ptype == "Real":
        return repr(float(value))
    if ptype in ("Integer", "Enumeration"):
        return str(int(value))
    if ptype == "Boolean":
        return "true" if value else "false"
    return str(value)


PORT_ANNOTATION = "org.uvmms.port"


def _port_annotation(connector: ET.Element, port: Port, index: int) -> None:
    """``<ssd:Annotations><ssc:Annotation type="org.uvmms.port"><uvmms:Port name kind frame
    size index/>``: the connector is element ``index`` (1-based) of that port."""
    ann = ET.SubElement(ET.SubElement(connector, _q(SSD, "Annotations")), _q(SSC, "Annotation"),
                        {"type": PORT_ANNOTATION})
    ET.SubElement(ann, _q(UVMMS, "Port"), {"name": port.name, "kind": port.kind, "frame": port.frame,
                                           "size": str(port.size), "index": str(index)})


def connector_ports(ssd_xml: bytes | str) -> dict[tuple[str, str], dict]:
    """(component, connector) -> its port annotation's attributes, from an SSD's text."""
    root = ET.fromstring(ssd_xml)
    out = {}
    for comp in root.iter(_q(SSD, "Component")):
        for ce in comp.iter(_q(SSD, "Connector")):
            for ann in ce.iter(_q(SSC, "Annotation")):
                if ann.get("type") == PORT_ANNOTATION:
                    pe = ann.find(_q(UVMMS, "Port"))
                    if pe is not None:
                        out[(comp.get("name"), ce.get("name"))] = dict(pe.attrib)
    return out


def _parameter_set(name: str, values: list[tuple[str, str, object]]) -> ET.Element:
    ps = ET.Element(_q(SSV, "ParameterSet"), {"version": "1.0", "name": name})
    params = ET.SubElement(ps, _q(SSV, "Parameters"))
    for pname, ptype, value in values:
        p = ET.SubElement(params, _q(SSV, "Parameter"), {"name": pname})
        tag = {"Enumeration": "Integer"}.get(ptype, ptype if ptype in ("Real", "Integer", "Boolean") else "String")
        ET.SubElement(p, _q(SSV, tag), {"value": _ssv_text(ptype, value)})
    return ps


def _xml_bytes(root: ET.Element) -> bytes:
    ET.indent(root, space="  ")
    return b'<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="utf-8")


def write_ssp(system: SystemStructure, path, *, step_size: float, start_time: float = 0.0,
              stop_time: float | None = None, parameter_set: str = "initial",
              signals: list[str] | None = None, record_interval: float | None = None,
              algorithm: str | None = None, corrections: int | None = None, osp_config: bool = True,
              description: str | None = None) -> Path:
    """Write ``system`` as an SSP 1.0 package (a zip named ``path``). Returns the path."""
    problems = system.validate()
    if problems:
        raise ValueError(f"system {system.name!r} is not valid:\n  " + "\n  ".join(problems))
    path = Path(path)
    files: dict[str, bytes] = {}
    root = ET.Element(_q(SSD, "SystemStructureDescription"), {"version": "1.0", "name": system.name})
    sysel = ET.SubElement(root, _q(SSD, "System"), {"name": system.name,
                                                  **({"description": description} if description else {})})
    elements = ET.SubElement(sysel, _q(SSD, "Elements"))
    used_units: dict[str, object] = {}
    sources: dict[str, str] = {}  # content hash -> resource (identical FMUs are stored once)
    sources_of: dict[str, str] = {}  # component -> resource
    for c in system.components:
        md = model_description(c.fmu)
        unit_defs = {u.name: u for u in md.unitDefinitions}
        data = Path(c.fmu).read_bytes()
        src = sources.setdefault(hashlib.sha1(data).hexdigest(), f"resources/{c.name}.fmu")
        files[src] = data
        sources_of[c.name] = src
        comp = ET.SubElement(elements, _q(SSD, "Component"), {
            "name": c.name, "type": FMU_TYPE, "source": src, "implementation": "CoSimulation"})
        cons = ET.SubElement(comp, _q(SSD, "Connectors"))
        by_name = {}
        in_port = {n: (p, i) for p in fmu_ports(c.fmu).values() for i, n in enumerate(p.variables, 1)}
        for v in variables(c.fmu).values():  # (an FMI 3.0 FMU's array elements as the master's scalars)
            by_name[v.name] = v
            kind = v.causality
            if kind not in ("input", "output", "parameter"):
                continue
            ce = ET.SubElement(cons, _q(SSD, "Connector"), {"name": v.name, "kind": kind,
                                                           **({"description": v.description} if v.description else {})})
            attrs = {}
            if v.type == "Real" and v.unit:
                attrs["unit"] = v.unit
                used_units[v.unit] = unit_defs.get(v.unit)
            ET.SubElement(ce, _q(SSC, v.type), attrs)
            if v.name in in_port:  # the port the FMU declares this variable part of (element i)
                _port_annotation(ce, *in_port[v.name])
        if c.parameters:
            values = [(n, by_name[n].type, val) for n, val in c.parameters.items()]
            ssv = f"resources/{c.name}.ssv"
            files[ssv] = _xml_bytes(_parameter_set(parameter_set, values))
            pb = ET.SubElement(comp, _q(SSD, "ParameterBindings"))
            ET.SubElement(pb, _q(SSD, "ParameterBinding"), {"type": SSV_TYPE, "source": ssv})
    conns = ET.SubElement(sysel, _q(SSD, "Connections"))
    for con in system.connections:
        ET.SubElement(conns, _q(SSD, "Connection"), {"startElement": con.src, "startConnector": con.src_var,
                                                     "endElement": con.dst, "endConnector": con.dst_var})
    # OMSimulator's fixed-step master for this (weakly coupled) system, as it writes it
    oms = ET.SubElement(ET.SubElement(ET.SubElement(sysel, _q(SSD, "Annotations")), _q(SSC, "Annotation"),
                                      {"type": "org.openmodelica"}), _q(OMS, "Annotations"))
    ET.SubElement(ET.SubElement(oms, _q(OMS, "SimulationInformation")), _q(OMS, "FixedStepMaster"),
                  {"description": "oms-ma", "stepSize": repr(float(step_size))})
    if used_units:
        ue = ET.SubElement(root, _q(SSD, "Units"))
        for name in sorted(used_units):
            u = ET.SubElement(ue, _q(SSC, "Unit"), {"name": name})
            ET.SubElement(u, _q(SSC, "BaseUnit"), _base_unit_attrs(used_units[name]))
    de = ET.SubElement(root, _q(SSD, "DefaultExperiment"), {
        "startTime": repr(float(start_time)), **({"stopTime": repr(float(stop_time))} if stop_time is not None else {})})
    ann = ET.SubElement(ET.SubElement(de, _q(SSD, "Annotations")), _q(SSC, "Annotation"),
                        {"type": "com.opensimulationplatform"})
    ET.SubElement(ET.SubElement(ann, _q(OSP, "Algorithm")), _q(OSP, "FixedStepAlgorithm"),
                  {"baseStepSize": repr(float(step_size))})
    run = {"stepSize": repr(float(step_size))}
    if algorithm:
        run["algorithm"] = algorithm
    if corrections is not None:
        run["corrections"] = str(int(corrections))
    if record_interval is not None:
        run["recordInterval"] = repr(float(record_interval))
    ua = ET.SubElement(ET.SubElement(root, _q(SSD, "Annotations")), _q(SSC, "Annotation"), {"type": "org.uvmms"})
    rune = ET.SubElement(ua, _q(UVMMS, "Run"), run)
    for s in signals or []:
        ET.SubElement(rune, _q(UVMMS, "Signal"), {"name": s})
    files = {"SystemStructure.ssd": _xml_bytes(root), **files}
    if osp_config:
        files["OspSystemStructure.xml"] = osp_system_structure(system, step_size=step_size, start_time=start_time,
                                                               sources=sources_of)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".part")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in files.items():
            z.writestr(name, data)
    tmp.replace(path)
    return path


def osp_system_structure(system: SystemStructure, *, step_size: float, start_time: float = 0.0,
                         sources: dict[str, str] | None = None) -> bytes:
    """The system as an OSP ``OspSystemStructure.xml`` (FMUs in resources/; ``sources``:
    component -> resource path, default resources/<component>.fmu)."""
    def e(parent, tag, attrs=None, text=None):
        el = ET.SubElement(parent, f"{{{OSP_CONFIG}}}{tag}", attrs or {})
        if text is not None:
            el.text = text
        return el

    ET.register_namespace("", OSP_CONFIG)
    root = ET.Element(f"{{{OSP_CONFIG}}}OspSystemStructure", {"version": "0.1"})
    e(root, "StartTime", text=repr(float(start_time)))
    e(root, "BaseStepSize", text=repr(float(step_size)))
    e(root, "Algorithm", text="fixedStep")
    sims = e(root, "Simulators")
    for c in system.components:
        types = {n: v.type for n, v in variables(c.fmu).items()}
        src = (sources or {}).get(c.name, f"resources/{c.name}.fmu")
        s = e(sims, "Simulator", {"name": c.name, "source": src, "stepSize": repr(float(step_size))})
        if c.parameters:
            iv = e(s, "InitialValues")
            for n, val in c.parameters.items():
                x = e(iv, "InitialValue", {"variable": n})
                t = types[n]
                e(x, t, {"value": _ssv_text(t, val)})
    cs = e(root, "Connections")
    for con in system.connections:
        vc = e(cs, "VariableConnection")
        e(vc, "Variable", {"simulator": con.src, "name": con.src_var})
        e(vc, "Variable", {"simulator": con.dst, "name": con.dst_var})
    data = _xml_bytes(root)
    ET.register_namespace("", "")
    return data


# ---------------------------------------------------------------------------------------
# reading
def locate(path, ssd_name: str = "SystemStructure.ssd") -> tuple[Path, Path]:
    """(ssd file, folder its relative sources resolve against) of an SSP folder, an .ssd
    file or a .ssp package (unpacked once per content, fmu_files.unpack_once)."""
    path = Path(path)
    if path.is_dir():
        return path / ssd_name, path
    if path.suffix.lower() == ".ssd":
        return path, path.parent
    if not zipfile.is_zipfile(path):
        raise SspError(path, ["not an SSP package (.ssp zip), an .ssd file or an SSP folder"])
    try:
        folder = unpack_once(path, CACHE_ROOT / "ssp")
    except ArchiveError as exc:  # refused before anything was written
        raise SspError(path, [str(exc).removeprefix(f"{path}: ")]) from None
    return folder / ssd_name, folder


def _parse_xml(path: Path, what: str, problems: list[str]):
    try:
        return ET.parse(path).getroot()
    except FileNotFoundError:
        problems.append(f"{what}: file {path} does not exist")
    except ET.ParseError as exc:
        problems.append(f"{what}: {path} is not well-formed XML ({exc})")
    return None


def _read_parameter_set(ps: ET.Element, where: str, problems: list[str]) -> tuple[str, dict]:
    name = ps.get("name", "")
    values = {}
    params = ps.find(_q(SSV, "Parameters"))
    for p in (params if params is not None else []):
        pname = p.get("name")
        if p.tag != _q(SSV, "Parameter") or not pname:
            problems.append(f"{where}: unexpected element {p.tag} in ssv:Parameters")
            continue
        kids = list(p)
        typed = [k for k in kids if k.tag in (_q(SSV, "Real"), _q(SSV, "Integer"), _q(SSV, "Boolean"),
                                              _q(SSV, "String"))]
        if not typed:
            problems.append(f"{where}: parameter {pname!r}: only ssv:Real, ssv:Integer, ssv:Boolean and ssv:String "
                            f"values are supported (found {', '.join(k.tag.split('}')[-1] for k in kids) or 'none'})")
            continue
        k = typed[0]
        raw = k.get("value")
        try:
            if k.tag == _q(SSV, "Real"):
                val = float(raw)
            elif k.tag == _q(SSV, "Integer"):
                val = int(raw)
            elif k.tag == _q(SSV, "String"):
                val = str(raw if raw is not None else "")
            elif raw.strip().lower() in ("true", "1", "false", "0"):
                val = raw.strip().lower() in ("true", "1")
            else:
                raise ValueError(raw)
        except (TypeError, ValueError):
            problems.append(f"{where}: parameter {pname!r}: value {raw!r} is not a {k.tag.split('}')[-1]}")
            continue
        if k.get("unit"):
            problems.append(f"{where}: parameter {pname!r}: a unit on a parameter value (unit conversion) "
                            "is not supported")
        values[pname] = val
    return name, values


def read_ssp(path, *, parameter_set: str | None = None, ssd_name: str = "SystemStructure.ssd"
             ) -> tuple[SystemStructure, SspExperiment]:
    """Read an SSP (``.ssp`` zip, ``.ssd`` file or folder) into a SystemStructure.

    ``parameter_set``: the name of the parameter set to apply where a component binds
    several; with one binding per component the name may be left out. Raises SspError
    listing every unsupported feature and every connector that does not match its FMU."""
    path = Path(path)
    if not path.exists():
        raise SspError(path, ["file does not exist"])
    ssd_file, base = locate(path, ssd_name)
    problems: list[str] = []
    root = _parse_xml(ssd_file, "SystemStructure", problems)
    if root is None:
        raise SspError(path, problems)
    if root.tag != _q(SSD, "SystemStructureDescription"):
        raise SspError(ssd_file, [f"root element is {root.tag}, expected ssd:SystemStructureDescription "
                                  f"in namespace {SSD}"])
    if root.get("version") not in ("1.0", "2.0"):
        problems.append(f"SystemStructureDescription version {root.get('version')!r}: only 1.0 is supported")
    sysel = root.find(_q(SSD, "System"))
    if sysel is None:
        raise SspError(ssd_file, ["no ssd:System"])
    sname = sysel.get("name") or root.get("name") or ssd_file.stem
    for tag, what in (("Connectors", "system-level connectors (the system's own inputs and outputs)"),
                      ("ParameterBindings", "system-level parameter bindings"),
                      ("SignalDictionaries", "signal dictionaries")):
        el = sysel.find(_q(SSD, tag))
        if el is not None and len(el):
            problems.append(f"ssd:System {sname!r}: {what} are not supported")
    components: list[Component] = []
    elements = sysel.find(_q(SSD, "Elements"))
    for el in (elements if elements is not None else []):
        tag = el.tag.split("}")[-1]
        name = el.get("name", "?")
        where = f"element {name!r}"
        if el.tag != _q(SSD, "Component"):
            problems.append(f"{where}: ssd:{tag} is not supported (only ssd:Component FMUs; nested systems and "
                            "signal dictionary references are not)")
            continue
        ctype = el.get("type", FMU_TYPE)
        if ctype != FMU_TYPE:
            problems.append(f"{where}: component type {ctype!r} is not supported (only {FMU_TYPE})")
            continue
        if el.get("implementation", "CoSimulation") not in ("CoSimulation", "any"):
            problems.append(f"{where}: implementation {el.get('implementation')!r}: only CoSimulation is supported")
        src = el.get("source")
        if not src:
            problems.append(f"{where}: no source")
            continue
        fmu = (base / src).resolve() if "://" not in src else None
        if fmu is None:
            problems.append(f"{where}: source {src!r}: only relative paths inside the package are supported")
            continue
        if not fmu.is_file():
            problems.append(f"{where}: source {src} does not exist")
            continue
        try:
            md = model_description(fmu)
        except Exception as exc:  # fmpy's own message names what is wrong
            problems.append(f"{where}: {src} is not a readable FMU ({exc})")
            continue
        vars_ = {**{v.name: v for v in md.modelVariables}, **variables(fmu)}  # (3.0: arrays and their elements)
        cons = el.find(_q(SSD, "Connectors"))
        for ce in (cons if cons is not None else []):
            problems += _check_connector(name, ce, vars_)
        params = _chosen_values(_binding_sets(el, where, base, problems), where, parameter_set, problems)
        for pname in params:
            v = vars_.get(pname)
            if v is None:
                problems.append(f"{where}: parameter {pname!r} is not a variable of {src}")
            elif v.causality not in ("parameter", "input"):
                problems.append(f"{where}: parameter {pname!r} has causality {v.causality} in {src}, "
                                "expected parameter or input")
        components.append(Component(name, str(fmu), params))
    connections: list[Connection] = []
    conns = sysel.find(_q(SSD, "Connections"))
    for i, ce in enumerate(conns if conns is not None else [], 1):
        s_el, s_c, d_el, d_c = (ce.get(k) for k in ("startElement", "startConnector", "endElement", "endConnector"))
        where = f"connection {i} ({s_el}.{s_c} -> {d_el}.{d_c})"
        if not s_el or not d_el:
            problems.append(f"{where}: connections to the system's own connectors are not supported")
            continue
        for t in list(ce):
            local = t.tag.split("}")[-1]
            if local in ("LinearTransformation", "BooleanMappingTransformation", "IntegerMappingTransformation",
                         "EnumerationMappingTransformation"):
                problems.append(f"{where}: ssc:{local} is not supported")
        connections.append(Connection(s_el, s_c, d_el, d_c))
    exp = _read_experiment(root)
    system = SystemStructure(sname, components, connections)
    if not problems:
        problems += system.validate()
    if problems:
        raise SspError(ssd_file if path.suffix.lower() != ".ssp" else path, problems)
    return system, exp


def _binding_sets(el: ET.Element, where: str, base: Path, problems: list[str]) -> list[tuple[str, dict]]:
    """(name, values) of every parameter set a component binds, from .ssv files or inline."""
    sets = []
    pbs = el.find(_q(SSD, "ParameterBindings"))
    for pb in (pbs if pbs is not None else []):
        pwhere = f"{where}: ParameterBinding"
        if pb.get("type", SSV_TYPE) != SSV_TYPE:
            problems.append(f"{pwhere}: type {pb.get('type')!r} is not supported (only {SSV_TYPE})")
            continue
        if pb.get("prefix"):
            problems.append(f"{pwhere}: prefix {pb.get('prefix')!r} is not supported")
        if pb.find(_q(SSD, "ParameterMapping")) is not None:
            problems.append(f"{pwhere}: ssd:ParameterMapping is not supported")
        if pb.get("source"):
            ps = _parse_xml(base / pb.get("source"), pwhere, problems)
            if ps is None:
                continue
            if ps.tag != _q(SSV, "ParameterSet"):
                problems.append(f"{pwhere}: {pb.get('source')} has root {ps.tag}, expected ssv:ParameterSet")
                continue
            sets.append(_read_parameter_set(ps, f"{pwhere} {pb.get('source')}", problems))
        else:
            pv = pb.find(_q(SSD, "ParameterValues"))
            ps = pv.find(_q(SSV, "ParameterSet")) if pv is not None else None
            if ps is None:
                problems.append(f"{pwhere}: neither a source nor inline ssd:ParameterValues/ssv:ParameterSet")
                continue
            sets.append(_read_parameter_set(ps, f"{pwhere} (inline)", problems))
    return sets


def _chosen_values(sets: list[tuple[str, dict]], where: str, parameter_set: str | None,
                   problems: list[str]) -> dict:
    """The parameter values a component gets: the named set; its only set whatever the
    name; all of them in order when none is named and they do not compete."""
    if parameter_set is not None:
        chosen = [s for s in sets if s[0] == parameter_set]
        if not chosen and len(sets) == 1:
            chosen = sets  # a component's only parameter set applies whatever its name
        elif sets and not chosen:
            problems.append(f"{where}: no parameter set named {parameter_set!r} "
                            f"(has {', '.join(repr(s[0]) for s in sets)})")
    else:
        chosen = sets
        names = {s[0] for s in sets}
        if len(sets) > 1 and len(names) > 1:
            problems.append(f"{where}: binds {len(sets)} parameter sets ({', '.join(sorted(map(repr, names)))}): "
                            "name the one to use (--parameter-set); some tools silently apply only the first")
    params: dict = {}
    for _, values in chosen:
        params.update(values)
    return params


# SSP 2.0 and FMI 3.0 name the types by size; a connector of either is one of the master's types
_TYPE_FAMILY = {"Float64": "Real", "Float32": "Real", "Int8": "Integer", "Int16": "Integer", "Int32": "Integer",
                "UInt8": "Integer", "UInt16": "Integer"}


def _check_connector(comp: str, ce: ET.Element, vars_: dict) -> list[str]:
    """A declared connector against the FMU's variable of the same name."""
    name = ce.get("name")
    kind = ce.get("kind")
    where = f"component {comp!r}: connector {name!r}"
    if ce.tag != _q(SSD, "Connector"):
        return []
    v = vars_.get(name)
    if v is None:
        return [f"{where} ({kind}) is missing from the FMU"]
    out = []
    if kind in ("input", "output", "parameter") and v.causality != kind:
        out.append(f"{where}: kind {kind} in the SSD, causality {v.causality} in the FMU")
    elif kind not in ("input", "output", "parameter", "calculatedParameter", "structuralParameter", "local"):
        out.append(f"{where}: kind {kind!r} is not supported")
    typed = [k for k in ce if k.tag.startswith(f"{{{SSC}}}")]
    if typed:
        t = typed[0].tag.split("}")[-1]
        t, vt = _TYPE_FAMILY.get(t, t), _TYPE_FAMILY.get(v.type, v.type)  # FMI 3.0 / SSP 2.0 type names
        if t in ("Enumeration", "Binary"):
            out.append(f"{where}: type ssc:{t} is not supported")
        elif t != vt:
            out.append(f"{where}: type {t} in the SSD, {v.type} in the FMU")
        u = typed[0].get("unit")
        if u and v.unit and u != v.unit:
            out.append(f"{where}: unit {u!r} in the SSD, {v.unit!r} in the FMU")
    return out


def _read_experiment(root: ET.Element) -> SspExperiment:
    exp = SspExperiment()
    de = root.find(_q(SSD, "DefaultExperiment"))
    if de is not None:
        exp.start_time = float(de.get("startTime", 0.0))
        exp.stop_time = float(de.get("stopTime")) if de.get("stopTime") else None
        for fs in de.iter(_q(OSP, "FixedStepAlgorithm")):
            exp.step_size = float(fs.get("baseStepSize"))
    for run in root.iter(_q(UVMMS, "Run")):
        exp.algorithm = run.get("algorithm")
        exp.corrections = int(run.get("corrections")) if run.get("corrections") else None
        exp.record_interval = float(run.get("recordInterval")) if run.get("recordInterval") else None
        if exp.step_size is None and run.get("stepSize"):
            exp.step_size = float(run.get("stepSize"))
        exp.signals = [s.get("name") for s in run.iter(_q(UVMMS, "Signal"))]
    return exp
