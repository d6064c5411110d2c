"""Real-time pacing (orchestrator/pacing.py, ``uvmms run --realtime [FACTOR]``).

The pacer's arithmetic on a scripted clock (deadlines, lateness, overruns, the warning);
a small in-process system paced for 0.5 s at factors 1 and 2 (the paced span's wall time
within 2 % of the simulated span over the factor, never shorter); a unit slower than
real time said to be unable to keep pace; scenario 6.5 paced for 1 s through the CLI
(metadata, summary, the printed line). The 20 s run of the issue is
``bench/bench_realtime.py`` (20 s of wall time is beyond the suite's budget).
"""
from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
import pytest

from orchestrator.inprocess import PythonUnit
from orchestrator.pacing import Pacer, parse_factor
from orchestrator.run import run_system
from orchestrator.system import Component, SystemStructure
from orchestrator.unit import Variable

ROOT = Path(__file__).resolve().parents[1]


class _Ex:
    def __init__(self, H):
        self.H, self.k, self.t0 = H, 0, 0.0

    @property
    def time(self):
        return self.t0 + self.k * self.H


class _Clock:
    """A scripted wall clock: ``work`` advances it (a step's cost), ``sleep`` too, plus a
    fixed overshoot (the scheduler's wake-up latency)."""

    def __init__(self, overshoot):
        self.now, self.overshoot, self.slept = 100.0, overshoot, []

    def __call__(self):
        return self.now

    def sleep(self, dt):
        self.slept.append(dt)
        self.now += dt + self.overshoot


def test_deadlines_lateness_and_overruns_on_a_scripted_clock():
    clock = _Clock(overshoot=1e-4)
    pacer = Pacer(2.0, clock=clock, sleep=clock.sleep)  # twice real time: 5 ms of wall per 10 ms step
    ex = _Ex(0.01)
    pacer.start(ex)
    pacer.observe(ex)  # start point
    work = [0.5, 0.002, 0.001, 0.009, 0.001, 0.001, 0.0045]  # s of wall per step; step 1 is the warm-up
    for w in work:
        clock.now += w
        ex.k += 1
        pacer.observe(ex)
    # deadlines d_k = w0 + (k - 1) * 0.005 from w0 = 100.5, the end of the warm-up step
    # k=2: done at d_2 - 0.003, sleeps 0.003, released 1e-4 late (the overshoot); k=3 likewise
    # k=4: 0.009 of work from d_3 + 1e-4 ends at d_4 + 0.0041: an overrun, no sleep
    # k=5: 0.001 more ends at d_5 + 1e-4: an overrun (caught up); k=6, 7: early again
    np.testing.assert_allclose(clock.slept, [0.003, 0.0039, 0.0039, 0.0004], atol=1e-9)
    np.testing.assert_allclose(pacer.lateness, [1e-4, 1e-4, 0.0041, 1e-4, 1e-4, 1e-4], atol=1e-9)
    s = pacer.summary()
    assert s["steps"] == 6 and s["overruns"] == 2
    assert s["lateness_max_s"] == pytest.approx(0.0041, abs=1e-9)
    assert s["lateness_p50_s"] == pytest.approx(1e-4, abs=1e-9)
    assert s["paced_sim_s"] == pytest.approx(0.06) and s["paced_wall_s"] == pytest.approx(clock.now - 100.5)
    assert s["warning"] is None and s["kept_pace"]  # no point a whole step (5 ms) late


def test_a_point_a_whole_step_late_is_said():
    clock = _Clock(0.0)
    pacer = Pacer(1.0, clock=clock, sleep=clock.sleep)
    ex = _Ex(0.01)
    pacer.start(ex)
    for w in [0.0, 0.0, 0.005, 0.025, 0.001]:
        clock.now += w
        pacer.observe(ex)
        ex.k += 1
    s = pacer.summary()
    assert s["overruns"] == 2 and s["lateness_max_s"] == pytest.approx(0.015, abs=1e-9)
    assert not s["kept_pace"]
    assert s["warning"].startswith("real time x1: could not keep pace: 2 of 3 steps overran their deadline "
                                   "(max lateness 15 ms, step 10 ms of wall time)")


