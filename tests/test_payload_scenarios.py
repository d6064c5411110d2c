"""A payload picked up and released from scenario files: the FMUs (refined approach) against
the monolithic reference, the pick-up's impulse against the momentum bookkeeping, a
release on another unit's output, the SSP package of the refined approach with a payload
run by our orchestrator, the payload in the summary, the plots and the animation, and
bad payload keys named by file and field.

One short co-simulation of scenarios/payload_pickup.yaml (pick-up at 0.04 s, release at
0.08 s, 0.12 s) serves most tests (module fixture)."""
import dataclasses
import json
import re

import numpy as np
import pytest

from tests.conftest import ROOT
from tests.file_edits import edited_scenario
from uvmms_control import ScenarioFileError, load_scenario

pytestmark = pytest.mark.integration
PICKUP = ROOT / "scenarios" / "payload_pickup.yaml"
T1, T2, T_END = 0.04, 0.08, 0.12


def _short(sc, **payload):
    return dataclasses.replace(sc, stop_time=T_END, payload=dataclasses.replace(
        sc.payload, **{"pickup_time": T1, "release_time": T2, **payload}))


@pytest.fixture(scope="module")
def pickup():
    """(scenario, its co-simulation, monolithic result, payload states, impulse)."""
    from uvmms_control.payload_reference import run_monolithic_payload
    from uvmms_cosim.scenario_run import run_scenario_cosim

    sc = _short(load_scenario(PICKUP))
    res, states, J = run_monolithic_payload(sc, with_impulse=True)
    return sc, run_scenario_cosim(sc), res, states, J


def test_pickup_scenario_fmus_match_monolithic(pickup):
    """Refined approach (13 plant FMUs and the payload FMU) against the monolithic
    reference (bare system and a free body until t1, the sample merged into arm 1's last
    link until t2, then bare again). Measured 3.0e-7 rad joints, 7.6e-8 rad attitude,
    6.8e-8 m vehicle, 1.5e-7 m on the sample's path; bounds 10x those (3e-6 rad, 1e-6 rad,
    1e-6 m, 2e-6 m), far inside issue 13's 1e-3. The switching times themselves are
    checked on ``payload.carried``. The sample is free until t1 (it sinks at 5 cm/s:
    2 mm by t1), carried until t2, then free again."""
    from uvmms_cosim.scenario_run import compare, monolithic_columns

    sc, co, res, states, _ = pickup
    err = compare(sc, co, monolithic_columns(sc, res))
    P = np.column_stack([co.column(f"payload.p_{i}") for i in (1, 2, 3)])
    e_pl = float(np.max(np.abs(P - states[:, :3])))
    print(err, e_pl)
    assert err["joints_rad"] < 3e-6 and err["attitude_rad"] < 1e-6 and err["position_m"] < 1e-6
    assert e_pl < 2e-6
    t, carried = co.column("time"), co.column("payload.carried")
    assert np.array_equal(carried, ((t > T1 + 1e-9) & (t <= T2 + 1e-9)).astype(float))
    i1 = int(np.searchsorted(t, T1 - 1e-9))
    assert P[i1, 2] - P[0, 2] == pytest.approx(0.05 * T1, rel=1e-3)  # sank freely at 5 cm/s (neutral, no drag)


