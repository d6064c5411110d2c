"""Issue 24: pick-up and release as events at communication points, the grasp tolerance,
the payload in the feed-forward, the monolithic reference's refusals.

The FMU runs use scenarios/workclass_pickup.yaml (a work-class vehicle, two 6-joint
arms; the left one picks a 2 kg box from a world fixture and releases it; the right one
holds), shortened to 0.12 s with the pick-up at 0.04 s and the release at 0.08 s, so that
both events and the carried stretch are inside a few seconds of FMU time. The full case
(1 s and 3 s, 5 s) is ``scripts/payload_events_check.py`` (measured, predictor-corrector:
1.4e-8 rad joints, 1.8e-9 m vehicle; Gauss-Seidel 3.4e-6 rad, 3.1e-7 m; Jacobi 4.2e-4
rad, 1.6e-5 m).
"""
import dataclasses

import numpy as np
import pytest

from tests.conftest import ROOT
from uvmms_control import load_scenario

WORKCLASS = ROOT / "scenarios" / "workclass_pickup.yaml"
T1, T2, T_END = 0.04, 0.08, 0.12


def _short(**payload):
    sc = load_scenario(WORKCLASS)
    return dataclasses.replace(sc, stop_time=T_END, payload=dataclasses.replace(
        sc.payload, **{"pickup_time": T1, "release_time": T2, **payload}))


@pytest.fixture(scope="module")
def workclass():
    from uvmms_control.payload_reference import run_monolithic_payload
    from uvmms_cosim.scenario_run import monolithic_columns, run_scenario_cosim

    sc = _short()
    res, states, J, ev = run_monolithic_payload(sc, with_impulse=True, with_events=True)
    return sc, run_scenario_cosim(sc), monolithic_columns(sc, res), states, ev


@pytest.mark.integration
def test_pickup_and_release_fmus_match_monolithic(workclass):
    """Predictor-corrector against the monolithic reference through both events: bound
    1e-6 rad / 1e-7 m (issue: 1e-4 over 5 s; measured here 1.5e-8 rad, 1.8e-9 m), the
    events in the same step with the same impulse and energy loss (1e-4 relative,
    measured 3.7e-5: the box is at rest on its fixture, so the impulse is I_p times the
    jaw's small twist at t1 (~1e-3), whose 1e-8 coupling error is 1e-5 of it), and the
    payload's path (1e-6 m; measured 1.1e-8 m)."""
    from uvmms_cosim.scenario_run import compare

    sc, co, mono, states, ev = workclass
    err = compare(sc, co, mono)
    P = np.column_stack([co.column(f"payload.p_{i}") for i in (1, 2, 3)])
    e_pl = float(np.max(np.abs(P - states[:, :3])))
    print(err, e_pl)
    assert err["joints_rad"] < 1e-6 and err["position_m"] < 1e-7 and e_pl < 1e-6
    ce = co.info["events"]
    assert [e["event"] for e in ce] == [e["event"] for e in ev] == ["pick-up", "release"]
    for a, b in zip(ce, ev):
        assert a["time"] == pytest.approx(b["time"], abs=1e-12)
        np.testing.assert_allclose(a["impulse"], b["impulse"], rtol=1e-4, atol=1e-12)
        assert a["energy_lost"] == pytest.approx(b["energy_lost"], rel=1e-4, abs=1e-15)
    assert ce[0]["energy_lost"] > 0 and ce[1]["energy_lost"] == 0.0
    for e in (ce[0], ev[0]):  # the capture's energy before it, in both approaches (its loss is a share of it)
        assert e["energy_before"] > e["energy_lost"] > 0
    assert ce[0]["energy_before"] == pytest.approx(ev[0]["energy_before"], rel=1e-4)
    t, carried = co.column("time"), co.column("payload.carried")
    assert np.array_equal(carried, ((t > T1 + 1e-9) & (t <= T2 + 1e-9)).astype(float))
    # held by the fixture before the pick-up: the box did not move
    i1 = int(np.searchsorted(t, T1 - 1e-9))
    assert np.max(np.abs(P[:i1 + 1] - P[0])) == 0.0


@pytest.mark.integration
def test_event_summary(workclass):
    """The summary's per-event lines: time, jaw distance, impulse, energy lost, jumps."""
    from uvmms.release_summary import payload_summary

    sc, co, *_ = workclass
    entries, lines = payload_summary(co.columns, co.data, sc.payload, co.info["events"])
    text = "\n".join(lines)
    print(text)
    assert "event pick-up" in text and f"at t = {T1:g} s: jaw" in text and "energy lost" in text
    assert "jumps: vehicle" in text and "event release" in text
    e = co.info["events"][0]
    assert f"% of {e['energy_before']:.3e} J)" in text  # the loss as a share of the energy before the capture
    assert entries["events"][0]["event"] == "pick-up"