@pytest.mark.parametrize("text, message", [
    ("0", "expected a positive finite real-time factor"), ("-1", "expected a positive finite"),
    ("inf", "expected a positive finite"), ("fast", "expected a positive number (the real-time factor)"),
])
def test_bad_factor_is_refused(text, message):
    with pytest.raises(ValueError) as err:
        parse_factor(text)
    assert str(err.value).startswith(f"--realtime '{text}': {message}")


class Plant(PythonUnit):
    VARIABLES = [Variable("u", "Real", "input", "m/s"), Variable("x", "Real", "output", "m", 1.0),
                 Variable("cost", "Real", "parameter", "s", 0.0)]

    def do_step(self, t, h):
        if self["cost"]:
            time.sleep(self["cost"])
        self["x"] = self["x"] + h * self["u"]


def _system(cost=0.0):
    return SystemStructure("paced", [Component("plant", unit=Plant, parameters={"cost": cost})], [])


@pytest.mark.parametrize("factor", [1.0, 2.0])
def test_small_system_paced_to_the_wall_clock(factor):
    pacer = Pacer(factor)
    run_system(_system(), step_size=0.01, stop_time=0.5, signals=["plant.x"], observers=[pacer])
    s = pacer.summary()
    span = 0.49 / factor  # after the warm-up step
    assert s["steps"] == 49 and s["paced_sim_s"] == pytest.approx(0.49)
    # never early; within 2 %, plus 10 ms for the last wake-up on a machine shared with other work
    # (bench/bench_realtime.py checks 20 s of 6.5 to 2 % alone)
    assert span <= s["paced_wall_s"] <= span * 1.02 + 0.01
    assert s["paced_wall_s"] == pytest.approx(span + pacer.lateness[-1], abs=1e-6)  # released at d_n + lateness
    assert 0 <= s["lateness_p50_s"] <= s["lateness_p99_s"] <= s["lateness_max_s"]


def test_unit_slower_than_real_time_cannot_keep_pace():
    pacer = Pacer(1.0)
    run_system(_system(cost=0.02), step_size=0.01, stop_time=0.1, signals=["plant.x"], observers=[pacer])
    s = pacer.summary()
    assert s["overruns"] == s["steps"] == 9
    assert s["paced_wall_s"] >= 9 * 0.02
    assert "could not keep pace: 9 of 9 steps overran their deadline" in s["warning"]


def test_cli_realtime_on_6_5_records_and_prints_the_pacing(tmp_path, cli):
    code, err, out = cli("run", ROOT / "scenarios" / "paper_6_5.yaml", "--stop", "1", "--realtime", "--out", tmp_path,
                         "--no-plots")
    assert code == 0, err
    folder = next(tmp_path.iterdir())
    meta = json.loads((folder / "metadata.json").read_text())
    rt = meta["realtime"]
    assert rt["factor"] == 1.0 and rt["steps"] == 99 and rt["paced_sim_s"] == pytest.approx(0.99)
    assert 0.99 <= rt["paced_wall_s"] <= 0.99 * 1.02 + 0.01
    assert {"lateness_p50_s", "lateness_p99_s", "lateness_max_s", "overruns", "kept_pace"} <= set(rt)
    line = [ln for ln in out.splitlines() if ln.startswith("paper_6_5: real time x1: 0.99 s simulated in ")]
    assert len(line) == 1 and "lateness per step p50" in line[0] and "p99" in line[0] and "overruns" in line[0]
    import re

    assert re.search(r"\n  real time +x1: 0\.99 s simulated in [0-9.]+ s of wall time; lateness per step p50 [0-9.]+ ms, "
                     r"p99 [0-9.]+ ms, max [0-9.]+ ms; overruns \d+ of 99 steps\n", (folder / "summary.txt").read_text())


@pytest.mark.parametrize("args, expected", [
    (["--realtime", "0"], "--realtime '0': expected a positive finite real-time factor"),
    (["--realtime", "quick"], "--realtime 'quick': expected a positive number"),
    (["--realtime", "--approach", "coarse"], "--realtime and --external run through the FMUs, not --approach coarse"),
])
def test_cli_bad_realtime_is_one_line(args, expected, tmp_path, cli):
    code, err, _ = cli("run", ROOT / "scenarios" / "paper_6_5.yaml", "--stop", "0.1", "--out", tmp_path, *args)
    assert code == 2 and len(err) == 1 and expected in err[0], err
    assert not any(tmp_path.iterdir())
