"""System structure: components (FMUs or in-process units, with parameter values) and
connections between their variables, validated before anything runs. Written to and
read from SSP 1.0 System Structure Description files (``ssp.py``; FMUs only)."""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from .fmu_files import model_description, variables
from .values import TYPES, start_value_problem


@dataclass
class Component:
    """A unit of the system: an FMU file (``fmu``), or an in-process unit (``unit``: a
    factory, ``unit(name)`` -> a Unit (``orchestrator.unit``), with the variables its units
    have as ``unit.variables``, so that the system is checked before anything is made;
    an ``orchestrator.inprocess.PythonUnit`` subclass is one)."""

    name: str
    fmu: str = ""  # path to the .fmu
    parameters: dict = field(default_factory=dict)  # variable name -> start value
    unit: object = None  # an in-process unit's factory (then no fmu)

    def __post_init__(self):
        if self.unit is not None and self.fmu:
            raise ValueError(f"component {self.name!r}: give an FMU file or an in-process unit, not both")


def component_variables(c: Component) -> dict:
    """name -> variable (type, causality, unit) of component ``c``: its FMU's, or its
    in-process unit's declared ones."""
    return dict(c.unit.variables) if c.unit is not None else variables(c.fmu)


@dataclass(frozen=True)
class Connection:
    src: str  # component
    src_var: str
    dst: str
    dst_var: str
    # sampled data: the source's value at t is held over the step, never interpolated (an
    # open-loop input such as a step; the coupling algorithms give it no rate)
    held: bool = False

    def __str__(self):
        return f"{self.src}.{self.src_var} -> {self.dst}.{self.dst_var}"


@dataclass
class SystemStructure:
    name: str
    components: list[Component]
    connections: list[Connection]

    def component(self, name: str) -> Component:
        for c in self.components:
            if c.name == name:
                return c
        raise KeyError(f"no component {name!r}; have {[c.name for c in self.components]}")

    def validate(self) -> list[str]:
        """Every problem, one line each: FMUs that are not FMI 2.0 co-simulation FMUs,
        unknown components or variables, wrong causality, type mismatch, unit mismatch, an
        input fed twice, unknown parameters or start values of the wrong type, pythonfmu
        FMUs that cannot share one process, an FMU instantiated twice that allows one
        instance per process."""
        problems: list[str] = []
        mds = {}
        names = [c.name for c in self.components]
        once: dict[str, list[str]] = {}  # FMU file -> components, for canBeInstantiatedOnlyOncePerProcess
        for c in self.components:
            if names.count(c.name) > 1:
                problems.append(f"component {c.name!r} is defined {names.count(c.name)} times")
            if c.unit is not None:
                declared = getattr(c.unit, "variables", None)
                if not isinstance(declared, Mapping):
                    problems.append(f"component {c.name!r}: in-process unit {c.unit!r} declares no variables "
                                    "(expected a mapping name -> Variable as its 'variables')")
                    continue
                mds[c.name] = dict(declared)
            elif not Path(c.fmu).is_file():
                problems.append(f"component {c.name!r}: FMU file {c.fmu} does not exist")
                continue
            else:
                kind = _fmu_kind_problem(c)
                if kind:
                    problems.append(kind)
                    continue
                if model_description(c.fmu).coSimulation.canBeInstantiatedOnlyOncePerProcess:
                    once.setdefault(str(Path(c.fmu).resolve()), []).append(c.name)
                mds[c.name] = variables(c.fmu)
            for p, value in c.parameters.items():
                v = mds[c.name].get(p)
                if v is None:
                    problems.append(f"component {c.name!r}: parameter {p!r} does not exist")
                elif v.causality not in ("parameter", "input"):
                    problems.append(f"component {c.name!r}: {p!r} has causality {v.causality}, not parameter")
                elif why := start_value_problem(v.type, value):
                    problems.append(f"component {c.name!r}: parameter {p!r} ({v.type}): {why}")
        for fmu, comps in once.items():
            if len(comps) > 1:
                problems.append(f"components {', '.join(map(repr, comps))} are instances of {Path(fmu).name}, which "
                                "can be instantiated only once per process (canBeInstantiatedOnlyOncePerProcess)")
        problems += _pythonfmu_problems([c for c in self.components if c.name in mds and c.unit is None])
        fed: dict[tuple[str, str], Connection] = {}
        for i, con in enumerate(self.connections, 1):
            where = f"connection {i} ({con})"
            s = mds.get(con.src)
            d = mds.get(con.dst)
            if con.src not in names:
                problems.append(f"{where}: no component {con.src!r}")
            if con.dst not in names:
                problems.append(f"{where}: no component {con.dst!r}")
            if s is None or d is None:
                continue
            sv, dv = s.get(con.src_var), d.get(con.dst_var)
            if sv is None:
                problems.append(f"{where}: {con.src}.{con.src_var} does not exist")
            elif sv.causality != "output":
                problems.append(f"{where}: {con.src}.{con.src_var} has causality {sv.causality}, expected output")
            if dv is None:
                problems.append(f"{where}: {con.dst}.{con.dst_var} does not exist")
            elif dv.causality != "input":
                problems.append(f"{where}: {con.dst}.{con.dst_var} has causality {dv.causality}, expected input")
            if sv is not None and dv is not None:
                if sv.type != dv.type:
                    problems.append(f"{where}: type mismatch: output {con.src}.{con.src_var} is {sv.type}, "
                                    f"input {con.dst}.{con.dst_var} is {dv.type}")
                elif sv.type not in TYPES:
                    problems.append(f"{where}: variables of type {sv.type} cannot be connected "
                                    f"(only {', '.join(TYPES)})")
                elif sv.unit and dv.unit and sv.unit != dv.unit:
                    # a variable without a unit (pythonfmu cannot declare one) is taken as
                    # unspecified and matches; two declared units must be the same
                    problems.append(f"{where}: unit {sv.unit!r} -> {dv.unit!r}")
            key = (con.dst, con.dst_var)
            if key in fed:
                problems.append(f"{where}: input {con.dst}.{con.dst_var} is already fed by {fed[key]}")
            fed[key] = con
        return problems


