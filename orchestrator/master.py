"""Master algorithms over FMUs: Jacobi, Gauss-Seidel and the default predictor-corrector.

Lifecycle (libcosim's): setup -> initialize -> step(k) for k = 0..n-1, time t = t0 + k*H
(an integer count, never accumulated). Observers are called after every step.

Exchange. The declared output dependencies (modelDescription ModelStructure) give every
output a level: 0 if it depends on no connected input, else 1 + the highest level of the
outputs feeding its dependencies. A *sweep* at a communication point reads level-0
outputs, passes them on, reads level-1 outputs, and so on: with an interface whose
outputs are all direct-feedthrough-free one way (e.g. inertia and bias up, motion down)
the graph is acyclic, so one sweep makes every input consistent with every output at
that instant. Each output is read as late as its consumers allow, at one stage (its level
counts every output of its consumer, read by a connection or not), so an output that does
not depend on an input set in between is read together with the others of its unit after
that input is set: one evaluation per unit and sweep. A cycle (an algebraic
loop, as in the naive wrench exchange) is reported, and that edge is fed from the
previous step instead.

Algorithms (classes behind one interface, registered in ``orchestrator.algorithms``;
inputs that come from other units):
  jacobi             one exchange per step: all inputs from the outputs of the previous
                     step, all units stepped, outputs read (explicit, first order).
  gauss-seidel       a dependency-ordered sweep at every communication point, then all
                     units stepped with the inputs held (first order in the coupling).
  predictor-corrector (default) the sweep at t, then on the coupled units only (those
                     joined by inputs that have a companion ``<name>_rate`` input (in this
                     project the plant units), or Real inputs of a unit that declares
                     canInterpolateInputs, which get the slope through
                     fmi2SetRealInputDerivatives instead): save their states; step them with the coupling
                     inputs extrapolated linearly from the last two points (predictor);
                     exchange the coupling quantities at t+H; restore; step again with the
                     inputs linear between t and t+H (corrector, ``corrections`` times).
                     All other inputs (controller outputs: sampled data) stay at their
                     value from t throughout, so the coupling values at t+H are left
                     limits, as in the monolithic run. Then the other units are stepped
                     once and a full sweep makes t+H consistent. Second order.
                     A unit that cannot save and restore its state
                     (canGetAndSetFMUstate="false") gets no state calls: it is *held*,
                     stepped once per step like the sampled-data units, and the
                     connections between it and the coupled units keep their value from t
                     over the step (first order in that coupling); the run says so once
                     (``Execution.notes``).

Variable types: Real, Integer, Enumeration and Boolean connections share one float64
vector ``cv`` (exact for 32-bit integers and booleans), String connections the object
vector ``cs``; every transfer moves the variables of one type of one unit. Only Real
inputs are interpolated. The step is fixed, so a unit that cannot handle a variable
communication step (canHandleVariableCommunicationStepSize="false") is served as it
asks; a step other than a unit's DefaultExperiment stepSize is reported in ``notes``.
"""
from __future__ import annotations

import gc
import signal
import threading
from dataclasses import dataclass

import numpy as np

from . import ALGORITHMS
from .algorithms import ALGORITHM_CLASSES
from .fmu import FmuInstance, UnitFailure
from .system import SystemStructure


class Interrupted(KeyboardInterrupt):
    """A run stopped by SIGINT (Ctrl-C) or SIGTERM, taken at a step boundary."""

    def __init__(self, signal_name: str, time: float | None = None):
        self.signal_name, self.time = signal_name, time
        super().__init__(f"{signal_name}" + (f" at t = {time:.6g} s" if time is not None else ""))


class deferred_signals:
    """``with deferred_signals() as received:`` SIGINT and SIGTERM are noted inside the
    block (their names appended to ``received``), not raised where they happen: a
    KeyboardInterrupt raised inside an FMU's own Python escapes its FMI call as a fatal
    error and destroys the instance, and one raised inside a library's import can be
    swallowed there (measured: lxml, imported by fmpy). The code in the block raises
    Interrupted at its safe points (step boundaries); a signal it did not act on is raised
    as the outermost block ends. Nested blocks share one list. Main thread only."""

    received: list[str] = []
    _depth = 0

    def __enter__(self) -> list[str]:
        self._previous = {}
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._previous[sig] = signal.signal(sig, self._note)
        deferred_signals._depth += 1
        return deferred_signals.received

    @staticmethod
    def _note(signum, _frame):
        deferred_signals.received.append(signal.Signals(signum).name)

    def __exit__(self, exc_type, exc, tb):
        deferred_signals._depth -= 1
        for sig, handler in self._previous.items():
            signal.signal(sig, handler if handler is not None else signal.SIG_DFL)
        if deferred_signals._depth == 0 and deferred_signals.received:
            name = deferred_signals.received[0]
            deferred_signals.received.clear()
            if exc_type is None:
                raise Interrupted(name)
        return False


