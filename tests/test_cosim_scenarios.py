"""The paper's three scenarios through the FMUs (default scheme: predictor-corrector at
the scenario's macro step) against the monolithic reference (coarse approach, RK4 at
1 ms, the same sampled-data controllers at the same step).

Bound (issue): 1e-3 rad on every joint and attitude angle and 1e-3 m on vehicle position,
over the whole duration; for 6.4, whose passive arms are chaotic once the vehicle moves,
over the horizon where the reference itself is converged (measured here: the monolithic
runs at 1 ms and 0.5 ms agree to 1e-4 rad up to that horizon and then part by more than
the bound)."""
import dataclasses

import numpy as np
import pytest

from orchestrator.scenario_run import compare, monolithic_columns, run_scenario_cosim
from tests.conftest import ROOT
from uvmms_control import load_scenario, run_monolithic

pytestmark = [pytest.mark.integration, pytest.mark.slow]
BOUND_RAD, BOUND_M = 1e-3, 1e-3


def _scenario(name, stop=None):
    sc = load_scenario(ROOT / "scenarios" / f"{name}.yaml")
    return sc if stop is None else dataclasses.replace(sc, stop_time=stop)


def _mono(sc, integration_step=None):
    h = sc.step_size
    return run_monolithic(sc, step_size=h, integration_step=integration_step,
                          record_interval=h * max(1, round(sc.record.interval / h)))


@pytest.mark.parametrize("name", ["paper_6_5", "paper_6_6"])
def test_scenario_cosim_matches_monolithic(name):
    sc = _scenario(name)
    co = run_scenario_cosim(sc)
    err = compare(sc, co, monolithic_columns(sc, _mono(sc)))
    print(name, err, f"RTF {co.info['rtf']:.2f}")
    assert co.column("time")[-1] == pytest.approx(sc.stop_time)
    assert err["joints_rad"] < BOUND_RAD
    assert err["attitude_rad"] < BOUND_RAD
    assert err["position_m"] < BOUND_M


def test_scenario_6_4_matches_over_converged_horizon():
    sc = _scenario("paper_6_4", stop=24.0)
    ref = monolithic_columns(sc, _mono(sc))
    fine = monolithic_columns(sc, _mono(sc, integration_step=sc.integration_step / 2))
    joints = [k for k in ref if ".q_" in k]
    spread = np.max(np.abs(np.array([ref[k] - fine[k] for k in joints])), axis=0)
    t = ref["time"]
    converged = t[spread <= 0.1 * BOUND_RAD]
    horizon = float(converged[np.argmax(np.diff(np.r_[converged, np.inf]) > 1.5 * (t[1] - t[0]))])
    print(f"6.4: reference converged (1 ms vs 0.5 ms within 1e-4 rad) up to t = {horizon:.2f} s; "
          f"spread {spread[-1]:.3g} rad at {t[-1]:.0f} s")
    assert horizon > 12.0  # the vehicle starts moving at 2.5 s: a real stretch of swinging arms
    assert spread[-1] > BOUND_RAD  # ...and after it the reference itself is not converged
    co = run_scenario_cosim(dataclasses.replace(sc, stop_time=round(horizon / sc.step_size) * sc.step_size))
    err = compare(sc, co, ref, t_max=horizon)
    print("6.4", err)
    assert err["joints_rad"] < BOUND_RAD
    assert err["attitude_rad"] < BOUND_RAD
    assert err["position_m"] < BOUND_M
