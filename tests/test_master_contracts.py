"""What the master promises besides the numbers, checked in this process without FMUs
(an Execution whose plan and units are stand-ins), fast enough for the mutation run:
signals deferred to step boundaries and raised there with the signal's name and the time;
the handlers put back; bad settings refused with a message naming what was expected;
a diverging coupling stopped with the connection's name and the time."""
import os
import re
import signal
from types import SimpleNamespace

import numpy as np
import pytest

from orchestrator.master import Execution, Interrupted, SimulationError, deferred_signals
from orchestrator.system import Component, Connection, SystemStructure


def test_a_signal_inside_the_block_is_noted_and_raised_when_it_ends():
    before = signal.getsignal(signal.SIGTERM), signal.getsignal(signal.SIGINT)
    with pytest.raises(Interrupted) as ei:
        with deferred_signals() as received:
            os.kill(os.getpid(), signal.SIGTERM)
            assert received == ["SIGTERM"]  # noted, not raised here
            with deferred_signals() as inner:  # nested blocks share the list; only the outermost raises
                assert inner is received
                os.kill(os.getpid(), signal.SIGINT)
            assert received == ["SIGTERM", "SIGINT"]
    assert ei.value.signal_name == "SIGTERM" and ei.value.time is None and str(ei.value) == "SIGTERM"
    assert isinstance(ei.value, KeyboardInterrupt)
    assert (signal.getsignal(signal.SIGTERM), signal.getsignal(signal.SIGINT)) == before
    assert deferred_signals.received == [] and deferred_signals._depth == 0
    with deferred_signals() as received:  # a block without a signal ends quietly
        assert received == []


