"""The tether FMU in the scenario's flow field against the monolithic reference: the
scenario of tests/test_environment_units.py (bluerov2_tether_seabed.yaml, 0.6 s, started on
the bottom) with its uniform current replaced by scripts/tether_seabed_check.py's FLOW (a
1/7 power-law current and a seeded JONSWAP sea): the tether unit and the reference
evaluate the same field at the nodes (uvmms_environment.attached.TetherRun)."""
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
    import importlib.util

    from uvmms_control.monolithic import run_monolithic
    from uvmms_cosim.scenario_run import run_scenario_cosim
    from uvmms_environment.flow_spec import make_flow

    spec = importlib.util.spec_from_file_location("tsc", ROOT / "scripts" / "tether_seabed_check.py")
    tsc = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tsc)
    sc = load_scenario(SCENARIO)
    z0 = 10.25 - 0.127 + 0.003
    sc = dataclasses.replace(sc, stop_time=0.6, initial_state=dataclasses.replace(sc.initial_state,
                             position=(0.0, 0.0, z0)), vehicle_reference={**sc.vehicle_reference, "z": Constant(z0)},
                             current=None, flow=make_flow(tsc.FLOW, gravity=sc.model.gravity))
    return sc, run_monolithic(sc), run_scenario_cosim(sc)


def test_the_tether_in_a_flow_field_matches_the_monolithic_reference(runs):
    """Bounds as tests/test_environment_units.py's (the same scenario and master; the
    field adds no coupling error: both sides sample it at the same nodes and times)."""
    from uvmms_cosim.scenario_run import compare, monolithic_columns

    sc, res, co = runs
    err = compare(sc, co, monolithic_columns(sc, res))
    env = res.info["environment"]
    dT = np.max(np.abs(env["tether"]["T_vehicle"] - co.column("tether.T_vehicle")))
    X = np.column_stack([co.column(f"tether.x_node_{i}_{c}") for i in range(51) for c in (1, 2, 3)])
    dX = np.max(np.abs(env["tether"]["x_node"].reshape(len(X), -1) - X))
    print(err, dT, dX)
    assert err["position_m"] < 2.5e-5 and err["attitude_rad"] < 6e-5 and err["joints_rad"] < 2e-4
    assert dT < 1e-2 and dX < 5e-5


def test_the_field_moves_the_tether(runs):
    """The tether FMU has no v_f input in a flow field, and the nodes' shape differs from the
    one in the uniform current's start shape: the field (not the system's still water) loads it."""
    from uvmms_environment.attached import steady_flow
    from uvmms_environment import tether as tt
    from uvmms_environment.scenario_keys import attachment_start

    sc, res, co = runs
    from fmus.environment.tether import tether_table
    from uvmms_cosim.environment_wiring import tether_data
    groups = tether_table(tether_data(sc)).groups
    assert "v_f" not in groups and "step_size" in groups  # the field inside, sampled on the step grid
    X0 = np.array([co.column(f"tether.x_node_{i}_{c}")[0] for i in range(51) for c in (1, 2, 3)]).reshape(51, 3)
    still = tt.static_shape(sc.tether.model, sc.tether.anchor, attachment_start(sc), np.zeros(3))
    v = steady_flow(sc.flow, sc.start_time)(X0)
    assert np.max(np.abs(X0 - still)) > 0.1  # the current streams it
    assert np.ptp(v[:, 0]) > 0.05  # sheared along the cable