class SimulationError(RuntimeError):
    """A run stopped: names the unit and the time; partial results were kept."""

    def __init__(self, message: str, unit: str | None = None, time: float | None = None):
        super().__init__(message)
        self.unit, self.time = unit, time


@dataclass
class _Port:
    """A transfer of one component together with the connection indices it serves."""

    comp: int
    transfer: object
    conns: np.ndarray  # connection index per element
    store: np.ndarray = None  # the connection vector of its type: cv (numbers) or cs (strings)
    pos: np.ndarray = None  # get ports: element of the transfer per connection

    def __post_init__(self):
        # the same indices as slices where they are a consecutive run (a slice copies
        # without the fancy-indexing machinery; the exchange runs tens of times a step)
        self.at = _as_slice(self.conns)
        self.src = None if self.pos is None else _as_slice(self.pos)


def _as_slice(idx: np.ndarray):
    """``idx`` as the equivalent slice if it is a run of consecutive increasing integers, else itself."""
    idx = np.asarray(idx)
    if idx.size and np.array_equal(idx, np.arange(idx[0], idx[0] + idx.size)):
        return slice(int(idx[0]), int(idx[0]) + idx.size)
    return idx


class Execution:
    """Runs a SystemStructure. Use as a context manager (FMUs are always freed)."""

    def __init__(self, system: SystemStructure, *, step_size: float, start_time: float = 0.0,
                 algorithm: str = "predictor-corrector", corrections: int = 1, observers=()):
        if algorithm not in ALGORITHMS or algorithm not in ALGORITHM_CLASSES:
            raise ValueError(f"Unknown algorithm {algorithm!r}. Must be one of {', '.join(ALGORITHMS)}.")
        if not step_size > 0:
            raise ValueError(f"step_size must be positive, got {step_size}")
        problems = system.validate()
        if problems:
            raise ValueError(f"system {system.name!r} is not valid:\n  " + "\n  ".join(problems))
        self.system = system
        self.H = float(step_size)
        self.t0 = float(start_time)
        self.algorithm = algorithm
        self.corrections = int(corrections)
        self.observers = list(observers)
        self.units: list[FmuInstance] = []
        self.k = 0
        self.loops: list[str] = []
        self.notes: list[str] = []  # what the run adapted or could not honour, said once
        self.held: list[str] = []  # units the predictor-corrector holds (no FMU state)

    # -- context -------------------------------------------------------------------------
    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def close(self):
        for u in self.units:
            u.close()
        self.units = []
        # The freed slaves are reference cycles inside the FMUs' Python; collect them now,
        # while their libraries are loaded (left to interpreter shutdown, about one run in
        # three ended in "corrupted double-linked list").
        gc.collect()
        for o in self.observers:
            close = getattr(o, "close", None)
            if close:
                close()

    @property
    def time(self) -> float:
        return self.t0 + self.k * self.H

    # -- setup -----------------------------------------------------------------------------
    def initialize(self, stop_time: float | None = None) -> None:
        try:
            self._initialize(stop_time)
        except UnitFailure as exc:  # instantiation or initialisation: named, with the unit's log
            raise SimulationError(str(exc), exc.unit, exc.time) from None

    def _initialize(self, stop_time: float | None) -> None:
        sysm = self.system
        for c in sysm.components:
            self.units.append(FmuInstance(c.name, c.fmu))
        self.index = {c.name: i for i, c in enumerate(sysm.components)}
        for c, u in zip(sysm.components, self.units):
            u.set_start_values(c.parameters)
            u.setup(self.t0, stop_time)
            u.enter_init()
        self._plan()
        self._step_notes()
        self.sweep()  # initial values propagated in initialization mode (as libcosim does)
        for u in self.units:
            u.exit_init()
        self.sweep()
        self.algo = ALGORITHM_CLASSES[self.algorithm](self)
        self.algo.initialize()
        for o in self.observers:
            o.start(self)
            o.observe(self)

    def _plan(self):
        """Levels of all connected outputs, and the transfers of every sweep stage."""
        cons = self.system.connections
        feeding = {}  # (comp, input var) -> connection index
        for i, c in enumerate(cons):
            feeding[(c.dst, c.dst_var)] = i
        deps = {}  # (comp, output var) -> list of (comp, input var)
        for c, u in zip(self.system.components, self.units):
            # FMI 2.0: an output whose dependencies are not given (no attribute, or not
            # listed in ModelStructure at all, as pythonfmu writes it) may depend on every input
            inputs = [(c.name, v.name) for v in u.md.modelVariables if v.causality == "input"]
            declared = {}
            for out in u.md.outputs:
                declared[out.variable.name] = (inputs if out.dependencies is None
                                               else [(c.name, d.name) for d in out.dependencies])
            for v in u.md.modelVariables:
                if v.causality == "output":
                    deps[(c.name, v.name)] = declared.get(v.name, inputs)
        level: dict = {}
        visiting = set()

        def lev(key):
            if key in level:
                return level[key]
            if key in visiting:  # algebraic loop: cut this edge (fed from the previous step)
                self.loops.append(f"{key[0]}.{key[1]}")
                return -1
            visiting.add(key)
            best = 0
            for d in deps.get(key, []):
                ci = feeding.get(d)
                if ci is not None:
                    src = (cons[ci].src, cons[ci].src_var)
                    best = max(best, lev(src) + 1)
            visiting.discard(key)
            level[key] = best
            return best

        self.cv = np.zeros(len(cons))  # Real, Integer, Enumeration, Boolean connections
        self.cs = np.full(len(cons), "", dtype=object)  # String connections
        src_level = np.array([lev((c.src, c.src_var)) for c in cons], dtype=int)
        self.max_level = int(src_level.max()) if len(cons) else 0
        # Read every output as late as its consumers allow (fewer output evaluations per
        # sweep): stage = max(level, (lowest level of the outputs that depend on it) - 1).
        dependents: dict = {}  # (comp, input var) -> levels of that comp's outputs depending on it
        for (comp, out), ds in deps.items():
            if not ds:
                continue
            lv = lev((comp, out))  # also of outputs no connection reads (an unvisited one is not level 0)
            for d in ds:
                dependents.setdefault(d, []).append(lv)
        need = {}
        for i, c in enumerate(cons):
            lv = dependents.get((c.dst, c.dst_var))
            n = min(lv) if lv else self.max_level + 1
            key = (c.src, c.src_var)
            need[key] = min(need.get(key, n), n)
        stage = np.array([max(src_level[i], need[(c.src, c.src_var)] - 1) for i, c in enumerate(cons)], dtype=int)
        self.n_stages = int(stage.max()) + 1 if len(cons) else 0
        self.get_stages: list[list[_Port]] = []
        self.set_stages: list[list[_Port]] = []
        for L in range(self.n_stages):
            gets, sets = [], []
            for ci_comp in range(len(self.units)):
                name = self.system.components[ci_comp].name
                gets += self._ports(ci_comp, [i for i, c in enumerate(cons) if c.src == name and stage[i] == L], "get")
                sets += self._ports(ci_comp, [i for i, c in enumerate(cons) if c.dst == name and stage[i] == L], "set")
            self.get_stages.append(gets)
            self.set_stages.append(sets)
        # interpolated inputs: Real inputs with a companion Real input "<name>_rate", or
        # Real inputs of a unit that can interpolate its inputs (fmi2SetRealInputDerivatives)
        rate_kind = {i: self._rate_kind(c) for i, c in enumerate(cons)}
        rated = [i for i, k in rate_kind.items() if k]
        # The coupled units (sources or destinations of interpolated inputs, less those that
        # cannot save and restore their state: held) and, per stage, the transfers
        # restricted to the interpolated connections among them: the predictor-corrector
        # iterates on these only, with every other input held (sampled data: controller
        # outputs keep their value from t over the whole step, as in the monolithic run).
        candidates = sorted({self.index[cons[i].src] for i in rated} | {self.index[cons[i].dst] for i in rated})
        held = [i for i in candidates if not self.units[i].can_get_set_state]
        self.held = [self.units[i].name for i in held]
        coupled_conns = {i for i in rated if self.index[cons[i].src] not in held and self.index[cons[i].dst] not in held}
        coupled_units = {self.index[cons[i].src] for i in coupled_conns} | {self.index[cons[i].dst] for i in coupled_conns}
        self.rate_ports: list[_Port] = []
        for ci_comp, u in enumerate(self.units):
            name = self.system.components[ci_comp].name
            ids = [i for i in sorted(coupled_conns) if cons[i].dst == name and rate_kind[i] == "companion"]
            if ids:
                self.rate_ports.append(_Port(ci_comp, u.transfer([f"{cons[i].dst_var}_rate" for i in ids]),
                                             np.array(ids)))
            ids = [i for i in sorted(coupled_conns) if cons[i].dst == name and rate_kind[i] == "derivative"]
            if ids:
                self.rate_ports.append(_Port(ci_comp, u.derivative_transfer([cons[i].dst_var for i in ids]),
                                             np.array(ids)))
        self.all_sets = [p for st in self.set_stages for p in st]
        self.all_gets = [p for st in self.get_stages for p in st]
        self.coupled = sorted(coupled_units)
        self.others = [i for i in range(len(self.units)) if i not in coupled_units]
        self.coupled_stages = []
        for L in range(self.n_stages):
            gets = [q for p in self.get_stages[L]
                    for q in self._ports(p.comp, [int(c) for c in p.conns if int(c) in coupled_conns], "get")]
            sets = [q for p in self.set_stages[L]
                    for q in self._ports(p.comp, [int(c) for c in p.conns if int(c) in coupled_conns], "set")]
            self.coupled_stages.append((gets, sets))

    def _ports(self, comp: int, ids: list[int], side: str) -> list[_Port]:
        """The transfers of unit ``comp`` serving connections ``ids``: one per variable type.
        get: the distinct source variables (sorted), each read once; set: one destination
        variable per connection, in the order of ``ids``."""
        if not ids:
            return []
        cons, u = self.system.connections, self.units[comp]
        var_of = (lambda i: cons[i].src_var) if side == "get" else (lambda i: cons[i].dst_var)
        by_type: dict[str, list[int]] = {}
        for i in ids:
            by_type.setdefault(u.type_of(var_of(i)), []).append(i)
        ports = []
        for vtype, tids in by_type.items():
            store = self.cs if vtype == "String" else self.cv
            if side == "get":
                names = sorted({var_of(i) for i in tids})
                pos = {v: j for j, v in enumerate(names)}
                ports.append(_Port(comp, u.transfer(names), np.array(tids), store,
                                   np.array([pos[var_of(i)] for i in tids])))
            else:
                ports.append(_Port(comp, u.transfer([var_of(i) for i in tids]), np.array(tids), store))
        return ports

    def _rate_kind(self, c) -> str | None:
        """How the slope of connection ``c`` over a step reaches its Real input: "companion"
        (an input "<name>_rate"), "derivative" (fmi2SetRealInputDerivatives), or None."""
        u = self.units[self.index[c.dst]]
        if u.variables[c.dst_var].type != "Real":
            return None
        rate = u.variables.get(f"{c.dst_var}_rate")
        if rate is not None and rate.type == "Real" and rate.causality == "input":
            return "companion"
        return "derivative" if u.md.coSimulation.canInterpolateInputs else None

    def _step_notes(self) -> None:
        """Said once per run: held units; units whose DefaultExperiment step differs."""
        if self.held and ALGORITHM_CLASSES[self.algorithm].uses_state:
            self.notes.append(
                f"predictor-corrector: {', '.join(map(repr, self.held))} cannot save and restore its state "
                "(canGetAndSetFMUstate false): held, i.e. stepped once per step with its coupling inputs from "
                "the start of the step, no state calls (first order in that coupling)")
        by_step: dict[float, list[str]] = {}
        for u in self.units:
            de = u.md.defaultExperiment
            h = float(de.stepSize) if de is not None and de.stepSize else None
            if h is not None and abs(h - self.H) > 1e-12 * self.H:
                by_step.setdefault(h, []).append(u.name)
        for h, names in sorted(by_step.items()):
            fixed = [n for n in names if not self.units[self.index[n]].md.coSimulation
                     .canHandleVariableCommunicationStepSize]
            whole = abs(self.H / h - round(self.H / h)) < 1e-9 and round(self.H / h) >= 1
            self.notes.append(f"DefaultExperiment stepSize {h:g} s of {', '.join(map(repr, names))}; this run steps "
                              f"at {self.H:g} s, {'a' if whole else 'not a'} whole multiple of it"
                              + (f" (a constant step, as {', '.join(map(repr, fixed))} requires: "
                                 "canHandleVariableCommunicationStepSize false)" if fixed else ""))

    # -- exchange ----------------------------------------------------------------------------
    def _get(self, p: _Port):
        vals = self.units[p.comp].get(p.transfer)
        p.store[p.at] = vals[p.src]

    def _set(self, p: _Port):
        p.transfer.values[:] = p.store[p.at]
        self.units[p.comp].set(p.transfer)

    def sweep(self) -> None:
        """Dependency-ordered exchange at the current communication point."""
        for L in range(self.n_stages):
            for p in self.get_stages[L]:
                self._get(p)
            for p in self.set_stages[L]:
                self._set(p)

    def coupled_sweep(self) -> None:
        """The sweep restricted to the interpolated connections among the coupled units."""
        for gets, sets in self.coupled_stages:
            for p in gets:
                self._get(p)
            for p in sets:
                self._set(p)

    def set_rates(self, rates: np.ndarray) -> None:
        """The slopes ``rates`` (per connection) into the rate inputs of the coupled units."""
        for p in self.rate_ports:
            np.take(rates, p.conns, out=p.transfer.values)
            self.units[p.comp].set(p.transfer)

    # -- stepping ----------------------------------------------------------------------------
    def step(self) -> None:
        """One step of the algorithm (``orchestrator.algorithms``), then the checks and observers."""
        try:
            self.algo.step(self.time, self.H)
        except UnitFailure as exc:
            raise SimulationError(str(exc), exc.unit, exc.time) from None
        self.k += 1
        if not np.all(np.isfinite(self.cv)):
            bad = [str(self.system.connections[i]) for i in np.where(~np.isfinite(self.cv))[0][:3]]
            raise SimulationError(f"coupling diverged at t = {self.time:.6g} s: {', '.join(bad)} not finite",
                                  bad[0].split(".")[0] if bad else None, self.time)
        for o in self.observers:
            o.observe(self)

    def run_until(self, stop_time: float) -> None:
        n = int(round((stop_time - self.t0) / self.H))
        if abs(self.t0 + n * self.H - stop_time) > 1e-9 * max(1.0, abs(stop_time)):
            raise ValueError(f"stop time {stop_time} is not a whole number of steps {self.H} from {self.t0}")
        with deferred_signals() as received:
            while self.k < n:
                if received:
                    raise Interrupted(received[0], self.time)
                self.step()