def test_a_handler_installed_outside_python_is_restored_as_the_default(monkeypatch):
    """signal.signal returns None as the previous handler when Python did not install it
    (a host's, set before the interpreter started), and refuses None as a handler: the
    block then puts back SIG_DFL. That state cannot be made from Python, so signal.signal
    is wrapped to report None as the previous handler; every call still reaches the real
    one, and the real handlers are put back afterwards."""
    real, before = signal.signal, {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    calls = []

    def from_a_host(sig, handler):
        calls.append((sig, handler))
        real(sig, handler)
        return None

    monkeypatch.setattr(signal, "signal", from_a_host)
    try:
        with deferred_signals():
            pass
    finally:
        for sig, handler in before.items():
            real(sig, handler)
    assert calls[2:] == [(signal.SIGINT, signal.SIG_DFL), (signal.SIGTERM, signal.SIG_DFL)]


def test_a_signal_the_block_acted_on_is_not_raised_again():
    """The block raised Interrupted itself (at a step boundary): the exit does not add a
    second one, and the list is cleared for the next block."""
    with pytest.raises(Interrupted) as ei:
        with deferred_signals() as received:
            os.kill(os.getpid(), signal.SIGINT)
            raise Interrupted(received[0], 0.25)
    assert str(ei.value) == "SIGINT at t = 0.25 s" and ei.value.time == 0.25
    assert deferred_signals.received == []


class _Unit:
    def __init__(self, name):
        self.name, self.closed = name, False

    def close(self):
        self.closed = True


class _Algo:
    """Steps nothing; the coupling value becomes ``bad`` at step ``at``."""

    def __init__(self, ex, at=None, bad=np.nan):
        self.ex, self.at, self.bad, self.calls = ex, at, bad, []

    def step(self, t, H):
        self.calls.append((t, H))
        if len(self.calls) == self.at:
            self.ex.cv[1] = self.bad


class _Observer:
    def __init__(self, on_step=None):
        self.seen, self.on_step, self.closed = [], on_step, False

    def observe(self, ex):
        self.seen.append(ex.time)
        if self.on_step:
            self.on_step(ex)

    def close(self):
        self.closed = True


def _execution(observers=(), H=0.1, t0=0.0, at=None, bad=np.nan):
    """An Execution past initialisation, without FMUs: two units, two connections."""
    ex = Execution.__new__(Execution)
    ex.system = SystemStructure("s", [Component("a", ""), Component("b", "")],
                                [Connection("a", "y", "b", "u"), Connection("b", "y", "a", "u")])
    ex.H, ex.t0, ex.k = H, t0, 0
    ex.units = [_Unit("a"), _Unit("b")]
    ex.observers = list(observers)
    ex.cv = np.zeros(2)
    ex.algo = _Algo(ex, at, bad)
    return ex


def test_run_until_steps_on_an_integer_count_and_stops_at_a_signal():
    obs = _Observer()
    ex = _execution([obs], H=0.1, t0=1.0)
    ex.run_until(1.7)
    assert ex.k == 7 and [t for t, _ in ex.algo.calls] == [1.0 + k * 0.1 for k in range(7)]
    assert obs.seen == [1.0 + k * 0.1 for k in range(1, 8)] and ex.time == 1.0 + 7 * 0.1
    ex.run_until(1.7)  # already there: no step
    assert ex.k == 7
    with pytest.raises(ValueError, match=r"^stop time 1.75 is not a whole number of steps 0.1 from 1.0$"):
        ex.run_until(1.75)
    ex.run_until(1.7 + 1.5e-9)  # within 1e-9 relative of a whole number of steps: accepted, no step
    assert ex.k == 7
    with pytest.raises(ValueError, match="is not a whole number of steps"):
        ex.run_until(1.7 + 1.8e-9)  # beyond 1e-9 * 1.7
    ex = _execution(H=0.25)
    ex.run_until(0.5 + 0.9e-9)  # below 1 s the tolerance is 1e-9 s
    with pytest.raises(ValueError, match="is not a whole number of steps"):
        ex.run_until(0.5 + 1.1e-9)

    def interrupt(e):
        if e.k == 3:
            os.kill(os.getpid(), signal.SIGINT)
    ex = _execution([_Observer(interrupt)], H=0.25)
    with pytest.raises(Interrupted) as ei:
        ex.run_until(2.0)
    assert ex.k == 3 and ei.value.signal_name == "SIGINT" and ei.value.time == 0.75
    assert str(ei.value) == "SIGINT at t = 0.75 s"


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_a_diverging_coupling_stops_the_run_naming_the_connection_and_time(bad):
    ex = _execution(H=0.5, at=3, bad=bad)
    ex.step()
    ex.step()
    with pytest.raises(SimulationError) as ei:
        ex.step()
    assert str(ei.value) == "coupling diverged at t = 1.5 s: b.y -> a.u not finite"
    assert ei.value.unit == "b" and ei.value.time == 1.5


def test_a_failing_unit_stops_the_step_as_a_simulation_error_and_at_most_three_connections_are_named():
    from orchestrator.fmu import UnitFailure

    ex = _execution(H=0.5)

    def fail(t, H):
        raise UnitFailure("b", 0.5, "fmi2DoStep", ["b at t = 0.5 s: diverged"])
    ex.algo.step = fail
    with pytest.raises(SimulationError) as ei:
        ex.step()
    assert str(ei.value) == "unit 'b' failed in fmi2DoStep at t = 0.5 s: b at t = 0.5 s: diverged"
    assert (ei.value.unit, ei.value.time, ex.k) == ("b", 0.5, 0)
    ex = _execution(H=0.5, at=1)
    ex.system.connections += [Connection("a", f"y{i}", "b", f"u{i}") for i in range(1, 4)]
    ex.cv = np.array([np.nan, np.nan, np.inf, 1.0, -np.inf])
    with pytest.raises(SimulationError) as ei:
        ex.step()
    assert str(ei.value) == ("coupling diverged at t = 0.5 s: a.y -> b.u, b.y -> a.u, a.y1 -> b.u1 not finite")
    assert ei.value.unit == "a"


def test_close_frees_every_unit_and_closes_the_observers():
    obs, plain = _Observer(), object()  # an observer without close() is fine too
    ex = _execution([obs, plain])
    units = list(ex.units)
    with ex:
        pass
    assert all(u.closed for u in units) and ex.units == [] and obs.closed
    ex = _execution()
    with pytest.raises(ZeroDivisionError):  # an error inside the block is not swallowed
        with ex:
            1 / 0
    assert ex.units == []


def test_bad_settings_are_refused_with_what_was_expected():
    s = SystemStructure("s", [], [])
    with pytest.raises(ValueError, match=r"^Unknown algorithm 'euler'\. Must be one of jacobi, gauss-seidel, "
                                         r"predictor-corrector\.$"):
        Execution(s, step_size=0.1, algorithm="euler")
    for h in (0.0, -0.1, float("nan")):
        with pytest.raises(ValueError, match=r"^step_size must be positive, got"):
            Execution(s, step_size=h)
    bad = SystemStructure("two", [Component("a", "/nonexistent/a.fmu")], [Connection("a", "y", "x", "u")])
    with pytest.raises(ValueError, match=r"^system 'two' is not valid:\n  "):
        Execution(bad, step_size=0.1)
    ex = Execution(s, step_size=0.1)
    assert (ex.t0, ex.corrections, ex.algorithm) == (0.0, 1, "predictor-corrector")  # the defaults
    ex = Execution(s, step_size=0.25, start_time=2, corrections=2.0)
    assert (ex.H, ex.t0, ex.corrections, ex.algorithm, ex.k, ex.time) == (0.25, 2.0, 2, "predictor-corrector", 0, 2.0)
    assert type(ex.H) is float and type(ex.t0) is float and type(ex.corrections) is int


class _LoggingUnit:
    """A unit that logs its FMI calls (state save/restore/free, steps with their time)."""

    def __init__(self, name, log):
        self.name, self.log, self.time = name, log, 0.0

    def get_state(self):
        self.log.append((self.name, "get_state"))
        return f"{self.name}-state"

    def set_state(self, s):
        self.log.append((self.name, "set_state", s))

    def free_state(self, s):
        self.log.append((self.name, "free_state", s))

    def do_step(self, t, H):  # with the unit's own time (what its failure messages report)
        self.log.append((self.name, "do_step", t, H, self.time))


@pytest.mark.parametrize("corrections", [0, 1, 2])
def test_predictor_corrector_calls_in_order(corrections):
    """One step of the predictor-corrector on stand-in units: the coupled unit's state is
    saved once and restored before each correction (none with corrections = 0: nothing is
    rolled back), freed at the end; each correction starts with a coupled sweep (the values
    at t+H of the pass before) and none follows the last pass; the sampled-data unit is
    stepped once, after the coupled one's last pass; the rates are the extrapolated ones
    (0 on the first step), then the slopes from t to the coupled sweep's values at t+H; a
    full sweep ends it."""
    from types import SimpleNamespace

    from orchestrator.algorithms import ALGORITHM_CLASSES

    log = []
    plant, ctrl = _LoggingUnit("plant", log), _LoggingUnit("ctrl", log)
    plan = SimpleNamespace(coupled=[0], others=[1], cv=np.array([1.0, 2.0]))
    ex = SimpleNamespace(units=[plant, ctrl], corrections=corrections, plan=plan)
    plan.set_rates = lambda r: log.append(("rates", r.tolist()))

    def coupled_sweep():  # the coupled values at t+H move by +0.5 on every pass
        plan.cv[0] += 0.5
        log.append(("coupled_sweep", plan.cv.tolist()))
    plan.coupled_sweep = coupled_sweep
    plan.sweep = lambda: log.append(("sweep",))
    algo = ALGORITHM_CLASSES["predictor-corrector"](ex)
    algo.initialize()
    algo.step(0.0, 0.5)
    want = ([("plant", "get_state")] if corrections else []) + [("rates", [0.0, 0.0]), ("plant", "do_step", 0.0, 0.5, 0.0)]
    for c in range(corrections):  # slope from the value at t (1.0) to the coupled sweep's at t+H, over H = 0.5
        want += [("coupled_sweep", [1.0 + 0.5 * (c + 1), 2.0]), ("plant", "set_state", "plant-state"),
                 ("rates", [(0.5 * (c + 1)) / 0.5, 0.0]), ("plant", "do_step", 0.0, 0.5, 0.0)]
    # no coupled sweep after the last pass: its values would feed no corrector, and the full
    # sweep at the end sets and reads everything again
    want += ([("plant", "free_state", "plant-state")] if corrections else []) + [("ctrl", "do_step", 0.0, 0.5, 0.0),
                                                                                 ("sweep",)]
    assert log == want
    assert plant.time == ctrl.time == 0.5
    log.clear()
    cv_t = plan.cv.tolist()
    algo.step(0.5, 0.5)  # the predictor now extrapolates: slope of cv from the last step's start
    assert log[(1 if corrections else 0)] == ("rates", [(cv_t[0] - 1.0) / 0.5, 0.0])
    assert plant.time == ctrl.time == 1.0


def test_jacobi_and_gauss_seidel_call_in_order():
    """Jacobi: every input set from the previous step's outputs, all units stepped, every
    output read (the plan's set_inputs and get_outputs, checked on a real plan in
    test_the_exchanges_of_jacobi_move_every_connection_once). Gauss-Seidel: all units
    stepped with the inputs held, then the sweep."""
    from types import SimpleNamespace

    from orchestrator.algorithms import ALGORITHM_CLASSES

    log = []
    units = [_LoggingUnit("a", log), _LoggingUnit("b", log)]
    plan = SimpleNamespace(set_inputs=lambda: log.append(("set_inputs",)),
                           get_outputs=lambda: log.append(("get_outputs",)), sweep=lambda: log.append(("sweep",)))
    ex = SimpleNamespace(units=units, plan=plan, corrections=1)
    ALGORITHM_CLASSES["jacobi"](ex).step(1.0, 0.25)
    assert log == [("set_inputs",), ("a", "do_step", 1.0, 0.25, 0.0), ("b", "do_step", 1.0, 0.25, 0.0),
                   ("get_outputs",)]
    assert units[0].time == units[1].time == 1.25
    log.clear()
    ALGORITHM_CLASSES["gauss-seidel"](ex).step(2.0, 0.5)
    assert log == [("a", "do_step", 2.0, 0.5, 1.25), ("b", "do_step", 2.0, 0.5, 1.25), ("sweep",)]
    assert units[0].time == units[1].time == 2.5


def test_step_notes_say_once_what_the_run_adapted():
    """The notes of a run: units the predictor-corrector holds (only for an algorithm that
    uses FMU state), and each DefaultExperiment stepSize other than the run's step (within
    1e-12 relative), grouped by value in increasing order, saying whether the run's step
    is a whole multiple of it and naming the units that require a constant step."""
    from types import SimpleNamespace

    from orchestrator.fmi2 import describe

    def unit(name, step, variable=True, with_de=True):  # the capabilities as an FMU's modelDescription gives them
        de = SimpleNamespace(stepSize=step) if with_de else None
        md = SimpleNamespace(modelVariables=[], outputs=[], defaultExperiment=de, coSimulation=SimpleNamespace(
            canHandleVariableCommunicationStepSize=variable, canGetAndSetFMUstate=True, canInterpolateInputs=False))
        return SimpleNamespace(name=name, capabilities=describe(md)[2])

    units = [unit("a", 0.01), unit("b", 0.01, variable=False), unit("c", 0.03), unit("d", None, with_de=False),
             unit("e", 0.02 * (1 + 1e-13)), unit("f", None), unit("g", 2e8, variable=False), unit("h", "0.01"),
             unit("i", 0.02 + 1e-12),  # 5e-11 relative off the run's step: a different step
             unit("j", 0.01, variable=False)]  # a second unit that needs a constant step: both named
    ex = Execution.__new__(Execution)
    ex.units, ex.index, ex.H = units, {u.name: i for i, u in enumerate(units)}, 0.02
    for algorithm, held in (("predictor-corrector", ["a", "c"]), ("gauss-seidel", ["a"]), ("predictor-corrector", [])):
        ex.algorithm, ex.held, ex.notes = algorithm, held, []
        ex._step_notes()
        want = [] if not held or algorithm != "predictor-corrector" else [
            "predictor-corrector: 'a', 'c' cannot save and restore its state (canGetAndSetFMUstate false): held, i.e. "
            "stepped once per step with its coupling inputs from the start of the step, no state calls (first order "
            "in that coupling)"]
        want += ["DefaultExperiment stepSize 0.01 s of 'a', 'b', 'h', 'j'; this run steps at 0.02 s, a whole multiple of "
                 "it (a constant step, as 'b', 'j' requires: canHandleVariableCommunicationStepSize false)",
                 "DefaultExperiment stepSize 0.02 s of 'i'; this run steps at 0.02 s, a whole multiple of it",
                 "DefaultExperiment stepSize 0.03 s of 'c'; this run steps at 0.02 s, not a whole multiple of it",
                 "DefaultExperiment stepSize 2e+08 s of 'g'; this run steps at 0.02 s, not a whole multiple of it "
                 "(a constant step, as 'g' requires: canHandleVariableCommunicationStepSize false)"]
        assert ex.notes == want, (algorithm, ex.notes)


def test_initialize_passes_start_values_and_stop_time_and_names_a_failing_unit(monkeypatch):
    """initialize(stop_time): every unit gets its start values, setup(t0, stop_time), then
    initialization mode, the initial sweeps, and the observers start and see t0; a unit
    that fails on the way is named with the time, as SimulationError (not UnitFailure)."""
    import orchestrator.master as master
    from orchestrator.fmu import UnitFailure
    from tests.test_properties import _TrivialUnit

    calls = []

    class Unit(_TrivialUnit):
        fail = None

        def __init__(self, name, fmu):
            super().__init__(name, 1, {"y0": (1.0 if name == "a" else 2.0, [("u0", 1.0)])}, [])

        def set_start_values(self, params):
            calls.append((self.name, "start", dict(params)))

        def setup(self, t0, stop):
            calls.append((self.name, "setup", t0, stop))

        def enter_init(self):
            calls.append((self.name, "enter_init"))
            if self.name == Unit.fail:
                raise UnitFailure(self.name, 0.5, "fmi2EnterInitializationMode", ["parameter k: bad"])

        def exit_init(self):
            calls.append((self.name, "exit_init"))

        def close(self):
            pass

    monkeypatch.setattr(master, "open_fmu", Unit)
    obs = _Observer()
    obs.start = lambda ex: calls.append(("observer", "start", ex.time))
    ex = Execution.__new__(Execution)
    ex.system = SystemStructure("s", [Component("a", "a.fmu", {"k": 2}), Component("b", "b.fmu")],
                                [Connection("a", "y0", "b", "u0")])
    ex.H, ex.t0, ex.k, ex.algorithm, ex.corrections = 0.1, 0.5, 0, "gauss-seidel", 1
    ex.units, ex.observers, ex.loops, ex.notes, ex.held, ex.options = [], [obs], [], [], [], {}
    ex.initialize(3.0)
    assert calls == [("a", "start", {"k": 2}), ("a", "setup", 0.5, 3.0), ("a", "enter_init"),
                     ("b", "start", {}), ("b", "setup", 0.5, 3.0), ("b", "enter_init"),
                     ("a", "exit_init"), ("b", "exit_init"), ("observer", "start", 0.5)]
    assert obs.seen == [0.5] and ex.units[1].inputs["u0"] == 1.0  # swept: b.u0 = a.y0
    calls.clear()
    Unit.fail = "b"
    ex.units = []
    with pytest.raises(SimulationError) as ei:
        ex.initialize()
    assert str(ei.value) == "unit 'b' failed in fmi2EnterInitializationMode at t = 0.5 s: parameter k: bad"
    assert ei.value.unit == "b" and ei.value.time == 0.5 and ("b", "setup", 0.5, None) in calls


def test_signal_recorder_checks_its_signals_and_records_columns_in_signal_order(tmp_path):
    """Every ``interval`` (a whole number of steps) one row: the time and the signals in
    the order asked for, grouped by component, whatever order the unit's bulk reads come
    in; a signal of an unknown unit or variable, or an interval that is not a multiple of
    the step, is refused naming it."""
    from orchestrator.fmu import Transfer
    from orchestrator.master import SignalRecorder
    from tests.test_properties import _TrivialUnit

    class Unit(_TrivialUnit):
        def transfers(self, names):  # one bulk read, in its own (sorted) order
            names = sorted(names)
            return [Transfer(names, np.array([self.variables[n].valueReference for n in names]), "Real")]

        def get(self, t):  # inputs can be recorded too
            t.values[:] = [self.inputs[n] if n in self.inputs else self.value(n) for n in t.names]
            return t.values

    a = Unit("a", 1, {"y0": (1.0, [("u0", 2.0)]), "y1": (5.0, [])}, [])
    b = Unit("b", 1, {"y0": (3.0, [])}, [])
    for u in (a, b):
        for v in u.variables.values():
            v.unit = "m"
    ex = SimpleNamespace(H=0.1, index={"a": 0, "b": 1}, units=[a, b], k=0, t0=0.0)
    ex.time = 0.0
    for signals, interval, message in (
            (["a.y0"], 0.15, "record interval 0.15 is not a multiple of the step 0.1"),
            (["z.y0"], 0.2, "unknown signal 'z.y0': no component 'z'"),
            (["a.y0", "a.q"], 0.2, "unknown signal 'a.q': 'a' has no variable 'q'")):
        with pytest.raises(ValueError, match="^" + re.escape(message) + "$"):
            SignalRecorder(signals, interval).start(ex)
    rec = SignalRecorder(["b.y0", "a.y1", "a.u0"], 0.2, path=tmp_path / "rec.csv", rename={"a.u0": "input"})
    rec.start(ex)
    for k in range(5):
        ex.k, ex.time = k, 0.1 * k
        a.inputs["u0"] = float(k)
        rec.observe(ex)
    assert rec.recorder.columns == ["time", "b.y0", "a.y1", "input"] and rec.recorder.units == ["s", "m", "m", "m"]
    assert rec.recorder.array().tolist() == [[0.0, 3.0, 5.0, 0.0], [0.2, 3.0, 5.0, 2.0], [0.4, 3.0, 5.0, 4.0]]
    rec.close()
    empty = SignalRecorder([], 0.1)  # only the time column
    empty.start(ex)
    ex.k, ex.time = 0, 0.0
    empty.observe(ex)
    assert empty.recorder.array().tolist() == [[0.0]]
    a.variables["y1"].unit = None  # a variable without a unit: an empty unit cell
    plain = SignalRecorder(["a.y1"], 0.1)
    plain.start(ex)
    assert plain.recorder.units == ["s", ""]
    lines = (tmp_path / "rec.csv").read_text().splitlines()
    assert lines[0] == "time,b.y0,a.y1,input" and len(lines) == 2 + 3  # header, units, three rows


def test_signal_recorder_interval_edge_dotted_names_and_column_types(tmp_path):
    """The record interval may be off a whole number of steps by rounding only (1e-9
    relative: 5e-10 passes, 5e-9 is refused); a variable whose own name holds a dot is
    found (the component is the part before the first dot); an Integer variable is
    written as a whole number and a Real one as a float."""
    from orchestrator.fmu import Transfer
    from orchestrator.master import SignalRecorder
    from tests.test_properties import _TrivialUnit

    class Unit(_TrivialUnit):
        def transfers(self, names):
            return [Transfer(list(names), np.array([self.variables[n].valueReference for n in names]), "Real")]

        def get(self, t):
            t.values[:] = [self.value(n) for n in t.names]
            return t.values

    a = Unit("a", 0, {"s.x": (7.0, []), "n": (3.0, [])}, [])
    for v in a.variables.values():
        v.unit = "m"
    a.variables["n"].type = "Integer"
    ex = SimpleNamespace(H=0.1, index={"a": 0}, units=[a], k=0, t0=0.0, time=0.0)
    SignalRecorder(["a.n"], 0.2 * (1 + 5e-10)).start(ex)  # rounding: accepted
    with pytest.raises(ValueError, match="is not a multiple of the step 0.1"):
        SignalRecorder(["a.n"], 0.2 + 1e-9).start(ex)  # 5e-9 relative: refused
    rec = SignalRecorder(["a.s.x", "a.n"], 0.1, path=tmp_path / "rec.csv")
    rec.start(ex)
    rec.observe(ex)
    rec.close()
    assert rec.recorder.columns == ["time", "a.s.x", "a.n"]
    assert (tmp_path / "rec.csv").read_text().splitlines()[2] == "0.0,7.0,3"


def test_an_algebraic_loop_is_reported_by_the_output_where_it_is_cut():
    """c0.y0 <- c0.u0 <- c1.y0 <- c1.u0 <- c0.y0: the plan names the output whose edge it
    cuts (fed from the previous step), once; an acyclic chain reports none."""
    from tests.test_properties import _planned

    outputs = [{"y0": (1.0, [("u0", 1.0)])}, {"y0": (2.0, [("u0", 1.0)])}]
    ex, _, _ = _planned([(1, 1), (1, 1)], {(0, "u0"): (1, "y0"), (1, "u0"): (0, "y0")}, outputs)
    assert ex.loops == ["c1.y0"]
    # the cut edge counts as level -1: c0.y0 is read first, then c1.y0 with c1.u0 set
    assert [[(p.comp, p.transfer.names) for p in st] for st in ex.get_stages] == [[(0, ["y0"])], [(1, ["y0"])]]
    assert [[(p.comp, p.transfer.names) for p in st] for st in ex.set_stages] == [[(1, ["u0"])], [(0, ["u0"])]]
    outputs = [{"y0": (1.0, [])}, {"y0": (2.0, [("u0", 1.0)])}]
    ex, _, _ = _planned([(1, 1), (1, 1)], {(0, "u0"): (1, "y0"), (1, "u0"): (0, "y0")}, outputs)
    assert ex.loops == [] and ex.n_stages == 2


def test_an_output_missing_from_model_structure_depends_on_every_input():
    """FMI 2.0: an output whose dependencies are not given may depend on every input; one
    not listed in ModelStructure at all is taken the same way (not as independent): fed
    back to its own unit's input, it makes a loop."""
    from tests.test_properties import _TrivialUnit

    from orchestrator.fmi2 import describe
    from orchestrator.plan import ExchangePlan

    unit = _TrivialUnit("c0", 1, {"y0": (1.0, [])}, [])
    md = SimpleNamespace(modelVariables=list(unit.variables.values()), outputs=[], defaultExperiment=None,
                         coSimulation=SimpleNamespace(canGetAndSetFMUstate=True, canInterpolateInputs=False,
                                                      canHandleVariableCommunicationStepSize=True))
    unit.variables, unit.dependencies, unit.capabilities = describe(md)  # lists no output (declared
    assert unit.dependencies == {"y0": None}  # independent, it would make no loop)
    ex = ExchangePlan([unit], [Connection("c0", "y0", "c0", "u0")])
    assert ex.loops == ["c0.y0"]


# ------------------------------------------------------------------------ the exchange plan
class _PlanUnit:
    """A unit for the plan alone: Real inputs and outputs with declared dependencies,
    whether it can save its state and interpolate its inputs; every get and set is logged
    with the transfer's kind (values or input derivatives), names and values."""

    def __init__(self, name, inputs, outputs, log, can_state=True, interpolate=False, strings=()):
        from orchestrator.unit import Capabilities, Variable

        self.name, self.log = name, log
        self.capabilities = Capabilities(can_get_set_state=can_state, can_interpolate_inputs=interpolate)
        kind = lambda n: "String" if n in strings else "Real"  # noqa: E731
        var = [Variable(n, kind(n), "input") for n in inputs] + [Variable(n, kind(n), "output") for n in outputs]
        self.variables = {v.name: v for v in var}
        self.dependencies = {n: list(deps) for n, deps in outputs.items()}

    def type_of(self, name):
        return self.variables[name].type

    def transfer(self, names):
        if self.type_of(names[0]) == "String":
            return SimpleNamespace(kind="values", names=list(names), values=np.full(len(names), "", dtype=object))
        return SimpleNamespace(kind="values", names=list(names), values=np.zeros(len(names)))

    def derivative_transfer(self, names):
        return SimpleNamespace(kind="derivatives", names=list(names), values=np.zeros(len(names)))

    def get(self, t):  # Real outputs read 0.0, String outputs "<unit>.<name>"
        self.log.append((self.name, "get", tuple(t.names)))
        if t.values.dtype == object:
            t.values[:] = [f"{self.name}.{n}" for n in t.names]
        return t.values

    def set(self, t):
        self.log.append((self.name, "set", t.kind, tuple(t.names), tuple(t.values.tolist())))


def _planned(units, connections):
    from orchestrator.plan import ExchangePlan

    return ExchangePlan(units, [Connection(*c) for c in connections])  # the plan only: no FMU is loaded


def test_each_output_is_read_as_late_as_its_consumers_allow():
    """An output that depends on no input and feeds only inputs no output depends on (C.y)
    is read at the last stage, in one transfer with its unit's other output (C.z): one
    evaluation of C per sweep, not two. A system without connections has no stages."""
    log = []
    a = _PlanUnit("A", ["in1", "in2"], {"a0": []}, log)
    b = _PlanUnit("B", ["u"], {"b0": ["u"]}, log)
    c = _PlanUnit("C", ["w"], {"y": [], "z": ["w"]}, log)
    ex = _planned([a, b, c], [("A", "a0", "B", "u"), ("B", "b0", "C", "w"), ("C", "y", "A", "in1"),
                              ("C", "z", "A", "in2")])
    assert (ex.max_level, ex.n_stages, ex.loops) == (2, 3, [])
    ex.sweep()
    assert log == [("A", "get", ("a0",)), ("B", "set", "values", ("u",), (0.0,)),
                   ("B", "get", ("b0",)), ("C", "set", "values", ("w",), (0.0,)),
                   ("C", "get", ("y", "z")), ("A", "set", "values", ("in1", "in2"), (0.0, 0.0))]
    alone = _planned([_PlanUnit("A", [], {"a0": []}, log)], [])
    assert (alone.max_level, alone.n_stages, alone.get_stages, alone.set_stages) == (0, 0, [], [])


def test_the_predictor_corrector_couples_what_it_can_roll_back():
    """The coupled units are the sources and destinations of interpolated connections
    (through a companion "<name>_rate" input, or input derivatives for a unit that can
    interpolate its inputs), less the units that cannot save their state: those are held,
    and so are their connections. The rate transfers go to the coupled destinations only,
    each with the slopes of its own connections; the coupled sweep moves only coupled
    connections."""
    log = []
    units = [_PlanUnit("P", ["f", "f_rate", "k"], {"x": []}, log),
             _PlanUnit("Q", ["g"], {"yq": []}, log, interpolate=True),  # input derivatives
             _PlanUnit("H", ["h", "h_rate"], {"yh": []}, log, can_state=False),  # held
             _PlanUnit("R", ["r", "r_rate"], {"yr": []}, log),  # only a destination of the coupling
             _PlanUnit("K", [], {"kout": []}, log)]  # sampled data: no rate input
    ex = _planned(units, [("Q", "yq", "P", "f"), ("P", "x", "Q", "g"), ("P", "x", "H", "h"), ("P", "x", "R", "r"),
                          ("K", "kout", "P", "k")])
    assert ex.held == ["H"] and ex.coupled == [0, 1, 3] and ex.others == [2, 4]
    assert [(p.comp, p.transfer.kind, p.transfer.names, p.conns.tolist()) for p in ex.rate_ports] == [
        (0, "values", ["f_rate"], [0]), (1, "derivatives", ["g"], [1]), (3, "values", ["r_rate"], [3])]
    ex.set_rates(np.array([10.0, 20.0, 30.0, 40.0, 50.0]))
    assert log == [("P", "set", "values", ("f_rate",), (10.0,)), ("Q", "set", "derivatives", ("g",), (20.0,)),
                   ("R", "set", "values", ("r_rate",), (40.0,))]
    log.clear()
    ex.coupled_sweep()
    assert sorted(e[:3] if e[1] == "get" else e[:4] for e in log) == [
        ("P", "get", ("x",)), ("P", "set", "values", ("f",)), ("Q", "get", ("yq",)), ("Q", "set", "values", ("g",)),
        ("R", "set", "values", ("r",))]


def test_consecutive_connections_are_copied_by_slice():
    """A run of consecutive increasing indices becomes the equivalent slice (the exchange's
    fast path); anything else stays an index array."""
    from orchestrator.plan import _as_slice

    assert _as_slice(np.array([3, 4, 5])) == slice(3, 6) and _as_slice(np.array([0])) == slice(0, 1)
    for idx in ([3, 5], [5, 4], [0, 0], []):
        got = _as_slice(np.array(idx, dtype=int))
        assert isinstance(got, np.ndarray) and got.tolist() == idx


def test_string_connections_travel_in_their_own_vector():
    """A String connection is read and written in a transfer of its own (one per variable
    type and unit) through the object vector cs, whole strings; numbers go through cv."""
    log = []
    s_unit = _PlanUnit("S", [], {"label": [], "x": []}, log, strings=("label",))
    t_unit = _PlanUnit("T", ["label_in", "u"], {"y": []}, log, strings=("label_in",))
    ex = _planned([s_unit, t_unit], [("S", "label", "T", "label_in"), ("S", "x", "T", "u")])
    ex.sweep()
    assert ex.cs[0] == "S.label" and ex.cv[1] == 0.0
    assert sorted(log) == [("S", "get", ("label",)), ("S", "get", ("x",)),
                           ("T", "set", "values", ("label_in",), ("S.label",)), ("T", "set", "values", ("u",), (0.0,))]