def test_pickup_impulse_is_the_momentum_bookkeeping(pickup):
    """The recorded impulse (the payload's momentum change at the pick-up, port axes) is
    the inelastic impact of the whole system (``uvmms_physics.impulse.capture``) at the
    state recorded at t1 (the row at t1 is the left limit: before the event): the
    vehicle's and the joints' velocities jump too. From the record's values (the vehicle's
    attitude through its recorded roll, pitch, yaw: 1e-15): measured 2e-10 relative,
    bound 1e-8. It matches the monolithic reference's impulse (measured ~1e-8 relative:
    the two runs' states at t1 differ by their coupling error; bound 1e-6). The linear
    part is a part of the sinking sample's momentum, -(m + m_A) 0.05 m/s along its x
    (down): measured 0.89 of it, the arm and the vehicle recoiling (the impact's share
    taken by the system) and the end effector moving down itself; bound 0.8..1.
    The run's event log says the same (impulse, energy lost > 0)."""
    from uvmms_physics import spatial
    from uvmms_physics.impulse import capture
    from uvmms_physics.payload import PayloadUnit

    sc, co, _, _, J_mono = pickup
    t = co.column("time")
    i1 = int(np.searchsorted(t, T1 - 1e-9))
    J = np.array([co.column(f"payload.impulse_{i}")[i1 + 1] for i in range(1, 7)])
    assert not np.any([co.column(f"payload.impulse_{i}")[i1] for i in range(1, 7)])  # none before t1
    m = sc.model
    row = lambda n: co.column(n)[i1]  # noqa: E731
    q = np.array([row(f"{a.name}.q_{l}") for a in m.spec.arms for l in range(1, len(a.joints) + 1)])
    qd = np.array([row(f"{a.name}.qd_{l}") for a in m.spec.arms for l in range(1, len(a.joints) + 1)])
    Q = spatial.quat_from_rpy(row("vehicle.roll"), row("vehicle.pitch"), row("vehicle.yaw"))
    x = np.r_[[row(f"vehicle.p_{i}") for i in (1, 2, 3)], Q, [row(f"vehicle.nu_{i}") for i in range(1, 7)], q, qd]
    x_p = sc.payload.free_start(m, sc.x0())  # its attitude (not recorded): the start's, it does not turn
    x_p[0:3] = [row(f"payload.p_{i}") for i in (1, 2, 3)]
    x_p[7:13] = [row(f"payload.nu_{i}") for i in range(1, 7)]
    I = PayloadUnit(m.spec, sc.payload.body).I
    c = capture(m, x, sc.payload.arm, sc.payload.port(m)[1:], I, x_p)
    print(J, -c.impulse, J_mono)
    assert np.max(np.abs(J + c.impulse)) <= 1e-8 * np.max(np.abs(J)), (J, -c.impulse)
    assert np.max(np.abs(J - J_mono)) <= 1e-6 * np.max(np.abs(J)), (J, J_mono)
    m_wet = I[3, 3]  # m + added mass along the sample's x (down at t1)
    assert 0.8 < J[3] / (-m_wet * 0.05) < 1.0  # measured 0.89: the arm and vehicle recoil, the jaw moves
    ev = [e for e in co.info["events"] if e["event"] == "pick-up"]
    assert len(ev) == 1 and ev[0]["time"] == pytest.approx(T1) and ev[0]["energy_lost"] > 0
    np.testing.assert_allclose(ev[0]["impulse"], J, rtol=0, atol=1e-15)


def test_pickup_in_the_summary_plot_and_animation(pickup, tmp_path):
    """The summary says when the sample was picked up and released and how far it drifted
    after the release (the recorded path from t2 to the end, exactly); the payload figure
    draws the free stretches from the recorded positions; the animation's frames and the
    HTML page hold the free payload's recorded positions (NaN / null while carried; the
    page rounds to 1e-6 m)."""
    from uvmms.results import write_csv
    from uvmms.animation import animate, read_run, run_frames
    from uvmms.animation.video import enu
    from uvmms.payload_plot import FREE_LABEL, payload_figure
    from uvmms.release_summary import payload_summary
    from uvmms.summary import Record

    sc, co, *_ = pickup
    entries, lines = payload_summary(co.columns, co.data, sc.payload)
    s = entries["payload"]
    assert s["picked_up"] == [pytest.approx(T1)] and s["released"] == [pytest.approx(T2)]
    assert not s["carried_at_end"]
    t = co.column("time")
    P = np.column_stack([co.column(f"payload.p_{i}") for i in (1, 2, 3)])
    i2 = int(np.searchsorted(t, T2 - 1e-9))
    assert s["drift"]["displacement"] == (P[-1] - P[i2]).tolist()
    text = "\n".join(lines)
    print(text)
    assert f"picked up  at t = {T1:g} s" in text and f"released   at t = {T2:g} s" in text
    assert "drift after the release" in text and "release      at t = 0.08 s" in text

    fig = payload_figure(Record(co.columns, co.units, co.data), "pickup")
    free_lines = [ln for ax in fig.axes for ln in ax.get_lines() if ln.get_label() == FREE_LABEL]
    assert len(free_lines) == 1  # one legend entry; the stretches are lines of one colour
    drawn = [ln for ax in fig.axes[1:] for ln in ax.get_lines() if ln.get_color() == free_lines[0].get_color()
             and ln.get_linestyle() == "-"]
    after = drawn[-1]  # the last free stretch: from the release point (the last carried row) on
    np.testing.assert_array_equal(after.get_xdata(), P[i2:, 0])
    np.testing.assert_array_equal(after.get_ydata(), P[i2:, 2])

    run = tmp_path / "run"
    run.mkdir()
    write_csv(run / "signals.csv", co.columns, co.units, co.data)
    (run / "metadata.json").write_text(json.dumps({"system": str(sc.system_path), "scenario": "payload_pickup"}))
    fr = run_frames(read_run(run))
    free = co.column("payload.carried") < 0.5
    np.testing.assert_array_equal(fr.payload[free], P[free])
    assert np.isnan(fr.payload[~free]).all()
    out = animate(run, tmp_path / "anim", video="gif", video_frames=4, html_frames=None)
    assert {p.name for p in out} == {"animation.gif", "animation.html"}
    page = json.loads(re.search(r"const D = (\{.*?\});\n", (tmp_path / "anim" / "animation.html").read_text(),
                                re.S).group(1))
    pl = np.array([np.nan if v is None else v for v in page["payload"]]).reshape(-1, 3)
    np.testing.assert_allclose(pl[free], enu(P[free]), rtol=0, atol=5e-7)
    assert np.isnan(pl[~free]).all()