@pytest.mark.integration
def test_pickup_far_from_the_jaw_does_not_happen_and_strict_fails():
    """The box 0.5 m from the jaw: no pick-up; the run says so once, with the distance
    (0.5 m: the jaw holds still to ~1e-4 m before t1); the box stays on its fixture; the
    summary shows it. With ``strict`` the run fails with that message, naming the payload
    unit and the time, the rows before kept."""
    from orchestrator.master import SimulationError
    from uvmms.release_summary import payload_summary
    from uvmms_control.payload_reference import PayloadReferenceError, run_monolithic_payload
    from uvmms_cosim.scenario_run import run_scenario_cosim

    far = {"position": (load_scenario(WORKCLASS).payload.free_start(load_scenario(WORKCLASS).model,
                                                                    load_scenario(WORKCLASS).x0())[:3]
                        + [0.0, 0.5, 0.0]).tolist()}
    sc = dataclasses.replace(_short(initial_state=far), stop_time=0.06)
    co = run_scenario_cosim(sc)
    notes = [n for n in co.info["notes"] if n.startswith("payload: not picked up")]
    assert len(notes) == 1, co.info["notes"]
    assert "at t = 0.04 s" in notes[0] and "0.5 m" in notes[0], notes
    assert not co.column("payload.carried").any()
    _, lines = payload_summary(co.columns, co.data, sc.payload, co.info["events"])
    assert any("NOT picked up" in ln and "0.5 m" in ln for ln in lines), lines
    _, _, ev = run_monolithic_payload(sc, with_events=True)
    assert ev[0]["event"] == "missed pick-up" and ev[0]["distance"] == pytest.approx(0.5, abs=1e-3)
    strict = dataclasses.replace(sc, payload=dataclasses.replace(sc.payload, strict=True))
    with pytest.raises(SimulationError, match=r"not picked up at t = 0.04 s.*0.5 m") as exc:
        run_scenario_cosim(strict)
    assert exc.value.unit == "payload" and exc.value.time == pytest.approx(T1)
    assert exc.value.partial is not None and len(exc.value.partial.data) > 0
    with pytest.raises(PayloadReferenceError, match="not picked up"):
        run_monolithic_payload(strict)


def test_pickup_after_waits_for_the_grasp_frame():
    """``pickup: {after: t}``: the first communication point from t on where the jaw is
    within tolerance. The box starts free 15 mm above its carried pose, sinking at 5 cm/s
    and falling (no fixture; 2 kg in 1 L): at t = 0.04 s it is still more than the 5 mm
    tolerance away, and it is picked up once it comes within 5 mm (monolithic reference); with
    ``pickup: {at: 0.04}`` it is not picked up at all."""
    from uvmms_physics.spatial import quat_to_rot
    from uvmms_control.payload_reference import run_monolithic_payload

    sc0 = load_scenario(WORKCLASS)
    x = sc0.payload.free_start(sc0.model, sc0.x0())
    R = quat_to_rot(x[3:7])
    init = {"position": x[:3] - [0.0, 0.0, 0.015], "twist": np.r_[0.0, 0.0, 0.0, R.T @ [0.0, 0.0, 0.05]]}
    base = dict(initial_state=init, fixture="none", tolerance=(0.005, 0.2), release_time=np.inf)
    sc = dataclasses.replace(_short(pickup_after=True, **base), stop_time=0.4)
    _, _, ev = run_monolithic_payload(sc, with_events=True)
    print(ev)
    assert ev[0]["event"] == "pick-up" and 0.04 < ev[0]["time"] < 0.4 and ev[0]["distance"] <= 0.005
    sc = dataclasses.replace(_short(**base), stop_time=0.06)
    _, _, ev = run_monolithic_payload(sc, with_events=True)
    assert ev[0]["event"] == "missed pick-up" and ev[0]["distance"] > 0.005


