"""The master's interfaces (docs/master.md): a unit is anything that implements the Unit
protocol, so an in-process unit and an FMU are interchangeable in a system; an algorithm
registered from outside the package runs by name; observers see every step; orchestrator/
imports nothing of the application."""
from __future__ import annotations

import ast
import dataclasses
import os
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import orchestrator
from orchestrator.algorithms import ALGORITHM_CLASSES, Algorithm, register, unregister
from orchestrator.inprocess import PythonUnit
from orchestrator.master import Execution, SimulationError
from orchestrator.observer import Observer
from orchestrator.run import run_system
from orchestrator.system import Component, Connection, SystemStructure
from orchestrator.unit import Unit, Variable

ROOT = Path(__file__).resolve().parents[1]
ORCH = ROOT / "orchestrator"
APP_PACKAGES = ("uvmms", "uvmms_control", "uvmms_physics", "uvmms_cosim", "uvmms_study", "fmus")


# ---------------------------------------------------------------- in-process units
class Integrator(PythonUnit):
    """x' = u by explicit Euler; x depends on no input."""

    VARIABLES = [Variable("u", causality="input"), Variable("x", causality="output"),
                 Variable("x0", causality="parameter", start=1.0)]

    def initialize(self):
        self["x"] = self["x0"]

    def do_step(self, t, h):
        if self["x"] > 1e6:
            raise FloatingPointError("x beyond 1e6")
        self["x"] += h * self["u"]


class Gain(PythonUnit):
    """y = k u (direct feedthrough)."""

    VARIABLES = [Variable("u", causality="input"), Variable("y", causality="output"),
                 Variable("k", causality="parameter", start=-2.0)]
    DEPENDENCIES = {"y": ["u"]}

    def calculate(self):
        self["y"] = self["k"] * self["u"]

    def do_step(self, t, h):
        pass


def _loop(x0=1.0, k=-2.0):
    return SystemStructure("loop", [Component("int", unit=Integrator, parameters={"x0": x0}),
                                    Component("gain", unit=Gain, parameters={"k": k})],
                           [Connection("int", "x", "gain", "u"), Connection("gain", "y", "int", "u")])


def test_a_python_unit_implements_the_protocol_and_runs_each_algorithm_as_its_recurrence():
    """x_{n+1} = x_n + H k x_n under Gauss-Seidel (the sweep at t+H feeds the next step)
    and the predictor-corrector (no rate inputs: nothing is coupled, so it is one step and
    a sweep); Jacobi's input lags one step (x_1 = x_0 + H k x_0 from the initial sweep,
    then u_n = k x_{n-1}). The same float operations in the same order: exact equality."""
    assert isinstance(Integrator("i"), Unit)
    H, n, k = 0.1, 20, -2.0
    want = [1.0]
    for _ in range(n):
        want.append(want[-1] + H * (k * want[-1]))
    lag = [1.0, 1.0 + H * (k * 1.0)]
    for _ in range(n - 1):
        lag.append(lag[-1] + H * (k * lag[-2]))
    for algorithm, expected in (("gauss-seidel", want), ("predictor-corrector", want), ("jacobi", lag)):
        res = run_system(_loop(), step_size=H, stop_time=n * H, signals=["int.x", "gain.y"], algorithm=algorithm)
        assert res.column("int.x").tolist() == expected, algorithm
        if algorithm != "jacobi":  # y is the gain's output at the same instant
            assert res.column("gain.y").tolist() == [k * x for x in expected]


def test_a_failing_python_unit_stops_the_run_naming_it_and_the_time_and_keeps_the_rows(tmp_path):
    with pytest.raises(SimulationError) as ei:
        run_system(_loop(x0=1.0, k=100.0), step_size=0.1, stop_time=5.0, signals=["int.x"], csv_path=tmp_path / "r.csv")
    e = ei.value
    # x grows by 11 per step: 11^6 > 1e6, so the step from t = 0.6 refuses
    assert e.unit == "int" and e.time == pytest.approx(0.6)
    assert str(e) == "unit 'int' failed in doStep at t = 0.6 s: FloatingPointError: x beyond 1e6"
    assert e.partial.data.shape == (7, 2) and (tmp_path / "r.csv").read_text().count("\n") == 2 + 7