def test_refined_payload_ssp_runs_like_the_direct_run(pickup, tmp_path):
    """The refined approach with a payload exported as an SSP package and run by our
    orchestrator from the package equals the direct run (same FMUs, parameters,
    connections: the same computation; measured exactly 0, bound 1e-12) up to the pick-up
    at 0.04 s. The pick-up is an event of our master (``orchestrator.events``: the
    impact re-initialises the vehicle, the links and the payload), which an SSP package
    does not carry: run from the package, the payload unit picks the sample up by itself
    at t1 (no impulse on the system; a known limit, in docs/approaches.md)."""
    from orchestrator.run import run_ssp
    from uvmms_cosim.scenario_run import export_scenario_ssp

    sc, co, *_ = pickup
    short = dataclasses.replace(sc, stop_time=0.06)
    pkg = export_scenario_ssp(short, tmp_path / "pickup.ssp")
    res = run_ssp(pkg)
    assert len(res.columns) > 100 and any(c.startswith("arm1_link3.") for c in res.columns)
    from uvmms_cosim.refined import aliases

    names = aliases(sc.model)
    worst, n = 0.0, 0
    k = int(np.searchsorted(res.column("time"), T1 + 1e-9))  # the rows up to t1 (its left limit)
    for c in res.columns[1:]:
        name = names.get(c, c)
        if name in co.columns:
            worst = max(worst, float(np.max(np.abs(res.column(c)[:k] - co.column(name)[:k]))))
            n += 1
    print("ssp vs direct", worst, n)
    assert n >= len(co.columns) - 1 and worst <= 1e-12
    assert res.column("payload.carried")[-1] == 1.0  # picked up by the unit itself (no master event)


def test_release_on_a_unit_output():
    """``release_signal``: the sample of the pick-up scenario released on its own unit's
    ``carried`` output (1 from the step after the pick-up on), with no release_time: picked
    up at 0.04 s, released at the next step (0.042 s), exactly as the monolithic reference
    with release_time 0.042 s. Measured 8.6e-8 rad joints, 3.1e-9 m vehicle, 7.1e-8 m
    on the sample; bound 1e-6 rad / m (10x; a release one step later, at 0.044 s, moves
    the sample by 2.1e-6 m in the reference: measured, so the bound tells them apart). Having taken the end effector's
    twist (and pose: it snaps 2 mm up to the port at t1), the released sample no longer
    sinks at 5 cm/s: measured 5.4 mm/s over 0.05-0.06 s (the end effector's own motion:
    the arm recoiled down with the impact); bound 1 cm/s. Measured 1.6e-8 rad joints
    against the reference (the release is the master's event at 0.042 s, read from the
    signal after the sweep). The monolithic reference refuses the signal in one line naming the field."""
    from uvmms_control.payload_reference import PayloadReferenceError, run_monolithic_payload
    from uvmms_cosim.scenario_run import compare, monolithic_columns, run_scenario_cosim

    sc = dataclasses.replace(_short(load_scenario(PICKUP), release_time=np.inf, release_signal=("payload", "carried")),
                             stop_time=0.06)
    with pytest.raises(PayloadReferenceError, match=r"payload\.release_signal: the monolithic reference cannot"):
        run_monolithic_payload(sc)
    co = run_scenario_cosim(sc)
    at_time = dataclasses.replace(sc, payload=dataclasses.replace(sc.payload, release_signal=None,
                                                                   release_time=T1 + sc.step_size))
    res, states = run_monolithic_payload(at_time)
    err = compare(sc, co, monolithic_columns(sc, res))
    P = np.column_stack([co.column(f"payload.p_{i}") for i in (1, 2, 3)])
    e_pl = float(np.max(np.abs(P - states[:, :3])))
    print(err, e_pl)
    assert err["joints_rad"] < 1e-6 and err["position_m"] < 1e-6 and e_pl < 1e-6
    assert not co.column("payload.carried").any()  # carried over 0.040-0.042 s only: between the rows
    t = co.column("time")
    sink = np.diff(P[:, 2]) / np.diff(t)
    assert sink[t[1:] <= T1 + 1e-9] == pytest.approx(0.05, rel=1e-3) and np.all(np.abs(sink[t[1:] > 0.05]) < 1e-2)