def test_feedforward_holds_the_wrist_with_the_payload():
    """The 6-joint arm carrying the 2 kg box in a hold (1 s, monolithic reference; the FMU
    controller is the same code, and the FMU run above agrees with it through the
    events): every joint within 2 deg of its reference with the payload in the
    feed-forward, the wrist's K_P a tenth of the scenario's (measured 0.35 deg); without it
    the wrist sags (measured 2.7 deg over 1 s)."""
    from uvmms_control.payload_reference import run_monolithic_payload

    sc = load_scenario(WORKCLASS)
    soft = np.array([1, 1, 1, 0.1, 0.1, 0.1])  # a soft wrist (K_P / 10): its hold rests on the feed-forward
    sc = dataclasses.replace(sc, arms=tuple(dataclasses.replace(a, kp=a.kp * soft) for a in sc.arms))
    carried = dataclasses.replace(sc.payload, pickup_time=np.inf, release_time=np.inf, fixture="none")
    ref = np.array([0, 0.3, 0.6, 0, 0.6, 0])
    worst = {}
    for ff in (True, False):
        s = dataclasses.replace(sc, stop_time=1.0, payload=dataclasses.replace(carried, feedforward=ff))
        res, _ = run_monolithic_payload(s)
        worst[ff] = float(np.degrees(np.max(np.abs(res.x[:, 13:19] - ref))))
    print(worst)
    assert worst[True] < 2.0
    assert worst[False] > 2.0  # the same hold without it: out of the 2 deg


@pytest.mark.parametrize("edit,field", [
    ("both", None),
    ("environment", "environment.fluid_velocity"),
    ("signal", "payload.release_signal"),
    ("current", "current"),
    ("link", None),
    ("payload", None),
])
def test_monolithic_refusals_name_the_field(tmp_path, edit, field):
    """Each refusal of the monolithic reference names the field that causes it: the
    system's current, the scenario's current, a release on a unit's output. Drag on the
    payload, on the arm's last link or on both is merged exactly, each part's about its
    own frame (``test_both_drags_merge_exactly``): no refusal."""
    import yaml

    from uvmms_control.payload_reference import monolithic_problem

    sysd = yaml.safe_load((ROOT / "systems" / "workclass_two_arms.yaml").read_text())
    scd = yaml.safe_load(WORKCLASS.read_text())
    if edit in ("link", "both"):
        link = sysd["manipulators"][0]["joints"][5]["link"]
        for k in ("added_inertia", "linear_damping", "angular_damping"):
            link.pop(k)
        link["shape"] = {"type": "cylinder", "radius": 0.04, "length": 0.1, "axis": "z"}
        link.pop("volume")
    if edit in ("payload", "both"):
        scd["payload"]["body"]["shape"]["drag_coefficients"] = [1.0, 1.0, 1.0]
    if edit == "environment":
        sysd["environment"]["fluid_velocity"] = [0.1, 0.0, 0.0]
    elif edit == "signal":
        scd["payload"]["release_signal"] = "references.some_output"
    elif edit == "current":
        scd["current"] = {"type": "constant", "velocity": [0.1, 0.0, 0.0]}
    (tmp_path / "sys.yaml").write_text(yaml.safe_dump(sysd))
    scd["system"] = str(tmp_path / "sys.yaml")
    (tmp_path / "sc.yaml").write_text(yaml.safe_dump(scd))
    msg = monolithic_problem(load_scenario(tmp_path / "sc.yaml"))
    print(msg)
    if field is None:
        assert msg is None, msg
        return
    assert msg is not None and f": {field}" in msg.split(": the monolithic")[0] + ": the monolithic", msg


@pytest.mark.parametrize("pickup,field", [
    ({"after": 1.0, "at": 1.0}, "payload.pickup"),
    ({"at": 1.0, "tolerance": {"position": -1}}, "payload.pickup.tolerance.position"),
    ({"at": 1.0, "strict": "yes"}, "payload.pickup.strict"),
])
def test_bad_pickup_is_named(tmp_path, pickup, field):
    import yaml

    from uvmms_control import ScenarioFileError

    d = yaml.safe_load(WORKCLASS.read_text())
    d["system"] = str(ROOT / "systems" / "workclass_two_arms.yaml")
    d["payload"]["pickup"] = pickup
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(d))
    with pytest.raises(ScenarioFileError) as exc:
        load_scenario(path)
    assert any(line.startswith(f"{path}: {field}:") for line in str(exc.value).splitlines()), str(exc.value)


