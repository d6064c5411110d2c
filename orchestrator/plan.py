"""The exchange plan: which values move between which units, in which order, made once
before a run from the units' declared dependencies (``orchestrator.unit``'s protocol).
Algorithms (``orchestrator.algorithms``) work on it and on the units, nothing else.

Levels. Every connected output gets a level: 0 if it depends on no connected input, else
1 + the highest level of the outputs feeding its dependencies. A *sweep* at a
communication point reads level-0 outputs, passes them on, reads level-1 outputs, and so
on: with an acyclic graph between variables one sweep makes every input consistent with
every output at that instant. Each output is read as late as its consumers allow (at
stage max(level, lowest level of the outputs depending on it - 1)), so the outputs of one
unit are read together: one evaluation per unit and sweep. A cycle (an algebraic loop)
is reported in ``loops`` and that edge is fed from the previous step instead.

What an algorithm uses (all public):
  cv, cs            the connection vectors: per connection its value (cv: Real, Integer,
                    Enumeration and Boolean as float64; cs: String objects)
  sweep()           the dependency-ordered exchange: every input consistent at this point
  set_inputs(), get_outputs()
                    every connected input set from cv; every connected output read into
                    cv (Jacobi's exchange: outputs of the previous step)
  coupled, others   indices (into the units) of the coupled units (joined by interpolated
                    inputs and able to save their state) and of all the others
  held              names of units that would be coupled but cannot save their state
  coupled_sweep()   the sweep restricted to the interpolated connections among the coupled units
  set_rates(r)      the slopes r (one per connection, like cv) into the rate inputs of
                    the coupled units: a companion Real input "<name>_rate", or the input
                    derivative of a unit that can interpolate its inputs
  stages, coupled_stages, rate_ports
                    the transfers themselves (``Port``: unit, transfer, connections), per stage
  levels, loops     the deepest level; the outputs whose edge was cut (algebraic loops)
"""
from __future__ import annotations

import numpy as np

from .unit import type_of


class Port:
    """A transfer of one unit together with the connection indices it serves: ``get``
    ports read the unit's outputs into ``store`` (cv or cs) at ``conns``, ``set`` ports
    write ``store[conns]`` into the unit's inputs."""

    __slots__ = ("comp", "unit", "transfer", "conns", "store", "pos", "at", "src")

    def __init__(self, comp: int, unit, transfer, conns, store=None, pos=None):
        self.comp, self.unit, self.transfer = comp, unit, transfer
        self.conns = np.asarray(conns)  # connection index per element
        self.store = store  # the connection vector of its type: cv (numbers) or cs (strings)
        self.pos = pos  # get ports: element of the transfer per connection
        # the same indices as slices where they are a consecutive run (a slice copies
        # without the fancy-indexing machinery; the exchange runs tens of times a step)
        self.at = _as_slice(self.conns)
        self.src = None if pos is None else _as_slice(pos)

    def get(self) -> None:
        self.store[self.at] = self.unit.get(self.transfer)[self.src]

    def set(self) -> None:
        self.transfer.values[:] = self.store[self.at]
        self.unit.set(self.transfer)


def _as_slice(idx: np.ndarray):
    """``idx`` as the equivalent slice if it is a run of consecutive increasing integers, else itself."""
    idx = np.asarray(idx)
    if idx.size and np.array_equal(idx, np.arange(idx[0], idx[0] + idx.size)):
        return slice(int(idx[0]), int(idx[0]) + idx.size)
    return idx


