"""A payload under a ``flow`` (issue 23 item 2: the field at every body's reference point, "a
payload's too"): the payload FMU's CoB output p_b, the fluid unit serving it as one more body,
the monolithic reference evaluating the same field there (free, and carried: the payload's part
of the merged last link at its own CoB), FMUs against monolithic.

The BlueROV2 Heavy (one 4-joint arm, intermediate approach, h = 10 ms) with the neutrally
buoyant sample of scenarios/payload_pickup.yaml (a 0.1 m sphere, no drag) at the arm's jaw, in
scenarios/bluerov2_waves.yaml's flow (JONSWAP over a power-law current) or a uniformly
accelerating current; short horizons (0.2 to 0.3 s)."""
import numpy as np
import pytest
import yaml

from tests.conftest import ROOT
from uvmms_control import load_scenario

pytestmark = pytest.mark.integration
A_F = np.array([0.03, 0.01, -0.005])  # m/s^2, the uniformly accelerating current's


def _scenario(tmp_path, flow: str, stop: float, t1: float, t2: float, name: str):
    d = yaml.safe_load((ROOT / "scenarios" / "bluerov2_waves.yaml").read_text())
    d["system"] = str(ROOT / "systems" / "bluerov2_heavy.yaml")
    d["stop_time"] = stop
    pl = yaml.safe_load((ROOT / "scenarios" / "payload_pickup.yaml").read_text())["payload"]
    pl.update(arm="alpha", pickup_time=t1, release_time=t2, initial_state={"twist": [0.0] * 6},
              pickup={"tolerance": {"position": 0.1, "angle": 0.2}})
    d["payload"] = pl
    if flow == "accelerating":  # v_f = A_F t everywhere (a table current, linear: a_f = A_F on every step)
        d["flow"]["parts"] = [{"type": "uniform", "current": {
            "type": "table", "times": [0.0, 10.0], "velocity": [[0.0] * 3, (10.0 * A_F).tolist()]}}]
    path = tmp_path / name
    path.write_text(yaml.safe_dump(d))
    return load_scenario(path)


@pytest.fixture(scope="module")
def waves(tmp_path_factory):
    """(scenario, co-simulation, monolithic (result, payload states, events)): picked up at
    0.1 s, released at 0.2 s, 0.3 s in the JONSWAP sea."""
    from uvmms_control.payload_reference import run_monolithic_payload
    from uvmms_cosim.scenario_run import run_scenario_cosim

    sc = _scenario(tmp_path_factory.mktemp("pf"), "waves", 0.3, 0.1, 0.2, "waves.yaml")
    res, states, _, events = run_monolithic_payload(sc, with_impulse=True, with_events=True)
    return sc, run_scenario_cosim(sc), (res, states, events)


def test_free_neutral_payload_moves_with_an_accelerating_flow(tmp_path):
    """A neutrally buoyant sphere (no drag) free in a flow accelerating uniformly at a_f moves
    with it, through the FMUs: its velocity grows by a_f t (the Froude-Krylov force rho V a_f
    plus the added-mass reaction m_A a_f on the inertia m + m_A = rho V + m_A), so a/a_f = 1;
    it does not rotate. From the recorded twist (body axes, constant attitude) before the
    pick-up: |Delta v| / (|a_f| t) measured 1 - 1.1e-10, bound 1e-9 (issue 23); its direction
    that of a_f to 1e-9 and its displacement 0.5 a_f t^2 to 1e-12 m (measured 2e-13 m, the
    record's positions being ~5 m). Without the fluid unit's payload body it would feel no
    acceleration at all."""
    from uvmms_cosim.scenario_run import run_scenario_cosim

    sc = _scenario(tmp_path, "accelerating", 0.2, 0.15, 0.18, "acc.yaml")
    co = run_scenario_cosim(sc)
    t = co.column("time")
    keep = t < 0.15 - 1e-9  # free (the row at t1 is still free, but take the strictly free ones)
    nu = np.column_stack([co.column(f"payload.nu_{i}") for i in range(1, 7)])[keep]
    p = np.column_stack([co.column(f"payload.p_{i}") for i in (1, 2, 3)])[keep]
    tt = t[keep] - t[0]
    assert np.max(np.abs(nu[:, :3])) < 1e-12  # no rotation
    ratio = np.linalg.norm(nu[1:, 3:] - nu[0, 3:], axis=1) / (np.linalg.norm(A_F) * tt[1:])
    print("a/a_f - 1:", np.max(np.abs(ratio - 1)))
    assert np.max(np.abs(ratio - 1)) < 1e-9
    disp = p[-1] - p[0]
    assert np.allclose(disp / np.linalg.norm(disp), A_F / np.linalg.norm(A_F), rtol=0, atol=1e-9)
    assert np.allclose(disp, 0.5 * A_F * tt[-1] ** 2, rtol=0, atol=1e-12)  # (positions ~5 m: 1e-15 each)