def test_a_python_units_declarations_are_checked():
    with pytest.raises(TypeError, match=r"^Bad.DEPENDENCIES: y -> nope: expected an output and its inputs$"):
        type("Bad", (PythonUnit,), {"VARIABLES": [Variable("y", causality="output")], "DEPENDENCIES": {"y": ["nope"]}})
    with pytest.raises(TypeError, match=r"^Bad.VARIABLES: 'y' has type 'Float' and causality 'output'; expected a type"):
        type("Bad", (PythonUnit,), {"VARIABLES": [Variable("y", "Float", causality="output")]})
    bad = SystemStructure("s", [Component("int", unit=Integrator, parameters={"x0": "one", "q": 1.0})], [])
    assert bad.validate() == ["component 'int': parameter 'x0' (Real): expected a number (Real), got 'one'",
                              "component 'int': parameter 'q' does not exist"]
    with pytest.raises(ValueError, match="an FMU file or an in-process unit, not both"):
        Component("x", "a.fmu", unit=Integrator)


# ---------------------------------------------------------------- the registry
@dataclasses.dataclass
class _Counter(Observer):
    started: int = 0
    seen: list = dataclasses.field(default_factory=list)
    closed: bool = False

    def start(self, ex):
        self.started += 1
        self.x = ex.units[ex.index["int"]].transfer(["x"])
        self.unit = ex.units[ex.index["int"]]

    def observe(self, ex):
        self.seen.append((ex.k, float(self.unit.get(self.x)[0])))

    def close(self):
        self.closed = True


def _cli_error(argv, capsys) -> str:
    """What the command line says to ``argv`` on stderr (it fails: no such scenario)."""
    from uvmms.cli import main

    try:
        assert main(argv) != 0
    except SystemExit as exc:
        assert exc.code != 0
    return capsys.readouterr().err


def test_an_algorithm_registered_outside_the_package_runs_by_name_and_is_in_every_list(capsys):
    """Registered here (not in orchestrator/): in orchestrator.ALGORITHMS (what the command
    line and study files offer) and run by run_system with its options; the observer sees
    the start and every step and is closed. Unregistered, the name is refused again."""

    @register
    class Heun(Algorithm):
        """Explicit trapezoid on the loop: a trial step, then the step again from the saved
        state with the mean of the two inputs (a second-order scheme no built-in one is)."""

        name = "test-heun"
        uses_state = True

        def step(self, t, H):
            plan = self.plan
            states = [u.get_state() for u in self.units]
            u0 = plan.cv.copy()
            self.advance(self.units, t, H)
            plan.sweep()
            for u, s in zip(self.units, states):
                u.set_state(s)
                u.time = t
            plan.cv[:] = self.options["weight"] * (u0 + plan.cv)
            plan.set_inputs()
            self.advance(self.units, t, H)
            plan.sweep()

    try:
        assert "test-heun" in orchestrator.ALGORITHMS and orchestrator.ALGORITHMS[-1] == "test-heun"
        assert "invalid choice" not in _cli_error(["run", "no-such.yaml", "--algorithm", "test-heun"], capsys)
        obs = _Counter()
        H, n, k = 0.1, 10, -2.0
        sysm = _loop(k=k)
        with Execution(sysm, step_size=H, algorithm="test-heun", options={"weight": 0.5}, observers=[obs]) as ex:
            ex.initialize(n * H)
            ex.run_until(n * H)
        x, want = 1.0, [1.0]
        for _ in range(n):  # Heun: x + H/2 (k x + k (x + H k x))
            x = x + H * (0.5 * (k * x + k * (x + H * (k * x))))
            want.append(x)
        assert obs.started == 1 and obs.closed and [s for s, _ in obs.seen] == list(range(n + 1))
        assert [v for _, v in obs.seen] == want
        # per step 1 + z + z^2/2 (z = H k = -0.2): 1.6 % off exp(k t) after 10 steps; Euler's (1 + z)^10: 21 %
        assert abs(want[-1] / np.exp(k * n * H) - 1) < 0.02 < 0.2 < abs((1 + H * k) ** n / np.exp(k * n * H) - 1)
    finally:
        unregister("test-heun")
    assert "test-heun" not in orchestrator.ALGORITHMS and "test-heun" not in ALGORITHM_CLASSES
    assert "invalid choice: 'test-heun'" in _cli_error(["run", "no-such.yaml", "--algorithm", "test-heun"], capsys)
    with pytest.raises(ValueError, match=r"^Unknown algorithm 'test-heun'\. Must be one of jacobi, gauss-seidel, "
                                         r"predictor-corrector\.$"):
        Execution(_loop(), step_size=0.1, algorithm="test-heun")