class SignalRecorder:
    """Observer: records variables ("component.variable", any type) every ``interval``
    seconds: one transfer per unit and type, columns in the order of ``signals`` grouped
    by component."""

    def __init__(self, signals: list[str], interval: float, path=None, rename: dict | None = None,
                 keep: bool = True):
        self.keep = keep  # False (with a path): the rows go only to the file (Recorder)
        self.rename = rename or {}  # signal -> column name (default: the signal)
        self.signals = list(signals)
        self.interval = interval
        self.path = path
        self.recorder = None

    def start(self, ex: Execution) -> None:
        from .recording import Recorder, by_component, transfers_of

        self.every = max(1, int(round(self.interval / ex.H)))
        if abs(self.every * ex.H - self.interval) > 1e-9 * self.interval:
            raise ValueError(f"record interval {self.interval} is not a multiple of the step {ex.H}")
        for s in self.signals:
            comp, _, var = s.partition(".")
            if comp not in ex.index:
                raise ValueError(f"unknown signal {s!r}: no component {comp!r}")
            if var not in ex.units[ex.index[comp]].variables:
                raise ValueError(f"unknown signal {s!r}: {comp!r} has no variable {var!r}")
        by_comp = by_component(self.signals)
        cols = [f"{c}.{v}" for c, vs in by_comp.items() for v in vs]
        self.transfers, order = transfers_of(ex, by_comp)
        first = {col: j for j, col in reversed(list(enumerate(order)))}
        perm = [first[col] for col in cols]
        self.perm = None if perm == list(range(len(order))) else np.array(perm, dtype=int)
        var_of = [ex.units[ex.index[c]].variables[v] for c, vs in by_comp.items() for v in vs]
        self.recorder = Recorder([self.rename.get(c, c) for c in cols],
                                 [v.unit or "" for v in var_of], self.path, types=[v.type for v in var_of],
                                 keep=self.keep)

    def observe(self, ex: Execution) -> None:
        if ex.k % self.every:
            return
        vals = np.concatenate([u.get(tr) for u, tr in self.transfers]) if self.transfers else np.zeros(0)
        self.recorder.record(ex.time, vals if self.perm is None else vals[self.perm])

    def close(self):
        if self.recorder:
            self.recorder.close()