class ExchangePlan:
    """``ExchangePlan(units, connections)``: the plan of ``units`` (Unit protocol; a
    connection names them by ``unit.name``) joined by ``connections`` (src, src_var, dst,
    dst_var)."""

    def __init__(self, units: list, connections: list):
        self.units, self.connections = list(units), list(connections)
        self.index = {u.name: i for i, u in enumerate(self.units)}
        self.loops: list[str] = []
        self._levels()
        self._stages()
        self._coupling()

    # -- levels and stages -------------------------------------------------------------------
    def _levels(self) -> None:
        cons = self.connections
        self._feeding = {(c.dst, c.dst_var): i for i, c in enumerate(cons)}  # (comp, input) -> connection
        deps = {}  # (comp, output var) -> list of (comp, input var)
        for u in self.units:
            inputs = [(u.name, n) for n, v in u.variables.items() if v.causality == "input"]
            for out, ds in u.dependencies.items():
                deps[(u.name, out)] = inputs if ds is None else [(u.name, d) for d in ds]
        self._deps, self._level, self._visiting = deps, {}, set()
        self._src_level = np.array([self._lev((c.src, c.src_var)) for c in cons], dtype=int)
        self.levels = self.max_level = int(self._src_level.max()) if len(cons) else 0

    def _lev(self, key) -> int:
        if key in self._level:
            return self._level[key]
        if key in self._visiting:  # algebraic loop: cut this edge (fed from the previous step)
            self.loops.append(f"{key[0]}.{key[1]}")
            return -1
        self._visiting.add(key)
        best = 0
        for d in self._deps.get(key, []):
            ci = self._feeding.get(d)
            if ci is not None:
                c = self.connections[ci]
                best = max(best, self._lev((c.src, c.src_var)) + 1)
        self._visiting.discard(key)
        self._level[key] = best
        return best

    def _stages(self) -> None:
        cons, src_level = self.connections, self._src_level
        self.cv = np.zeros(len(cons))  # Real, Integer, Enumeration, Boolean connections
        self.cs = np.full(len(cons), "", dtype=object)  # String connections
        # Read every output as late as its consumers allow (fewer output evaluations per
        # sweep): stage = max(level, (lowest level of the outputs that depend on it) - 1).
        dependents: dict = {}  # (comp, input var) -> levels of that comp's outputs depending on it
        for (comp, out), ds in self._deps.items():
            if not ds:
                continue
            lv = self._lev((comp, out))  # also of outputs no connection reads (an unvisited one is not level 0)
            for d in ds:
                dependents.setdefault(d, []).append(lv)
        need = {}
        for c in cons:
            lv = dependents.get((c.dst, c.dst_var))
            n = min(lv) if lv else self.max_level + 1
            key = (c.src, c.src_var)
            need[key] = min(need.get(key, n), n)
        stage = np.array([max(src_level[i], need[(c.src, c.src_var)] - 1) for i, c in enumerate(cons)], dtype=int)
        self.n_stages = int(stage.max()) + 1 if len(cons) else 0
        self.get_stages: list[list[Port]] = []
        self.set_stages: list[list[Port]] = []
        for L in range(self.n_stages):
            gets, sets = [], []
            for comp, u in enumerate(self.units):
                gets += self._ports(comp, [i for i, c in enumerate(cons) if c.src == u.name and stage[i] == L], "get")
                sets += self._ports(comp, [i for i, c in enumerate(cons) if c.dst == u.name and stage[i] == L], "set")
            self.get_stages.append(gets)
            self.set_stages.append(sets)
        self.stages = list(zip(self.get_stages, self.set_stages))
        self.all_sets = [p for st in self.set_stages for p in st]
        self.all_gets = [p for st in self.get_stages for p in st]

    def _ports(self, comp: int, ids: list[int], side: str) -> list[Port]:
        """The transfers of unit ``comp`` serving connections ``ids``: one per variable type.
        get: the distinct source variables (sorted), each read once; set: one destination
        variable per connection, in the order of ``ids``."""
        if not ids:
            return []
        cons, u = self.connections, self.units[comp]
        var_of = (lambda i: cons[i].src_var) if side == "get" else (lambda i: cons[i].dst_var)
        by_type: dict[str, list[int]] = {}
        for i in ids:
            by_type.setdefault(type_of(u, var_of(i)), []).append(i)
        ports = []
        for vtype, tids in by_type.items():
            store = self.cs if vtype == "String" else self.cv
            if side == "get":
                names = sorted({var_of(i) for i in tids})
                pos = {v: j for j, v in enumerate(names)}
                ports.append(Port(comp, u, u.transfer(names), np.array(tids), store,
                                  np.array([pos[var_of(i)] for i in tids])))
            else:
                ports.append(Port(comp, u, u.transfer([var_of(i) for i in tids]), np.array(tids), store))
        return ports

    # -- the coupled units -------------------------------------------------------------------
    def _rate_kind(self, c) -> str | None:
        """How the slope of connection ``c`` over a step reaches its Real input: "companion"
        (an input "<name>_rate"), "derivative" (the unit interpolates its inputs), or None."""
        u = self.units[self.index[c.dst]]
        if getattr(c, "held", False) or u.variables[c.dst_var].type != "Real":
            return None
        rate = u.variables.get(f"{c.dst_var}_rate")
        if rate is not None and rate.type == "Real" and rate.causality == "input":
            return "companion"
        return "derivative" if u.capabilities.can_interpolate_inputs else None

    def _coupling(self) -> None:
        # The coupled units (sources or destinations of interpolated inputs, less those that
        # cannot save and restore their state: held) and, per stage, the transfers
        # restricted to the interpolated connections among them: the predictor-corrector
        # iterates on these only, with every other input held (sampled data: controller
        # outputs keep their value from t over the whole step, as in the monolithic run).
        cons, index = self.connections, self.index
        rate_kind = {i: self._rate_kind(c) for i, c in enumerate(cons)}
        rated = [i for i, k in rate_kind.items() if k]
        candidates = sorted({index[cons[i].src] for i in rated} | {index[cons[i].dst] for i in rated})
        held = [i for i in candidates if not self.units[i].capabilities.can_get_set_state]
        self.held = [self.units[i].name for i in held]
        coupled_conns = {i for i in rated if index[cons[i].src] not in held and index[cons[i].dst] not in held}
        coupled_units = {index[cons[i].src] for i in coupled_conns} | {index[cons[i].dst] for i in coupled_conns}
        self.rate_ports: list[Port] = []
        for comp, u in enumerate(self.units):
            ids = [i for i in sorted(coupled_conns) if cons[i].dst == u.name and rate_kind[i] == "companion"]
            if ids:
                self.rate_ports.append(Port(comp, u, u.transfer([f"{cons[i].dst_var}_rate" for i in ids]),
                                            np.array(ids)))
            ids = [i for i in sorted(coupled_conns) if cons[i].dst == u.name and rate_kind[i] == "derivative"]
            if ids:
                self.rate_ports.append(Port(comp, u, u.derivative_transfer([cons[i].dst_var for i in ids]),
                                            np.array(ids)))
        self.coupled = sorted(coupled_units)
        self.others = [i for i in range(len(self.units)) if i not in coupled_units]
        self.coupled_stages = []
        for gets_L, sets_L in self.stages:
            gets = [q for p in gets_L for q in self._ports(p.comp, [int(c) for c in p.conns if int(c) in coupled_conns],
                                                           "get")]
            sets = [q for p in sets_L for q in self._ports(p.comp, [int(c) for c in p.conns if int(c) in coupled_conns],
                                                           "set")]
            self.coupled_stages.append((gets, sets))

    # -- the exchange ------------------------------------------------------------------------
    def sweep(self) -> None:
        """Dependency-ordered exchange at the current communication point."""
        for gets, sets in self.stages:
            for p in gets:
                p.get()
            for p in sets:
                p.set()

    def coupled_sweep(self) -> None:
        """The sweep restricted to the interpolated connections among the coupled units."""
        for gets, sets in self.coupled_stages:
            for p in gets:
                p.get()
            for p in sets:
                p.set()

    def set_inputs(self) -> None:
        """Every connected input from the connection vectors (their current values)."""
        for p in self.all_sets:
            p.set()

    def get_outputs(self) -> None:
        """Every connected output into the connection vectors."""
        for p in self.all_gets:
            p.get()

    def set_rates(self, rates: np.ndarray) -> None:
        """The slopes ``rates`` (per connection) into the rate inputs of the coupled units."""
        for p in self.rate_ports:
            np.take(rates, p.conns, out=p.transfer.values)
            p.unit.set(p.transfer)
