"""The master: runs a system of units with an algorithm (Jacobi, Gauss-Seidel, the default
predictor-corrector, or one a user registered) and its observers.

Lifecycle (libcosim's): setup -> initialize -> step(k) for k = 0..n-1, time t = t0 + k*H
(an integer count, never accumulated). Observers are called after every step.

Units are anything that implements ``orchestrator.unit.Unit`` (FMUs through fmpy,
in-process Python units); the exchange between them is an ``orchestrator.plan.ExchangePlan``
made once from their declared dependencies: a dependency-ordered *sweep* makes every
input consistent at a communication point in one pass (an algebraic loop is reported and
its edge fed from the previous step). Observers: ``orchestrator.observer``.

Algorithms (classes behind one interface, registered in ``orchestrator.algorithms``, which
is the only list of them: one registered from any package runs by name; inputs that come
from other units):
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

import numpy as np

from .algorithms import ALGORITHM_CLASSES
from .events import reinitialise
from .fmu import open_fmu
from .parallel import ParallelPlan, Plan, choose, open_units
from .plan import ExchangePlan
from .recording import SignalRecorder  # noqa: F401  (an observer; its home was this module)
from .system import SystemStructure
from .unit import UnitFailure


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


class Execution:
    """Runs a SystemStructure. Use as a context manager (units are always freed).

    After ``initialize``: ``units`` (Unit protocol, in the system's component order),
    ``index`` (name -> position), ``plan`` (the ExchangePlan), ``cv`` (its connection
    vector), ``time``, ``k`` (steps taken), ``H``; ``notes``, ``loops``, ``held``.
    ``algorithm``: a name registered in ``orchestrator.algorithms``; ``options``: passed
    on to the algorithm (``self.options`` there, besides ``corrections``); ``observers``:
    ``orchestrator.observer.Observer``s."""

    events: tuple = ()  # no event sources unless given (an Execution made without __init__ has none)

    _frozen = False  # gc.freeze() called by this run (undone by close)
    parallel = "off"  # (an Execution made without __init__ steps sequentially)
    _parallel = Plan("off")  # orchestrator.parallel's choice (made in initialize)

    def __init__(self, system: SystemStructure, *, step_size: float, start_time: float = 0.0,
                 algorithm: str = "predictor-corrector", corrections: int = 1, observers=(),
                 options: dict | None = None, events=(), parallel: str = "off"):
        if algorithm not in ALGORITHM_CLASSES:
            raise ValueError(f"Unknown algorithm {algorithm!r}. Must be one of {', '.join(ALGORITHM_CLASSES)}.")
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
        self.options = dict(options or {})
        self.observers = list(observers)
        self.events = list(events)  # orchestrator.events.EventSource: checked at every communication point
        self.parallel = parallel  # "off", "on", "auto": units in worker processes (orchestrator.parallel)
        self.parallel_info = ""  # what was chosen and why (after initialize)
        self.stop_time: float | None = None
        self.units: list = []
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
        # three ended in "corrupted double-linked list"). Everything older than this run is
        # frozen (_initialize): the collection looks at what the run made, not at the whole
        # process (in a test or study process a full collection was most of a short run's time).
        gc.collect()
        if self._frozen:
            self._frozen = False
            gc.unfreeze()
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
        self.stop_time = stop_time
        if not gc.get_freeze_count():  # (a host that freezes objects itself is left alone)
            self._frozen = True  # until close: the objects made before the run kept out of its collections
            gc.freeze()
        n_steps = None if stop_time is None else int(round((stop_time - self.t0) / self.H))
        self._parallel = choose(sysm, self.parallel, n_steps=n_steps)
        self.parallel_info = self._parallel.describe()
        self.units += open_units(sysm.components, self._parallel,
                                 lambda c: c.unit(c.name) if c.unit is not None else open_fmu(c.name, c.fmu))
        self.index = {c.name: i for i, c in enumerate(sysm.components)}
        for c, u in zip(sysm.components, self.units):
            u.set_start_values(c.parameters)
            u.setup(self.t0, stop_time)
            u.enter_init()
        self._plan()
        self._step_notes()
        self.plan.sweep()  # initial values propagated in initialization mode (as libcosim does)
        for u in self.units:
            u.exit_init()
        self.plan.sweep()
        self.algo = ALGORITHM_CLASSES[self.algorithm](self)
        self.algo.initialize()
        for o in self.observers:
            o.start(self)
            o.observe(self)

    def _plan(self):
        """The exchange plan of the units (``orchestrator.plan``)."""
        self.plan = plan = (ParallelPlan if self._parallel.on else ExchangePlan)(self.units, self.system.connections)
        self.cv = plan.cv
        self.loops += plan.loops
        self.held = plan.held
        self.max_level = plan.max_level

    def _step_notes(self) -> None:
        """Said once per run: held units; units whose DefaultExperiment step differs."""
        if self.held and ALGORITHM_CLASSES[self.algorithm].uses_state:
            self.notes.append(
                f"predictor-corrector: {', '.join(map(repr, self.held))} cannot save and restore its state "
                "(canGetAndSetFMUstate false): held, i.e. stepped once per step with its coupling inputs from "
                "the start of the step, no state calls (first order in that coupling)")
        by_step: dict[float, list[str]] = {}
        for u in self.units:
            h = u.capabilities.default_step
            if h is not None and abs(h - self.H) > 1e-12 * self.H:
                by_step.setdefault(h, []).append(u.name)
        for h, names in sorted(by_step.items()):
            fixed = [n for n in names if not self.units[self.index[n]].capabilities.can_handle_variable_step]
            whole = abs(self.H / h - round(self.H / h)) < 1e-9 and round(self.H / h) >= 1
            self.notes.append(f"DefaultExperiment stepSize {h:g} s of {', '.join(map(repr, names))}; this run steps "
                              f"at {self.H:g} s, {'a' if whole else 'not a'} whole multiple of it"
                              + (f" (a constant step, as {', '.join(map(repr, fixed))} requires: "
                                 "canHandleVariableCommunicationStepSize false)" if fixed else ""))

    # -- stepping ----------------------------------------------------------------------------
    def step(self) -> None:
        """One step of the algorithm (``orchestrator.algorithms``), then the checks and observers."""
        try:
            for ev in self.events:  # orchestrator.events: at the communication point, before the step
                changes = ev.check(self, self.time)
                if changes is not None:
                    reinitialise(self, changes, self.time)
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
