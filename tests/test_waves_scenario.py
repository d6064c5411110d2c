"""scenarios/bluerov2_waves.yaml, the first second, through the FMUs and the monolithic reference:
the same field at the same bodies (the same sea from the same seed), the same motion; the flow
differs between the vehicle and the end effector; the summary reports it per body. The whole
20 s is scripts/check_waves.py."""
import dataclasses
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def runs():
    from uvmms_control import load_scenario, run_monolithic
    from uvmms_cosim.scenario_run import monolithic_record, run_scenario_cosim

    sc = load_scenario(ROOT / "scenarios" / "bluerov2_waves.yaml")
    sc = dataclasses.replace(sc, stop_time=1.0)
    res = run_monolithic(sc)
    co = run_scenario_cosim(sc)
    names, units, data = monolithic_record(sc, res)
    return sc, res, co, (names, units, data)


@pytest.mark.integration
def test_fmus_equal_monolithic_and_the_same_sea(runs):
    """Bound 1e-3 rad / 1e-3 m (the project's); measured over 2 s: 3.2e-5 rad, 2.5e-6 m. The
    recorded flow of both equals the library's field at each run's own body positions: the
    vehicle's wave elevation to 1e-9 m (it depends on x, y, which agree to ~1e-6 m and the
    elevation's slope is < 0.05), every fluid column within 1e-4 of the other run's."""
    from uvmms_cosim.scenario_run import compare, monolithic_columns
    from uvmms_environment.flow import FlowSampler

    sc, res, co, (names, _, data) = runs
    err = compare(sc, co, monolithic_columns(sc, res))
    assert max(err.values()) < 1e-3, err
    mono = dict(zip(names, data.T))
    fluid = [c for c in co.columns if c.startswith("fluid.")]
    assert len(fluid) == 5 * 7 + 4 and all(c in mono for c in fluid)
    assert max(np.max(np.abs(co.column(c) - mono[c])) for c in fluid) < 1e-4
    # the monolithic's elevation at the vehicle: the library's at the vehicle's CoB
    from uvmms_physics import create_data
    from uvmms_physics.flow import body_points
    s, d = FlowSampler(sc.flow, sc.start_time, sc.step_size), create_data(sc.model)
    for r in (0, len(res.t) // 2, len(res.t) - 1):
        P = body_points(sc.model, d, res.x[r])
        v, a, eta = s.inputs(P, s.index(float(res.t[r])))
        assert np.array_equal(mono["fluid.eta_1"][r], eta[0]) and np.array_equal(mono["fluid.v_f_5_2"][r], v[4, 1])


@pytest.mark.integration
def test_flow_differs_between_vehicle_and_end_effector_and_summary(runs):
    from uvmms.flow_summary import flow_summary

    sc, res, co, (names, units, data) = runs
    v_veh = np.column_stack([co.column(f"fluid.v_f_1_{c}") for c in (1, 2, 3)])
    v_ee = np.column_stack([co.column(f"fluid.v_f_ee_1_{c}") for c in (1, 2, 3)])
    assert np.max(np.linalg.norm(v_veh - v_ee, axis=1)) > 1e-3  # orbital motion decays with depth
    assert np.all(np.abs(co.column("fluid.eta_1")) < 2.0)
    entries, lines = flow_summary(names, units, data, sc)
    rows = {r["body"]: r for r in entries["flow"]}
    assert set(rows) == {"vehicle", "alpha.link1", "alpha.link2", "alpha.link3", "alpha.link4",
                         "alpha end effector"}
    speed = np.linalg.norm(np.column_stack([dict(zip(names, data.T))[f"fluid.v_f_1_{c}"] for c in (1, 2, 3)]), axis=1)
    assert rows["vehicle"]["speed_peak_m_s"] == pytest.approx(speed.max(), rel=1e-15)
    assert any(ln.lstrip().startswith("alpha end effector") for ln in lines)