@pytest.mark.integration
def test_carried_payload_free_motion_conserves_momentum_and_energy(tmp_path):
    """The paper system without gravity or damping, a 1 kg tool carried at arm 1, every
    body moving, 0.2 s at 2 ms through the FMUs (predictor-corrector): the total momentum
    and kinetic energy drift by at most 2e-9 relative with the ``quadratic`` corrector
    (third order, measured 4e-10: the first step, still linear, is most of it). The
    default linear corrector drifts 1.5e-8 here (its local error O(H^3): 2.3e-10 per step),
    so the bound tells them apart. Over the issue's 5 s: scripts/payload_free_motion.py
    --interpolation quadratic (6.1e-10 momentum, 1.1e-9 energy; linear: 6.6e-8, 1.1e-7,
    and 7.0e-8, 1.2e-7 for the same system without the tool)."""
    from scripts.payload_free_motion import drift, free_motion_scenario
    from uvmms_cosim.scenario_run import run_scenario_cosim

    sc = free_motion_scenario(tmp_path, 0.2, 0.002, True)
    co = run_scenario_cosim(sc, options={"interpolation": "quadratic"})
    assert co.info["algorithm_options"] == {"interpolation": "quadratic"}
    dh, dE = drift(sc, co)
    print(dh, dE)
    assert dh < 2e-9 and dE < 2e-9


def test_unknown_interpolation_is_named():
    """The predictor-corrector's option names the bad value and the allowed ones."""
    from types import SimpleNamespace

    from orchestrator.algorithms import PredictorCorrector

    ex = SimpleNamespace(plan=SimpleNamespace(coupled=[], others=[], cv=np.zeros(3)), units=[], corrections=1,
                         options={"interpolation": "cubic"})
    with pytest.raises(ValueError, match="unknown interpolation 'cubic'. Must be one of 'linear', 'quadratic'"):
        PredictorCorrector(ex).initialize()


@pytest.mark.integration
def test_both_drags_fmus_match_monolithic(tmp_path):
    """Quadratic damping on arm 1's last link (a cylinder shape's default drag) and on the
    carried tool (its shape's default drag), the paper system in free motion (no gravity,
    every body moving; scripts/payload_free_motion.py), 0.1 s at 2 ms: the FMUs (the
    payload its own unit) against the monolithic reference (the two merged, each drag
    about its own frame): joints within 1e-6 rad (measured 1e-8); the monolithic run with
    the tool's drag dropped from the merged link is 100 times further from the FMUs."""
    import yaml

    import uvmms_physics as up
    from scripts.payload_free_motion import TOOL, free_motion_scenario
    from uvmms_control.payload_reference import run_monolithic_payload
    from uvmms_cosim.scenario_run import compare, monolithic_columns, run_scenario_cosim
    from uvmms_physics import coarse
    from uvmms_physics.payload import merged_last_link, payload_body

    tool = {k: v for k, v in TOOL.items()}
    tool["shape"] = {k: v for k, v in TOOL["shape"].items() if "drag" not in k}  # the default drag
    sc = free_motion_scenario(tmp_path, 0.1, 0.002, True, tool=tool)
    d = yaml.safe_load(open(sc.system_path).read())
    link = d["manipulators"][0]["joints"][-1]["link"]
    for k in ("added_inertia", "linear_damping", "angular_damping", "volume"):
        link.pop(k, None)
    link["shape"] = {"type": "cylinder", "radius": 0.03, "length": 0.12, "axis": "x"}
    (tmp_path / "drag.yaml").write_text(yaml.safe_dump(d))
    raw = yaml.safe_load((tmp_path / "free_motion.yaml").read_text())
    raw["system"] = str(tmp_path / "drag.yaml")
    (tmp_path / "both.yaml").write_text(yaml.safe_dump(raw))
    sc = load_scenario(tmp_path / "both.yaml")
    res = run_monolithic_payload(sc)[0]
    co = run_scenario_cosim(sc)
    err = compare(sc, co, monolithic_columns(sc, res))["joints_rad"]
    merged = merged_last_link(sc.model.spec, 0, sc.payload.body, sc.payload.port(sc.model)[1:])
    one = merged.arms[0].joints[-1].link
    assert len(one.hydrodynamics.extra_quadratic) == 1
    one = dataclasses.replace(one, hydrodynamics=dataclasses.replace(one.hydrodynamics, extra_quadratic=()))
    single = dataclasses.replace(merged, arms=(dataclasses.replace(merged.arms[0], joints=merged.arms[0].joints[:-1]
                                 + (dataclasses.replace(merged.arms[0].joints[-1], link=one),)),) + merged.arms[1:])
    nq = sc.model.nq
    ctrl = lambda t, x: coarse.Inputs(tau=np.zeros(nq), w_thr=np.zeros(6))  # noqa: E731 (passive, free motion)
    res1 = coarse.simulate(up.build_model(single), sc.x0(), sc.stop_time, sc.integration_step, ctrl,
                           control_dt=sc.step_size, record_dt=sc.record.interval)
    gap = compare(sc, co, monolithic_columns(sc, res1))["joints_rad"]
    print(err, gap)
    assert payload_body(tool).hydrodynamics is not None
    assert err < 1e-6 and gap > 100 * err