def _fmu_kind_problem(c: Component) -> str | None:
    """Why component ``c``'s FMU cannot run in the orchestrator (not FMI 2.0, no
    co-simulation interface, unreadable), or None."""
    try:
        md = model_description(c.fmu)
    except Exception as exc:  # fmpy's message names what is wrong
        return f"component {c.name!r}: {c.fmu} is not a readable FMU ({exc})"
    if md.fmiVersion not in ("2.0", "3.0"):
        return (f"component {c.name!r}: {Path(c.fmu).name} is an FMI {md.fmiVersion} FMU; FMI 2.0 and 3.0 are "
                "supported")
    if md.coSimulation is None:
        return (f"component {c.name!r}: {Path(c.fmu).name} is a model-exchange FMU without a co-simulation "
                "interface (no <CoSimulation> in its modelDescription.xml); the orchestrator runs co-simulation FMUs")
    return None


def _pythonfmu_problems(components: list[Component]) -> list[str]:
    """pythonfmu FMUs in one process: two different FMUs whose slave scripts have the same
    module name silently share one class (the first one loaded), and FMUs built with
    different versions of one of pythonfmu or pythonfmu3 cannot be loaded together (a
    pythonfmu FMU beside a pythonfmu3 one can: measured, fmus/common/slave3.py)."""
    import zipfile

    problems: list[str] = []
    modules: dict[str, tuple[str, str]] = {}  # module -> (component, guid)
    versions: dict[str, list[str]] = {}
    for c in components:
        md = model_description(c.fmu)
        tool = md.generationTool or ""
        if not tool.startswith("PythonFMU"):
            continue
        versions.setdefault((tool.split()[0].lower(), tool.split()[-1]), []).append(c.name)
        try:
            with zipfile.ZipFile(c.fmu) as z:
                module = z.read("resources/slavemodule.txt").decode().strip()
        except (KeyError, zipfile.BadZipFile):
            continue
        seen = modules.get(module)
        if seen is not None and seen[1] != md.guid:
            problems.append(f"components {seen[0]!r} and {c.name!r} are different pythonfmu FMUs with the same "
                            f"slave module name {module!r}: in one process both would run {seen[0]!r}'s class; "
                            "rename one script")
        modules.setdefault(module, (c.name, md.guid))
    for pkg in sorted({p for p, _ in versions}):
        mine = {v: n for (p, v), n in versions.items() if p == pkg}
        if len(mine) > 1:
            shown = {"pythonfmu": "PythonFMU", "pythonfmu3": "PythonFMU3"}.get(pkg, pkg)
            detail = "; ".join(f"{shown} {v}: {', '.join(n)}" for v, n in sorted(mine.items()))
            problems.append(f"FMUs built with different {pkg} versions cannot share one process ({detail})")
    return problems


class ConnectorMismatch(ValueError):
    """A user's FMU put in place of one of ours lacks connectors the system uses."""

    def __init__(self, problems: list[str]):
        self.problems = list(problems)
        super().__init__("replacement units do not fit:\n  " + "\n  ".join(self.problems))


def replacement_problems(system: SystemStructure, name: str) -> list[str]:
    """The connectors that component ``name``'s FMU (a user's, put in place of ours) must
    have: every variable the system's connections use, with the causality they need and
    the type and unit of the variable at the other end (a variable without a unit is
    unspecified and matches any). One line per problem, naming the connector."""
    comp = system.component(name)
    try:
        new = component_variables(comp)
    except Exception as exc:
        return [f"unit {name!r}: {comp.fmu} is not a readable FMU ({exc})"]
    peers: dict[str, dict] = {}
    problems = []
    where = f"unit {name!r} ({Path(comp.fmu).name})"
    for con in system.connections:
        for cname, var, caus, pc, pv in ((con.dst, con.dst_var, "input", con.src, con.src_var),
                                         (con.src, con.src_var, "output", con.dst, con.dst_var)):
            if cname != name:
                continue
            if pc not in peers:
                peers[pc] = component_variables(system.component(pc))
            peer = peers[pc].get(pv)
            unit = (peer.unit or "") if peer is not None else ""
            desc = f"connector {var!r} ({caus}{', ' + unit if unit else ''}; connected to {pc}.{pv})"
            v = new.get(var)
            if v is None:
                problems.append(f"{where}: {desc} is missing")
            elif v.causality != caus:
                problems.append(f"{where}: {desc} has causality {v.causality}, expected {caus}")
            elif peer is not None and v.type != peer.type:
                problems.append(f"{where}: {desc} has type {v.type}, expected {peer.type}")
            elif unit and v.unit and v.unit != unit:
                problems.append(f"{where}: {desc} has unit {v.unit!r}, expected {unit!r}")
    return problems
