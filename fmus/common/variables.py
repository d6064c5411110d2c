"""Declarative variable tables shared by the slaves (at run time) and the builder (which
writes units, output dependencies and InitialUnknowns into modelDescription.xml)."""
from __future__ import annotations

from dataclasses import dataclass, field

from .ports import PortDecl


@dataclass(frozen=True)
class Var:
    name: str
    causality: str  # "parameter" | "input" | "output"
    unit: str  # SI unit ("1" for dimensionless)
    description: str
    start: float = 0.0
    type: str = "Real"  # "Real" | "Integer"
    depends_on: tuple[str, ...] | None = field(default=None)  # outputs: inputs with direct feedthrough


class Table:
    """An ordered list of variables with named groups (contiguous slices); a group given a
    ``kind`` and a ``frame`` is a port (``fmus.common.ports``), named as the group."""

    def __init__(self):
        self.vars: list[Var] = []
        self.groups: dict[str, slice] = {}
        self.ports: dict[str, PortDecl] = {}

    def add(self, group: str, names, causality: str, unit, description: str, start=0.0, *,
            type: str = "Real", depends_on=None, kind: str | None = None, frame: str | None = None) -> None:
        """unit: one SI unit string for all, or one per name. kind, frame: the group is a
        port of that kind, in that frame (both or neither)."""
        if (kind is None) != (frame is None):
            raise ValueError(f"group {group}: a port needs both a kind and a frame")
        names = [names] if isinstance(names, str) else list(names)
        starts = list(start) if isinstance(start, (list, tuple)) else [start] * len(names)
        units = list(unit) if isinstance(unit, (list, tuple)) else [unit] * len(names)
        if not (len(starts) == len(units) == len(names)):
            raise ValueError(f"group {group}: {len(names)} names, {len(starts)} starts, {len(units)} units")
        lo = len(self.reals()) if type == "Real" else None
        for n, s, u in zip(names, starts, units):
            desc = description.format(name=n) if "{name}" in description else description
            self.vars.append(Var(n, causality, u, desc, float(s) if type == "Real" else int(s), type,
                                 None if depends_on is None else tuple(depends_on)))
        if type == "Real":
            self.groups[group] = slice(lo, lo + len(names))
        if kind is not None:
            if type != "Real":
                raise ValueError(f"group {group}: ports are Real groups")
            self.ports[group] = PortDecl(kind, frame)

    def reals(self) -> list[Var]:
        return [v for v in self.vars if v.type == "Real"]

    def names(self, group: str) -> list[str]:
        return [v.name for v in self.reals()[self.groups[group]]]

    def group_names(self, *groups: str) -> list[str]:
        out: list[str] = []
        for g in groups:
            out += self.names(g)
        return out


SYM3 = ("11", "12", "13", "22", "23", "33")  # upper triangle of a symmetric 3x3
SYM6 = tuple(f"{i}{j}" for i in range(1, 7) for j in range(i, 7))  # 21 entries of a symmetric 6x6


# per-element SI units of the spatial vectors ([angular; linear] / [moment; force])
TWIST = ("rad/s",) * 3 + ("m/s",) * 3
SPATIAL_ACC = ("rad/s2",) * 3 + ("m/s2",) * 3
WRENCH = ("N.m",) * 3 + ("N",) * 3
MA6 = tuple("kg.m2" if int(ij[1]) <= 3 else ("kg.m" if int(ij[0]) <= 3 else "kg") for ij in SYM6)


def per_second(units):
    """Units of the time rate of each unit (for the *_rate inputs)."""
    out = []
    for u in units:
        if u == "1":
            out.append("1/s")
        elif u.endswith("/s"):
            out.append(u[:-2] + "/s2")
        elif u.endswith("/s2"):
            out.append(u[:-3] + "/s3")
        else:
            out.append(u + "/s")
    return tuple(out)


_BASE = {"kg": {"kg": 1}, "m": {"m": 1}, "s": {"s": 1}, "rad": {"rad": 1}, "N": {"kg": 1, "m": 1, "s": -2}, "1": {}}


def base_units(unit: str) -> dict[str, int]:
    """SI base-unit exponents of a unit string like 'N.m/s', 'kg.m2', 'rad/s2', '1/s'."""
    num, *dens = unit.split("/")  # "N.m/rad/s": every part after a '/' divides
    exps: dict[str, int] = {}

    def acc(part, sign):
        for factor in part.split("."):
            if not factor or factor == "1":
                continue
            sym = factor.rstrip("0123456789")
            power = int(factor[len(sym):] or 1)
            if sym not in _BASE:
                raise ValueError(f"unknown unit symbol {sym!r} in {unit!r}")
            for b, e in _BASE[sym].items():
                exps[b] = exps.get(b, 0) + sign * power * e
    acc(num, 1)
    for den in dens:
        acc(den, -1)
    return {k: v for k, v in exps.items() if v}