def test_the_jacobi_exchange_moves_every_connection_once():
    """set_inputs writes every connected input from cv, get_outputs reads every connected
    output into cv: Jacobi's exchange on a real plan."""
    with Execution(_loop(x0=3.0, k=5.0), step_size=0.1, algorithm="jacobi") as ex:
        ex.initialize(1.0)
        plan = ex.plan
        assert plan.cv.tolist() == [3.0, 15.0]  # int.x -> gain.u, gain.y -> int.u, after the initial sweeps
        plan.cv[:] = [7.0, -1.0]
        plan.set_inputs()
        assert (ex.units[1]["u"], ex.units[0]["u"]) == (7.0, -1.0)
        plan.get_outputs()
        assert plan.cv.tolist() == [3.0, 35.0]


# ---------------------------------------------------------------- the documentation
def test_the_example_of_docs_master_md_runs_as_written():
    blocks = re.findall(r"```python\n(.*?)```", (ROOT / "docs" / "master.md").read_text(), re.S)
    assert len(blocks) == 1
    try:
        exec(compile(blocks[0], "docs/master.md", "exec"), {"__name__": "docs_master"})
        assert "half-steps" in orchestrator.ALGORITHMS
    finally:
        ALGORITHM_CLASSES.pop("half-steps", None)


# ---------------------------------------------------------------- no application imports
def _imports(path: Path) -> list[tuple[int, str]]:
    """Every absolute import of a module (module level or inside functions)."""
    out = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            out.append((node.lineno, node.module or ""))
    return out


def test_no_orchestrator_module_imports_an_application_package():
    mods = sorted(ORCH.glob("*.py"))
    assert {"master.py", "plan.py", "unit.py", "fmi2.py", "inprocess.py", "fmu_files.py", "ssp.py"} <= {
        m.name for m in mods}
    bad = [f"orchestrator/{m.name}:{line}: {name}" for m in mods for line, name in _imports(m)
           if name.split(".")[0] in APP_PACKAGES]
    assert not bad, "orchestrator/ must import nothing of the application: " + "; ".join(bad)


_BLOCKED = textwrap.dedent("""
    import importlib, pkgutil, sys
    BLOCKED = {blocked!r}

    class Block:
        def find_spec(self, name, path=None, target=None):
            if name.split(".")[0] in BLOCKED:
                raise ImportError(f"{{name}} is blocked: orchestrator imported it")
            return None

    sys.meta_path.insert(0, Block())
    import orchestrator
    for m in pkgutil.iter_modules(orchestrator.__path__):
        if m.name != "libcosim_engine":  # needs libcosimpy, an optional engine
            importlib.import_module(f"orchestrator.{{m.name}}")
    import orchestrator.libcosim_engine  # its module level too (libcosimpy is imported when it runs)
    {run}
    print("ok", sorted(n for n in sys.modules if n.split(".")[0] in BLOCKED))
""")


