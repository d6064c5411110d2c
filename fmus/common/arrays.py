"""The FMI 3.0 array layout of a unit's variable table, free of any binding.

FMI 2.0 has scalars only: a twist is ``nu_1`` ... ``nu_6``, a damping matrix ``D_l_11`` ...
``D_l_66``. FMI 3.0 has arrays; this module says which scalars of a table become one
array variable (``arrays``), so the FMI 3.0 binding (``slave3.py``), the build (the
modelDescription's annotation of the element names, the terminals) and the tests read one
table:

* a table group of two or more Reals (a port, a vector: ``nu``, ``Ma1``, ``T_1``) is one
  array named as the group, in the group's order;
* a run of consecutive one-Real groups of one causality whose names share a stem and end
  in ``_<digits>`` (``d_0_11`` ... ``d_0_33``, ``r_g0_1`` ... ``r_g0_3``) is one array named
  by the stem; two-digit indices ``ij`` that fill an n x n grid in row-major order make an
  n x n matrix (FMI 3.0 arrays are row-major), any other run a vector (the upper triangle
  of a symmetric matrix, ``I_g0_11 12 13 22 23 33``, stays the packed vector it is in 2.0);
* every other variable stays a scalar under its FMI 2.0 name.

An array's unit is its elements' unit where they share one; the spatial vectors mix
rad/s and m/s (``TWIST``), the 6x6 M_a kg, kg.m and kg.m2: such an array declares no unit
attribute and lists its elements' units in its description (and the annotation keeps each
element's FMI 2.0 name, from which its unit follows).
"""
from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass

_STEM = re.compile(r"^(.+)_(\d+)$")


@dataclass(frozen=True)
class ArrayVar:
    """One FMI 3.0 variable of a unit: ``names`` (its elements' FMI 2.0 names, in order),
    ``first`` (the buffer index of its first element; elements are consecutive Reals),
    ``dims`` (() for a scalar, (n,) or (n, n))."""

    name: str
    names: tuple[str, ...]
    first: int
    dims: tuple[int, ...]
    causality: str
    unit: str | None  # None: the elements' units differ (listed in the description)
    units: tuple[str, ...]
    description: str

    @property
    def size(self) -> int:
        return len(self.names)

    @property
    def index(self) -> slice:
        return slice(self.first, self.first + len(self.names))


def _matrix_dims(indices: list[str]) -> tuple[int, ...]:
    n = math.isqrt(len(indices))
    if n >= 2 and n * n == len(indices) and n <= 9 and \
            indices == [f"{i}{j}" for i in range(1, n + 1) for j in range(1, n + 1)]:
        return (n, n)
    return (len(indices),)


def _description(vs) -> str:
    descs = [v.description for v in vs]
    if len(set(descs)) == 1:
        text = descs[0]
    else:  # the common beginning ("added mass M_A about R, Fossen order, element ...")
        text = os.path.commonprefix(descs)
        text = re.sub(r"\s+\S*$", "", text) if not text.endswith(" ") else text
        text = text.strip().rstrip(",;:(").strip() or descs[0]
        text += f" ({vs[0].name} ... {vs[-1].name})"
    units = [v.unit for v in vs]
    if len(set(units)) > 1:
        text += " [" + " ".join(units) + "]"
    return text


def _make(name, vs, first, dims, causality) -> ArrayVar:
    units = tuple(v.unit for v in vs)
    return ArrayVar(name, tuple(v.name for v in vs), first, dims, causality,
                    units[0] if len(set(units)) == 1 else None, units, _description(vs))


def arrays(table) -> list[ArrayVar]:
    """The FMI 3.0 variables of ``table``'s Reals, in buffer order (see the module docstring)."""
    reals = table.reals()
    groups = sorted(((sl.start, sl.stop, g) for g, sl in table.groups.items() if sl.stop > sl.start))
    taken = {v.name for v in table.vars} | set(table.groups)
    out: list[ArrayVar] = []
    run: list[tuple[int, str]] = []  # (buffer index, index digits) of a run of one-Real groups

    def flush():
        if not run:
            return
        vs = [reals[i] for i, _ in run]
        stem = _STEM.match(vs[0].name).group(1)
        if len(run) >= 2 and stem not in taken:
            out.append(_make(stem, vs, run[0][0], _matrix_dims([d for _, d in run]), vs[0].causality))
        else:
            for i, _ in run:
                out.append(_make(reals[i].name, [reals[i]], i, (), reals[i].causality))
        run.clear()

    for lo, hi, g in groups:
        if hi - lo >= 2:
            flush()
            vs = reals[lo:hi]
            out.append(_make(g, vs, lo, (hi - lo,), vs[0].causality))
            continue
        v = reals[lo]
        m = _STEM.match(v.name)
        if m and run:
            prev = reals[run[-1][0]]
            pm = _STEM.match(prev.name)
            if pm.group(1) == m.group(1) and prev.causality == v.causality and run[-1][0] == lo - 1:
                run.append((lo, m.group(2)))
                continue
        flush()
        if m:
            run.append((lo, m.group(2)))
        else:
            out.append(_make(v.name, [v], lo, (), v.causality))
    flush()
    if sum(a.size for a in out) != len(reals) or any(a.first != b.first + b.size for b, a in zip(out, out[1:])):
        raise ValueError("FMI 3.0 layout: the table's groups do not cover its Reals once each, in order")
    names = [a.name for a in out]
    if len(set(names)) != len(names):
        raise ValueError(f"FMI 3.0 layout: duplicate variable names {sorted({n for n in names if names.count(n) > 1})}")
    return out
