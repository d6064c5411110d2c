"""Units stepped in parallel (orchestrator.parallel): FMUs in a worker process give the
same numbers, bit for bit, as sequential stepping; a worker that dies ends the run with
the unit and the time, keeping the rows; the choice of ``auto`` and ``on`` is as stated.

Scenario 6.6 (2 ms step, the arms and the vehicle moving) over its first 0.03 s: 15 macro
steps, the arms in a worker, the vehicle and the references in the master, so every
sweep crosses between the processes both ways. One worker is started per test."""
import dataclasses
import multiprocessing

import numpy as np
import pytest

from orchestrator import parallel
from orchestrator.master import SimulationError
from tests.conftest import ROOT
from uvmms_control import load_scenario
from uvmms_cosim.scenario_run import run_scenario_cosim, scenario_system

pytestmark = pytest.mark.integration

STOP = 0.03


@pytest.fixture(scope="module")
def case():
    sc = dataclasses.replace(load_scenario(ROOT / "scenarios" / "paper_6_6.yaml"), stop_time=STOP)
    return sc, scenario_system(sc)


def test_parallel_is_bit_identical_to_sequential(case):
    sc, ss = case
    seq = run_scenario_cosim(sc, system=ss, parallel="off")
    par = run_scenario_cosim(sc, system=ss, parallel="on")
    assert seq.info["parallel"].startswith("off")
    assert par.info["parallel"].startswith("on: 2 processes, workers: arm"), par.info["parallel"]
    assert par.columns == seq.columns
    assert par.data.shape == seq.data.shape == (round(STOP / sc.record.interval) + 1, len(seq.columns))
    assert np.ptp(seq.data[:, seq.columns.index("arm1.q_2")]) > 0  # the arms move: the test can fail
    assert np.array_equal(par.data, seq.data)  # exactly: the same calls with the same values


def test_a_dead_worker_ends_the_run_with_unit_and_time_keeping_the_rows(case):
    """Jacobi (every input from the last step's outputs: the exchange's other path); the
    worker killed (by the test, its own child) after step 8: the run stops at the next
    exchange with the unit the worker ran and the time, and the rows up to then equal the
    sequential run's."""
    sc, ss = case

    class Kill:
        def start(self, ex):
            self.ex = ex

        def observe(self, ex):
            if ex.k == 8:
                w = next(u.worker for u in ex.units if isinstance(u, parallel.ProxyUnit))
                w.proc.kill()
                w.proc.wait()

    seq = run_scenario_cosim(sc, system=ss, parallel="off", algorithm="jacobi")
    with pytest.raises(SimulationError) as err:
        run_scenario_cosim(sc, system=ss, parallel="on", algorithm="jacobi", observers=[Kill()])
    msg = str(err.value)
    assert "worker process" in msg and "SIGKILL" in msg and "at t = 0.016 s" in msg, msg
    assert err.value.unit.startswith("arm"), err.value.unit
    part = err.value.partial.data
    assert len(part) == 2  # t = 0 and 0.01 s (recorded every 5 steps)
    assert np.array_equal(part, seq.data[:len(part)])


def test_choice_of_auto_and_on(case, monkeypatch):
    _, ss = case
    with pytest.raises(ValueError, match="Unknown parallel mode 'yes'. Must be one of 'auto', 'on', 'off'"):
        parallel.choose(ss.system, "yes")
    assert not parallel.choose(ss.system, "off").on
    on = parallel.choose(ss.system, "on", workers=1)
    moved = [n for g in on.groups for n in g]
    # the hubs (joined to the most units) stay in the master; each arm goes with its controller
    assert "vehicle" not in moved and "references" not in moved
    for k in range(1, 5):
        assert (f"arm{k}" in moved) == (f"arm{k}_controller" in moved)
    auto = parallel.choose(ss.system, "auto", n_steps=10)
    assert not auto.on and auto.reason.startswith("auto: sequential"), auto.reason  # 4 arms, 10 steps
    # a system every rule admits still steps sequentially: parallel was measured slower (docs/master.md)
    monkeypatch.setattr(parallel, "AUTO_MIN_VARIABLES", 0)
    monkeypatch.setattr(parallel.os, "getloadavg", lambda: (0.0, 0.0, 0.0))
    big = parallel.choose(ss.system, "auto", n_steps=10 ** 6)
    assert not big.on and "measured slower" in big.reason, big.reason
    monkeypatch.setattr(parallel, "AUTO_PARALLEL_MEASURED_FASTER", True)
    assert parallel.choose(ss.system, "auto", n_steps=10 ** 6).on
    monkeypatch.setattr(multiprocessing, "current_process", lambda: type("P", (), {"daemon": True})())
    assert "daemonic" in parallel.choose(ss.system, "auto").reason
    with pytest.raises(ValueError, match="daemonic"):
        parallel.choose(ss.system, "on")