def test_orchestrator_imports_and_runs_with_the_application_packages_blocked():
    """Every module of orchestrator/ imported, and an in-process system run, in a process
    where importing fmus or any uvmms package raises."""
    run = ("from tests.test_unit_interface import _loop; from orchestrator.run import run_system; "
           "r = run_system(_loop(), step_size=0.1, stop_time=1.0, signals=['int.x']); assert r.data.shape == (11, 2)")
    code = _BLOCKED.format(blocked=APP_PACKAGES, run=run)
    env = {**os.environ, "PYTHONPATH": f"{ROOT}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, env=env, timeout=120)
    assert r.returncode == 0 and r.stdout.strip() == "ok []", r.stderr[-2000:]


# ---------------------------------------------------------------- FMU <-> in-process
@pytest.fixture(scope="module")
def paper_6_5_short():
    """6.5's system (first 0.3 s: 30 steps of 10 ms) and its FMU run, recorded every step."""
    from uvmms_control import load_scenario
    from uvmms_cosim.scenario_run import scenario_system

    sc = dataclasses.replace(load_scenario(ROOT / "scenarios" / "paper_6_5.yaml"), stop_time=0.3)
    ss = scenario_system(sc)
    return sc, ss, _run(sc, ss, ss.system)


def _run(sc, ss, system):
    from uvmms_cosim.scenario_run import control_peak_signals

    return run_system(system, step_size=ss.step_size, stop_time=sc.stop_time, start_time=sc.start_time,
                      signals=ss.signals, record_interval=ss.step_size, peaks=control_peak_signals(sc))


@pytest.mark.integration
@pytest.mark.parametrize("name", ["arm2", "vehicle", "arm2_controller"])
def test_an_fmu_and_its_in_process_unit_are_interchangeable(paper_6_5_short, name):
    """One unit of 6.5 (an arm and the vehicle: coupled, saved and restored by the
    predictor-corrector; a joint controller: sampled data) replaced by the same adapter
    class run in this process through the Unit protocol (tests/inprocess_slave.py): every
    recorded signal (116: the vehicle's pose and twist, joints, torques, reactions, end
    effectors, references) and the control peaks equal bit for bit over 30 steps, with
    the in-process unit doing the work (its own step count)."""
    from fmus.build import plant_units
    from tests.inprocess_slave import SlaveFactory
    from uvmms_cosim.scenario_run import controller_units

    sc, ss, fmu_run = paper_6_5_short
    spec = {u.name: u for u in plant_units(sc.system_path) + controller_units(sc)}[name]
    factory = SlaveFactory(spec, ss.units[name])
    comps = [dataclasses.replace(c, fmu="", unit=factory) if c.name == name else c for c in ss.system.components]
    swapped = _run(sc, ss, dataclasses.replace(ss.system, components=comps))
    assert len(factory.made) == 1 and factory.made[0].slave._time == pytest.approx(sc.stop_time)
    assert swapped.columns == fmu_run.columns and len(fmu_run.columns) == 1 + 116
    assert fmu_run.data.shape == (31, 117) and np.array_equal(swapped.data, fmu_run.data)
    peaks = fmu_run.info["control_peaks"]  # the peak observer reads the in-process unit alike
    assert len(peaks) >= 16 and swapped.info["control_peaks"] == peaks
    moving = [c for j, c in enumerate(fmu_run.columns) if np.ptp(fmu_run.data[:, j]) > 0]
    assert len(moving) > 60  # the run moves: joints, torques, the vehicle


def test_an_event_reinitialises_a_unit_at_a_communication_point():
    """``orchestrator.events``: an event source returning {unit: start values} at t = 0.3 s
    has the master reset that unit, start it at t from those values, sweep, and restart the
    algorithm (the predictor-corrector forgets its history: no extrapolation across the
    event). The integrator jumps to 5 at exactly t = 0.3 and then follows x' = k x again
    (explicit Euler, exact float recurrence); a source returning None changes nothing."""
    from orchestrator.master import Execution

    class Jump:
        def __init__(self):
            self.seen = []

        def check(self, ex, t):
            self.seen.append(t)
            return {"int": {"x0": 5.0}} if abs(t - 0.3) < 1e-12 else None

    H, k = 0.1, -2.0
    for algorithm in ("jacobi", "gauss-seidel", "predictor-corrector"):
        src = Jump()
        with Execution(_loop(1.0, k), step_size=H, algorithm=algorithm, events=[src]) as ex:
            ex.initialize(1.0)
            restarts, restart = [], ex.algo.restart
            ex.algo.restart = lambda: (restarts.append(ex.time), restart())
            xs = [ex.units[0]["x"]]
            while ex.k < 10:
                ex.step()
                xs.append(ex.units[0]["x"])
        assert restarts == pytest.approx([0.3])
        if algorithm == "predictor-corrector":
            assert ex.algo.cv_prev is not None
        assert src.seen[:4] == pytest.approx([0.0, 0.1, 0.2, 0.3])
        assert xs[3] != 5.0 and xs[4] != xs[3] + H * k * xs[3]  # the event acted between the steps
        if algorithm != "jacobi":  # the sweep after the event feeds u = k * 5 to the step from 0.3
            assert xs[4] == 5.0 + H * k * 5.0, (algorithm, xs)
