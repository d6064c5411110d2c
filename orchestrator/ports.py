"""Ports of an FMU and port-to-port connections, checked on kind, frame and size.

An FMU may declare groups of its variables as ports in its modelDescription's
``VendorAnnotations`` (``<Tool name="uvmms"><Ports format="uvmms-ports/1"><Port name kind
frame size unit variables/>``). A port connection is expanded to the scalar connections of
its serialisation (element i of the source to element i of the destination) after a check
that kind, frame and size agree (and the units element by element); a mismatch raises
``PortMismatch``, one line naming both ports. Generic: kinds and frames are compared as
the FMUs declare them; nothing here knows what they mean.
"""
from __future__ import annotations

import functools
import os
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass
from pathlib import Path

from .system import Connection

TOOL = "uvmms"
FORMAT = "uvmms-ports/1"


class PortMismatch(ValueError):
    """A port connection whose ends disagree (kind, frame, size, unit or causality)."""


@dataclass(frozen=True)
class Port:
    """A declared port: name, causality (input / output), kind, frame, per-element units and
    its scalar variables in order."""

    name: str
    causality: str
    kind: str
    frame: str
    units: tuple[str, ...]
    variables: tuple[str, ...]

    @property
    def size(self) -> int:
        return len(self.variables)

    def describe(self) -> str:
        return f"{self.kind}, {self.frame}, {self.size}"


def parse_ports(xml: bytes | str, where: str = "modelDescription.xml") -> dict[str, Port]:
    """Port name -> Port from a modelDescription's text ({} without a port annotation).
    ValueError naming ``where`` and the port for a malformed declaration."""
    root = ET.fromstring(xml)
    out: dict[str, Port] = {}
    tools = [t for t in root.findall("VendorAnnotations/Tool") if t.get("name") == TOOL]
    tools += [a for a in root.findall("Annotations/Annotation") if a.get("type") == "org.uvmms"]  # FMI 3.0
    for tool in tools:
        for pe in tool.findall("Ports"):
            if pe.get("format") != FORMAT:
                raise ValueError(f"{where}: port annotation format {pe.get('format')!r}; expected {FORMAT!r}")
            for p in pe.findall("Port"):
                name = p.get("name")
                names = tuple((p.get("variables") or "").split())
                units = tuple((p.get("unit") or "").split())
                if len(units) == 1:
                    units = units * len(names)
                try:
                    size = int(p.get("size", ""))
                except ValueError:
                    size = -1
                if not names or size != len(names) or len(units) != len(names) or not p.get("kind") \
                        or not p.get("frame"):
                    raise ValueError(f"{where}: port {name!r}: expected kind, frame, size = the number of variables "
                                     f"and one unit or one per variable (got size {p.get('size')!r}, "
                                     f"{len(names)} variables, {len(units)} units)")
                out[name] = Port(name, p.get("causality", ""), p.get("kind"), p.get("frame"), units, names)
    return out


def fmu_ports(path) -> dict[str, Port]:
    """The ports an FMU file declares, read once per (file, size, mtime)."""
    st = os.stat(path)
    return _fmu_ports(os.path.realpath(path), st.st_size, st.st_mtime_ns)


@functools.lru_cache(maxsize=256)
def _fmu_ports(path: str, size: int, mtime_ns: int) -> dict[str, Port]:
    with zipfile.ZipFile(path) as z:
        return parse_ports(z.read("modelDescription.xml"), f"{Path(path).name}: modelDescription.xml")


def check(src_unit: str, src: Port, dst_unit: str, dst: Port) -> None:
    """PortMismatch (one line, naming both ports) unless ``src`` (an output) can feed ``dst``
    (an input): same kind, frame, size and units."""
    a, b = f"{src_unit}.{src.name} ({src.describe()})", f"{dst_unit}.{dst.name} ({dst.describe()})"

    def bad(what):
        raise PortMismatch(f"cannot connect {a} to {b}: {what}")

    if src.causality != "output" or dst.causality != "input":
        bad(f"expected an output to an input, got {src.causality} to {dst.causality}")
    if src.kind != dst.kind:
        bad(f"kinds differ ({src.kind} vs {dst.kind})")
    if src.frame != dst.frame:
        bad(f"frames differ ({src.frame} vs {dst.frame})")
    if src.size != dst.size:
        bad(f"sizes differ ({src.size} vs {dst.size})")
    for i, (u, v) in enumerate(zip(src.units, dst.units)):
        if u != v:
            bad(f"units of element {i + 1} differ ({u} vs {v})")


class PortBoard:
    """The ports of a system's units (name -> FMU path) and the connections between them.

    ``connect(src, "vA1", dst, "vA")`` checks the two ports and returns the scalar
    connections. A unit whose FMU declares no ports (a user's FMU) has the ports
    ``expected`` gives it (those of the unit it stands in for), if any; else it is taken as
    serialising a port of the same name as its peer does (the same scalar names). Either
    way its FMU's variables are checked by the system's connector check, not here."""

    def __init__(self, fmus: dict[str, str | Path], expected: dict[str, dict[str, Port]] | None = None):
        self._paths = dict(fmus)
        self._expected = dict(expected or {})
        self._ports: dict[str, dict[str, Port]] = {}

    def path(self, unit: str) -> Path:
        return Path(self._paths[unit])

    def ports(self, unit: str) -> dict[str, Port]:
        if unit not in self._ports:
            if unit not in self._paths:
                raise KeyError(f"no unit {unit!r} (units: {', '.join(self._paths)})")
            self._ports[unit] = fmu_ports(self._paths[unit]) or self._expected.get(unit, {})
        return self._ports[unit]

    def port(self, unit: str, name: str) -> Port | None:
        """The declared port, None if the unit declares none at all; PortMismatch if the unit
        declares ports but not this one."""
        ports = self.ports(unit)
        if not ports:
            return None
        if name not in ports:
            raise PortMismatch(f"unit {unit!r} has no port {name!r} (its ports: {', '.join(ports)})")
        return ports[name]

    def connect(self, src_unit: str, src_port: str, dst_unit: str, dst_port: str) -> list[Connection]:
        src, dst = self.port(src_unit, src_port), self.port(dst_unit, dst_port)
        if src is None and dst is None:
            raise PortMismatch(f"cannot connect {src_unit}.{src_port} to {dst_unit}.{dst_port}: neither unit "
                               "declares ports")
        if src is None or dst is None:
            known, unknown = (src, f"{src_unit}.{src_port}") if dst is None else (dst, f"{dst_unit}.{dst_port}")
            if src_port != dst_port:
                raise PortMismatch(f"cannot connect {src_unit}.{src_port} to {dst_unit}.{dst_port}: {unknown} is "
                                   "not declared (its FMU has no ports), and the port names differ")
            names = known.variables
            return [Connection(src_unit, n, dst_unit, n) for n in names]
        check(src_unit, src, dst_unit, dst)
        return [Connection(src_unit, a, dst_unit, b) for a, b in zip(src.variables, dst.variables)]