def _write(tmp_path, edit, base=PICKUP):
    return edited_scenario(tmp_path, base, edit)


@pytest.mark.parametrize("edit,field,words", [
    (lambda d: d["payload"].update(pickup_time=-0.1), "payload.pickup_time", "expected a time > 0"),
    (lambda d: d["payload"].update(pickup_time=1.5), "payload.release_time", "after pickup_time 1.5 s"),
    (lambda d: d["payload"].update(pickup_time=0.0105), "payload.pickup_time", "not on the step_size grid"),
    (lambda d: d["payload"].update(release_signal="references"), "payload.release_signal", "'unit.variable'"),
    (lambda d: d["payload"]["initial_state"].update(twist=[0, 0, 1]), "payload.initial_state.twist",
     "expected 6 finite numbers"),
    (lambda d: d["payload"].update(initial_state=[0, 0]), "payload.initial_state", "expected a mapping"),
    (lambda d: d["payload"].pop("pickup_time"), "payload.initial_state", "carried from the start"),
    (lambda d: d["payload"].update(grip="hard"), "payload", "unknown key(s) ['grip']"),
])
def test_bad_pickup_keys_are_named(tmp_path, edit, field, words):
    """A bad pick-up, release or start key: one line naming the file and the field."""
    path = _write(tmp_path, edit)
    with pytest.raises(ScenarioFileError) as exc:
        load_scenario(path)
    lines = str(exc.value).splitlines()
    assert any(line.startswith(f"{path}: {field}:") and words in line for line in lines), lines


def test_release_signal_of_no_unit_is_named(tmp_path, cli):
    """A release_signal naming no unit's output, or one with a unit (the release input is
    a dimensionless command): refused before the run, naming the file, the field and what
    was expected; ``uvmms run --approach coarse`` refuses a signal release (the monolithic
    reference has no units) in one line; a payload with drag on the paper's links (no
    quadratic damping of their own) it runs (the drag kept about the payload's reference
    frame in the merged link: exact, ``tests/test_payload.py``)."""
    from uvmms_cosim.scenario_run import scenario_system

    path = _write(tmp_path, lambda d: d["payload"].update(release_signal="gripper.open"),
                  base=ROOT / "scenarios" / "payload_release.yaml")
    sc = load_scenario(path)
    with pytest.raises(ValueError, match=rf"^{re.escape(str(path))}: payload.release_signal: no unit 'gripper'"):
        scenario_system(sc)
    rad = dataclasses.replace(sc, payload=dataclasses.replace(sc.payload, release_signal=("arm1", "q_1")))
    with pytest.raises(ValueError, match=r"payload.release_signal: arm1.q_1 is in 'rad'; expected a dimensionless"):
        scenario_system(rad)
    code, err, out = cli("run", str(path), "--approach", "coarse", "--out", str(tmp_path / "out"), "--quiet")
    assert code == 2 and len(err) == 1, err  # 2: refused before a run (the CLI's usage errors)
    assert "payload.release_signal: the monolithic reference cannot release" in err[0]
    from uvmms_control.payload_reference import monolithic_problem

    drag = _write(tmp_path, lambda d: d["payload"]["body"]["shape"].pop("drag_coefficient"))  # the sphere's 0.5
    assert monolithic_problem(load_scenario(drag)) is None  # drag on the payload alone merges exactly (issue 24)


def test_builder_mirrors_the_pickup_file(tmp_path):
    """ScenarioBuilder.payload writes the file's payload section: the built scenario's
    payload equals the file's, and save() writes what load_scenario reads back."""
    import yaml

    from uvmms_control import ScenarioBuilder

    d = yaml.safe_load(PICKUP.read_text())
    b = ScenarioBuilder.from_file(PICKUP)
    pl = d["payload"]
    b.payload(pl["arm"], pl["body"], pickup_time=pl["pickup_time"], release_time=pl["release_time"],
              initial_state=pl["initial_state"], pickup=pl["pickup"])
    a, built = load_scenario(PICKUP).payload, b.build().payload
    assert (a.pickup_time, a.release_time, a.arm, a.tolerance) == (built.pickup_time, built.release_time, built.arm,
                                                                   built.tolerance)
    np.testing.assert_array_equal(a.initial_state["twist"], built.initial_state["twist"])
    back = load_scenario(b.save(tmp_path / "again.yaml")).payload
    assert back.pickup_time == 0.2 and back.release_time == 1.2 and not back.carried_at_start
    assert b.payload("arm9", pl["body"]).validate()[0][0] == "payload.arm"
