"""System structure: components (FMUs with parameter values) and connections between
their variables, validated before anything runs. Written to and read from SSP 1.0
System Structure Description files (``ssp.py``)."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path


@dataclass
class Component:
    name: str
    fmu: str  # path to the .fmu
    parameters: dict = field(default_factory=dict)  # variable name -> start value


@dataclass(frozen=True)
class Connection:
    src: str  # component
    src_var: str
    dst: str
    dst_var: str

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
        """Every problem, one line each: unknown components or variables, wrong causality,
        unit mismatch, an input fed twice, unknown parameters."""
        from fmpy import read_model_description

        problems: list[str] = []
        mds = {}
        names = [c.name for c in self.components]
        for c in self.components:
            if names.count(c.name) > 1:
                problems.append(f"component {c.name!r} is defined {names.count(c.name)} times")
            if not Path(c.fmu).is_file():
                problems.append(f"component {c.name!r}: FMU file {c.fmu} does not exist")
                continue
            md = read_model_description(c.fmu)
            mds[c.name] = {v.name: v for v in md.modelVariables}
            for p in c.parameters:
                v = mds[c.name].get(p)
                if v is None:
                    problems.append(f"component {c.name!r}: parameter {p!r} does not exist")
                elif v.causality not in ("parameter", "input"):
                    problems.append(f"component {c.name!r}: {p!r} has causality {v.causality}, not parameter")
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
                    problems.append(f"{where}: type {sv.type} -> {dv.type}")
                elif (sv.unit or "") != (dv.unit or ""):
                    problems.append(f"{where}: unit {sv.unit!r} -> {dv.unit!r}")
            key = (con.dst, con.dst_var)
            if key in fed:
                problems.append(f"{where}: input {con.dst}.{con.dst_var} is already fed by {fed[key]}")
            fed[key] = con
        return problems