def test_payload_under_waves_fmus_match_monolithic(waves):
    """JONSWAP sea over a sheared current, the sample picked up at 0.1 s and released at 0.2 s:
    FMUs against the monolithic reference (the payload's part of the merged link at its own
    CoB). Measured 3.6e-5 rad joints, 4.5e-6 rad attitude, 3.1e-7 m vehicle, 2.2e-5 m the
    sample's path; bound 1e-4 (3x; inside issue 23's 1e-3 rad / 1e-3 m). The same scenario
    with the sample free until 0.25 s already differs by 3.1e-5 rad (the FMUs' coupling error in
    these waves at h = 10 ms, without a payload's part in it), which the pick-up's impulse
    passes to the sample. While free (until t1) the sample's path is the monolithic one bit for
    bit: the same field at the same CoB (measured 2e-20 m, bound 1e-15 m). Both recorded a
    pick-up and a release."""
    from uvmms_cosim.scenario_run import compare, monolithic_columns

    sc, co, (res, states, events) = waves
    assert [e["event"] for e in events] == ["pick-up", "release"]
    err = compare(sc, co, monolithic_columns(sc, res))
    P = np.column_stack([co.column(f"payload.p_{i}") for i in (1, 2, 3)])
    e_pl = float(np.max(np.abs(P - states[:, :3])))
    print(err, e_pl)
    assert err["joints_rad"] < 1e-4 and err["attitude_rad"] < 1e-4 and err["position_m"] < 1e-4
    assert e_pl < 1e-4
    t = co.column("time")
    free = t < 0.1 - 1e-9
    assert np.max(np.abs(P[free] - states[free, :3])) < 1e-15
    carried = co.column("payload.carried")
    assert carried.max() == 1.0 and carried[-1] == 0.0


def test_fluid_unit_serves_the_payload(waves):
    """The fluid unit's last body is the payload: its v_f there through the FMUs equals the
    monolithic reference's field at the payload's CoB (measured 6e-8 m/s, bound 1e-6 m/s: the
    two runs' payload paths differ by their coupling error after the pick-up, 2.2e-5 m, in a
    field whose gradient is a few 1e-3 1/s here); it differs from the flow at the carrying
    link's CoB (measured 1.8e-4 m/s, bound > 1e-4: the field varies in space); the summary's
    and the flow plot's points include it."""
    from uvmms.flow_plot import flow_figure
    from uvmms.flow_summary import flow_points, flow_summary
    from uvmms.summary import Record
    from uvmms_cosim.flow_field_wiring import fluid_bodies

    sc, co, (res, _, _) = waves
    names = fluid_bodies(sc)
    assert names[-1] == "payload" and len(names) == sc.model.nb + 1
    n = len(names)
    v_co = np.column_stack([co.column(f"fluid.v_f_{n}_{c}") for c in (1, 2, 3)])
    v_mono = res.info["flow"]["v_f"][:, -1]
    v_link = np.column_stack([co.column(f"fluid.v_f_{n - 1}_{c}") for c in (1, 2, 3)])
    assert np.max(np.abs(v_co - v_mono)) < 1e-6
    assert np.max(np.abs(v_co - v_link)) > 1e-4
    cols, data = list(co.columns), co.data
    rec = Record(cols, ["1"] * len(cols), data)
    assert [p["kind"] for p in flow_points(rec, sc)].count("payload") == 1
    summary, lines = flow_summary(cols, ["1"] * len(cols), data, sc)
    assert [r["body"] for r in summary["flow"]].count("payload") == 1
    assert any(ln.strip().startswith("payload ") for ln in lines)
    fig = flow_figure(rec, sc)
    assert "the payload" in fig.get_suptitle()
    labels = [ln.get_label() for ln in fig.axes[0].get_lines()]
    assert "payload" in labels


def test_payload_cob_is_where_its_flow_is_meant():
    """PayloadUnit.cob_position (the payload FMU's p_b): p + R r_b, carried (at the port's pose,
    from the last evaluation) and free, with a CoB 5 cm off the frame's origin (a sphere would
    hide a wrong R): equal to the independent p + R(Q) r_b to 1e-15 m."""
    from uvmms_physics import spatial
    from uvmms_physics.payload import PayloadUnit, payload_body
    from uvmms_physics.system_file import parse_system

    vehicle = {"body": {"mass": 1.0, "inertia": [1.0, 1.0, 1.0], "center_of_gravity": [0, 0, 0], "volume": 0.0}}
    spec = parse_system({"format": "uvmms-system/1", "name": "t", "vehicle": vehicle,
                         "environment": {"gravity": 9.81, "fluid_density": 1000.0}})
    r_b = np.array([0.05, -0.02, 0.01])
    body = payload_body({"mass": 2.0, "inertia": [0.01, 0.02, 0.03], "center_of_gravity": [0, 0, 0],
                         "volume": 0.002, "center_of_buoyancy": r_b.tolist()})
    Q = spatial.quat_from_rpy(0.3, -0.7, 2.1)
    u = PayloadUnit(spec, body)
    u.QA[:], u.pA[:] = Q, [1.0, -2.0, 5.0]
    u.evaluate()
    assert np.allclose(u.cob_position(), u.pA + spatial.quat_to_rot(Q) @ r_b, rtol=0, atol=1e-15)
    x0 = np.r_[[0.5, 0.5, 3.0], Q, np.zeros(6)]
    free = PayloadUnit(spec, body, carried=False, x0=x0)
    assert np.allclose(free.cob_position(), x0[:3] + spatial.quat_to_rot(Q) @ r_b, rtol=0, atol=1e-15)
