"""Issue 24: a payload held in a fixture fixed to the vehicle (a tool holder) before its
pick-up. Held, it is a body at a port of the vehicle (it loads the vehicle: the FMUs hang
it at the vehicle's port F, the monolithic reference merges it into the vehicle's body);
at the pick-up it leaves the fixture with the fixture's twist (no impulse) and is
captured by the jaw (the inelastic impact of ``uvmms_physics.impulse``).

scenarios/workclass_pickup.yaml with ``fixture: vehicle``, shortened to 0.04 s with the
pick-up at 0.02 s (the box held where the jaw is at the start)."""
import dataclasses

import numpy as np
import pytest

from tests.conftest import ROOT
from uvmms_control import load_scenario

WORKCLASS = ROOT / "scenarios" / "workclass_pickup.yaml"
T1, T_END = 0.02, 0.04


@pytest.fixture(scope="module")
def held():
    from uvmms_control.payload_reference import run_monolithic_payload
    from uvmms_cosim.scenario_run import monolithic_columns, run_scenario_cosim

    sc = load_scenario(WORKCLASS)
    sc = dataclasses.replace(sc, stop_time=T_END, record=dataclasses.replace(sc.record, interval=sc.step_size),
                             payload=dataclasses.replace(
        sc.payload, pickup_time=T1, release_time=float("inf"), fixture="vehicle"))
    res, states, ev = run_monolithic_payload(sc, with_events=True)
    return sc, run_scenario_cosim(sc), monolithic_columns(sc, res), res, states, ev


@pytest.mark.integration
def test_vehicle_fixture_fmus_match_monolithic(held):
    """FMUs (predictor-corrector) against the monolithic reference, through the pick-up
    from the vehicle's fixture: joints 1e-6 rad, vehicle 1e-7 m, the payload's path 1e-7
    m (measured 1.5e-8 rad, 1.3e-9 m, 9e-9 m over 0.08 s with the pick-up at 0.04 s); the pick-up in the same step
    with the same impulse (1e-4 relative, as for the world fixture)."""
    from uvmms_cosim.scenario_run import compare

    sc, co, mono, res, states, ev = held
    err = compare(sc, co, mono)
    P = np.column_stack([co.column(f"payload.p_{i}") for i in (1, 2, 3)])
    e_pl = float(np.max(np.abs(P - states[:, :3])))
    print(err, e_pl)
    assert err["joints_rad"] < 1e-6 and err["position_m"] < 1e-7 and e_pl < 1e-7
    ce = co.info["events"]
    assert [e["event"] for e in ce] == [e["event"] for e in ev] == ["pick-up"]
    assert ce[0]["time"] == pytest.approx(T1, abs=1e-12)
    np.testing.assert_allclose(ce[0]["impulse"], ev[0]["impulse"], rtol=1e-4, atol=1e-12)


@pytest.mark.integration
def test_held_payload_moves_with_the_vehicle_and_loads_it(held):
    """Before the pick-up the recorded payload stays in the vehicle's frame where it
    started (its pose in vehicle axes constant to 1e-9 m while the vehicle moves), and
    the vehicle carries its weight: the FMUs' vehicle path is 100 times closer to the
    monolithic reference with the payload merged into the vehicle than to the bare model
    (measured 1.3e-9 m against 1.8e-6 m: the box's 9.8 N net weight over 0.02 s)."""
    import uvmms_physics as up
    from uvmms_physics import coarse
    from uvmms_control.scenario import SampledController

    sc, co, mono, res, states, ev = held
    t = co.data[:, 0]
    V = np.column_stack([co.column(f"vehicle.p_{i}") for i in (1, 2, 3)])
    rpy = np.column_stack([co.column(n) for n in ("vehicle.roll", "vehicle.pitch", "vehicle.yaw")])
    P = np.column_stack([co.column(f"payload.p_{i}") for i in (1, 2, 3)])
    before = t <= T1 + 1e-9
    rel = np.array([up.spatial.rot_from_rpy(*r).T @ (p - v) for r, v, p in zip(rpy[before], V[before], P[before])])
    assert np.max(np.abs(V[before] - V[0])) > 1e-6  # the vehicle moves ...
    assert np.max(np.abs(rel - rel[0])) < 1e-9  # ... and the payload with it
    bare = coarse.simulate(sc.model, sc.x0(), T1, sc.integration_step, SampledController(sc, step_size=sc.step_size),
                           control_dt=sc.step_size, record_dt=sc.step_size, t0=sc.start_time)
    gap = float(np.max(np.abs(bare.x[:, :3] - V[before])))
    print(gap)
    from uvmms_cosim.scenario_run import compare

    assert gap > 100 * compare(sc, co, mono)["position_m"]


@pytest.mark.parametrize("edit,field", [
    ({"fixture": "shelf"}, "payload.fixture"),
    ({"fixture": "vehicle", "initial_state": {"twist": [0, 0, 0, 0.1, 0, 0]}}, "payload.initial_state.twist"),
])
def test_bad_vehicle_fixture_is_named(tmp_path, edit, field):
    import yaml

    from uvmms_control import ScenarioFileError

    d = yaml.safe_load(WORKCLASS.read_text())
    d["system"] = str(ROOT / "systems" / "workclass_two_arms.yaml")
    d["payload"].update(edit)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(d))
    with pytest.raises(ScenarioFileError) as exc:
        load_scenario(path)
    lines = [ln for ln in str(exc.value).splitlines() if ln.startswith(f"{path}: {field}:")]
    assert lines, str(exc.value)
    if field == "payload.fixture":
        assert "vehicle" in lines[0]
