"""The tether and seabed FMUs against the monolithic reference on
scenarios/bluerov2_tether_seabed.yaml, shortened (0.6 s) and started on the bottom (the
hull's lower corners 3 mm into it) so that the tether and all contacts act from the first
step: the same cable and contact (uvmms_environment.attached) in both, the FMUs run by
our master (predictor-corrector), the reference by coarse.simulate."""
import dataclasses

import numpy as np
import pytest

from tests.conftest import ROOT
from uvmms_control import load_scenario
from uvmms_control.references import Constant

pytestmark = pytest.mark.integration
SCENARIO = ROOT / "scenarios" / "bluerov2_tether_seabed.yaml"


@pytest.fixture(scope="module")
def runs():
    from uvmms_control.monolithic import run_monolithic
    from uvmms_cosim.scenario_run import run_scenario_cosim

    sc = load_scenario(SCENARIO)
    z0 = 10.25 - 0.127 + 0.003
    sc = dataclasses.replace(sc, stop_time=0.6, initial_state=dataclasses.replace(sc.initial_state,
                             position=(0.0, 0.0, z0)), vehicle_reference={**sc.vehicle_reference, "z": Constant(z0)})
    return sc, run_monolithic(sc), run_scenario_cosim(sc)


def test_fmus_match_the_monolithic_reference(runs):
    """Measured (0.6 s, the landing's jolt at the start): 8.8e-6 m, 1.3e-5 rad attitude,
    6.8e-5 rad joints (the arm-vehicle coupling's error of the predictor-corrector master;
    the environment units' inputs and outputs are the same sampled quantities in both);
    tension within 4.4e-3 N, contact forces within 3.1e-2 N and nodes within 1.1e-5 m:
    stiffness times that position difference (1e4 N/m x 8.8e-6 m = 0.09 N). Bounds about
    3x those (the tension's 2x), far inside the issue's 1e-3 m / 1e-3 rad (the full 20 s
    run: scripts/tether_seabed_check.py)."""
    from uvmms_cosim.scenario_run import compare, monolithic_columns

    sc, res, co = runs
    err = compare(sc, co, monolithic_columns(sc, res))
    env = res.info["environment"]
    dT = np.max(np.abs(env["tether"]["T_vehicle"] - co.column("tether.T_vehicle")))
    F = np.column_stack([co.column(f"seabed.f_n_{i}") for i in range(1, 9)])
    dF = np.max(np.abs(env["seabed"]["f_n"] - F))
    X = np.column_stack([co.column(f"tether.x_node_{i}_{c}") for i in range(51) for c in (1, 2, 3)])
    dX = np.max(np.abs(env["tether"]["x_node"].reshape(len(X), -1) - X))
    print(err, dT, dF, dX)
    assert err["position_m"] < 2.5e-5 and err["attitude_rad"] < 6e-5 and err["joints_rad"] < 2e-4
    assert dT < 1e-2 and dF < 0.1 and dX < 5e-5
    assert np.all(F[0, [1, 3, 5, 7]] == pytest.approx(1e4 * 0.003))  # k delta: the lower corners at the start,
    assert np.max(F[:, [0, 2, 4, 6]]) == 0 and np.min(F[-5:, [5, 7]]) > 0  # never the upper; the front ones at the end
    assert np.min(co.column("tether.T_vehicle")) > 0.5


def test_the_wrench_on_the_vehicle_is_the_tethers_force(runs):
    """The tether FMU's force on the vehicle (world) has the magnitude it reports as the
    tension at the vehicle, and it pulls the attachment toward the cable's next node."""
    sc, _, co = runs
    F = np.column_stack([co.column(f"tether.F_{i}") for i in (1, 2, 3)])
    assert np.all(np.abs(np.linalg.norm(F, axis=1) - co.column("tether.T_vehicle")) < 1e-12)
    x49 = np.column_stack([co.column(f"tether.x_node_49_{c}") for c in (1, 2, 3)])
    x50 = np.column_stack([co.column(f"tether.x_node_50_{c}") for c in (1, 2, 3)])
    assert np.all(np.sum(F * (x49 - x50), axis=1) > 0)
