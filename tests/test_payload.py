"""Payload and tool units: a rigid body carried at an end-effector port, released later.

Carried, the arm unit with the payload at its end-effector port, exchanged through one
sweep, equals the whole-system forward dynamics of the model with the body merged into
the last link (``payload.merged_last_link``) to 1e-10 relative (exact algebra; measured
<= 1e-13). Release and pick-up keep the momentum bookkeeping of ``uvmms_physics.payload``.
"""
import dataclasses

import numpy as np
import pytest

import uvmms_physics as up
from random_systems import random_state, random_system
from unit_sweep import sweep
from uvmms_physics.payload import CARRIED, FREE, PayloadUnit, merged_last_link, payload_body
from uvmms_physics.units import ArmUnit, VehicleUnit

# a 1 kg cylinder sampling tool from its shape (Fossen added mass; no drag, so that the
# merged reference is exact: quadratic damping does not add between bodies)
TOOL = {"mass": 1.0, "inertia": [[2e-3, 0, 0], [0, 2e-3, 0], [0, 0, 5e-4]], "center_of_gravity": [0.0, 0.0, 0.04],
        "shape": {"type": "cylinder", "radius": 0.03, "length": 0.12, "axis": "z", "center": [0.0, 0.0, 0.06],
                  "drag_coefficient": 0.0, "axial_drag_coefficient": 0.0}}


def _rel(a, b):
    return np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300)


@pytest.mark.parametrize("K,paper_tool", [(1, False), (2, False), (2, True)])
def test_carried_payload_equals_merged_last_link(K, paper_tool):
    """paper_tool: the payload with the paper's fluid model (wet inertia, linear damping
    at the CoG) instead of the shape's Fossen coefficients."""
    rng = np.random.default_rng(90 + K)
    spec = up.parse_system(random_system(rng, K, fluid=False))
    tool = payload_body(TOOL)
    if paper_tool:
        tool = dataclasses.replace(tool, hydrodynamics=None, added_inertia=np.diag([1e-4, 1e-4, 2e-5]),
                                   linear_damping=np.diag([2.0, 2.0, 1.0]), angular_damping=np.eye(3) * 0.01)
    ports = [(a.end_effector, rng.uniform(-np.pi, np.pi, 3)) for a in spec.arms]
    merged = spec
    for k in range(K - 1, K):  # the payload on the last arm only; the other arms carry none
        merged = merged_last_link(merged, k, tool, ports[k])
    model = up.build_model(merged)
    data = up.create_data(model)
    bare = up.build_model(spec)
    worst, least = 0.0, np.inf
    for _ in range(8):
        s = random_state(rng, model)
        veh = VehicleUnit(spec, np.concatenate([s["p"], s["Q"], s["nu"]]))
        veh.w_thr[:] = s["w_thr"]
        arms, chains = [], []
        for k in range(K):
            sl = model.arm_slice(k)
            has = k == K - 1
            arm = ArmUnit(spec, k, np.concatenate([s["q"][sl], s["qd"][sl]]),
                          ports=[(len(spec.arms[k].joints), *ports[k])] if has else [])
            arm.tau[:] = s["tau"][sl]
            arms.append(arm)
            chains.append([arm, PayloadUnit(spec, tool)] if has else [arm])
        # the end-effector wrench is zero here: the payload is what the end effector holds
        f_ee = np.zeros((K, 6))
        sweep(veh, chains)
        a0, qdd = up.forward_dynamics(model, data, s["p"], s["Q"], s["nu"], s["q"], s["qd"], s["tau"],
                                      s["w_thr"], f_ee)
        worst = max(worst, _rel(veh.nu_dot, a0), _rel(np.concatenate([a.qdd for a in arms]), qdd))
        # the payload matters: without it the joint accelerations differ by far more
        _, qdd0 = up.forward_dynamics(bare, up.create_data(bare), s["p"], s["Q"], s["nu"], s["q"], s["qd"],
                                      s["tau"], s["w_thr"], f_ee)
        least = min(least, _rel(qdd0, qdd))
    assert worst < 1e-10, worst
    assert least > 1e-3, least


def test_release_and_pick_up_momentum():
    """Release: the payload leaves with the port's pose and twist (no impulse): its
    momentum I v just after equals I v_C just before, to rounding (1e-15 relative).
    Pick-up: the reported impulse is I (v_C - v_p) exactly (same arithmetic), zero for a
    payload picked up at rest relative to the port. Free: a neutrally buoyant body at rest
    with its CoB at its CoG stays at rest (1e-12 m after 1 s: gravity and buoyancy cancel
    to rounding)."""
    rng = np.random.default_rng(3)
    spec = up.parse_system(random_system(rng, 1, fluid=False))
    tool = payload_body(TOOL)
    pl = PayloadUnit(spec, tool, release_time=0.01)
    Q = rng.normal(size=4)
    pl.vA[:], pl.QA[:], pl.pA[:] = rng.normal(size=6), Q / np.linalg.norm(Q), rng.normal(size=3)
    pl.evaluate()
    assert pl.mode == CARRIED and np.allclose(pl.Ma, pl.I)
    L_before = pl.I @ pl.vA
    pl.step(0.01)  # carried over [0, 0.01)
    assert pl.mode == CARRIED
    pl.step(1e-9)  # released at t = 0.01: a tiny free step
    assert pl.mode == FREE
    assert _rel(pl.I @ pl.x[7:13], L_before) < 1e-6  # 1e-9 s of free motion: |dv| ~ 1e-8 relative
    pl.evaluate()
    assert not pl.Ma.any() and not pl.b.any()
    # pick-up at t1 = 0.02 of a free payload
    pl.attach_time, pl.release_time = 0.02, np.inf
    pl.t = 0.02
    v_p = pl.x[7:13].copy()
    pl.vA[:] = rng.normal(size=6)
    pl.step(0.01)
    assert pl.mode == CARRIED
    assert np.array_equal(pl.impulse, pl.I @ (pl.vA - v_p))
    assert np.array_equal(pl.x[7:13], pl.vA)
    # released on the input: free from the next step on
    pl.release = True
    pl.step(0.01)
    assert pl.mode == FREE
    # a free, neutrally buoyant sphere at rest stays at rest
    ball = payload_body({"mass": 4 / 3 * np.pi * 0.05**3 * 1000.0,
                         "inertia": [[1e-3, 0, 0], [0, 1e-3, 0], [0, 0, 1e-3]],
                         "center_of_gravity": [0, 0, 0], "shape": {"type": "sphere", "radius": 0.05}})
    free = PayloadUnit(spec, ball, carried=False)
    for _ in range(100):
        free.step(0.01)
    assert np.max(np.abs(free.x[0:3])) < 1e-12


def test_release_scenario_fmus_match_monolithic():
    """scenarios/payload_release.yaml shortened (release at 0.06 s, stop at 0.12 s): the
    FMUs (arm 1 with an end-effector port, the payload FMU) against the monolithic
    reference (merged last link until t2, then the bare system and a free body). Bound
    1e-3 rad / 1e-3 m (issue 13); measured here 3.6e-5 rad joints, 9.1e-6 rad attitude,
    1.3e-5 m vehicle, 6.9e-8 m payload (mostly the start, where the tool's weight meets
    the unloaded controllers); over the full 2 s (release at 1 s) 2.7e-5 rad, 9.5e-6 rad,
    3.8e-5 m, 8.4e-6 m. The summary shows the vehicle's reaction."""
    from uvmms_cosim.scenario_run import compare, monolithic_columns, run_scenario_cosim
    from tests.conftest import ROOT
    from uvmms.release_summary import format_release, release_reaction
    from uvmms_control import load_scenario
    from uvmms_control.payload_reference import run_monolithic_payload

    sc = load_scenario(ROOT / "scenarios" / "payload_release.yaml")
    sc = dataclasses.replace(sc, stop_time=0.12, payload=dataclasses.replace(sc.payload, release_time=0.06))
    res, states = run_monolithic_payload(sc)
    mono = monolithic_columns(sc, res)
    co = run_scenario_cosim(sc)
    err = compare(sc, co, mono)
    P = np.column_stack([co.column(f"payload.p_{i}") for i in (1, 2, 3)])
    e_pl = float(np.max(np.abs(P - states[:, :3])))
    print(err, e_pl)
    assert err["joints_rad"] < 1e-3 and err["attitude_rad"] < 1e-3 and err["position_m"] < 1e-3
    assert e_pl < 1e-3
    carried = co.column("payload.carried")
    t = co.column("time")
    assert np.all(carried[t <= 0.06 + 1e-9] == 1.0) and np.all(carried[t > 0.06 + 1e-9] == 0.0)
    assert P[-1, 2] > P[np.searchsorted(t, 0.06), 2]  # the released tool sinks (NED z down)
    # the vehicle's reaction to the release, as the run summary shows it: arm 1's load on
    # the vehicle drops by about the tool's wet weight ((1 kg - rho V) g = 6.5 N; measured
    # 7.07 -> 1.11 N: the rest is the arm's own dynamics, bound 1 N)
    r = release_reaction(co.columns, co.data, 0.06, "arm1")
    print(r, "\n".join(format_release(r)))
    assert set(r["pose"]) == {"heave z", "roll", "pitch"}
    drop = np.linalg.norm(np.subtract(r["reaction"]["before"][3:], r["reaction"]["after"][3:]))
    wet = (1.0 - 1000.0 * sc.payload.body.volume) * 9.81
    assert abs(drop - wet) < 1.0, (drop, wet)
    assert "release" in format_release(r)[0]


def test_user_tool_fmu_replaces_the_payload_unit(tmp_path):
    """A user's gripper FMU (plain pythonfmu, tests/user_tool.py) in place of the payload
    unit of scenarios/payload_release.yaml (no release: the gripper has no release input;
    0.05 s), against our payload FMU carrying the same body (the paper's fluid model: wet
    inertia, weight and buoyancy at the CoG, no damping). Same physics, two
    implementations; but a pythonfmu FMU cannot save its state, so the master holds it
    (its coupling inputs from the start of each step: first order in that coupling, where
    ours is interpolated). Bound 1e-5 rad / m over 0.05 s (measured 6.4e-8 rad on q_1; 1.2e-7 over 0.1 s;
    whose load is the gripper; the payload bound of the issue is 1e-3). A gripper without
    b_6 is refused before the run, the connector named."""
    from uvmms_cosim.scenario_run import run_scenario_cosim, scenario_system
    from orchestrator.system import ConnectorMismatch
    from tests.conftest import ROOT
    from tests.user_tool import build_user_tool
    from uvmms_control import load_scenario

    m, V, r, Ic = 0.8, 2.0e-4, [0.0, 0.01, 0.04], [1.5e-3, 1.5e-3, 4e-4]
    body = {"mass": m, "inertia": [[Ic[0], 0, 0], [0, Ic[1], 0], [0, 0, Ic[2]]], "center_of_gravity": r,
            "volume": V, "center_of_buoyancy": r}
    sc = load_scenario(ROOT / "scenarios" / "payload_release.yaml")
    pl = dataclasses.replace(sc.payload, body=payload_body(body), body_dict=body, release_time=np.inf)
    sc = dataclasses.replace(sc, stop_time=0.05, payload=pl)
    ours = run_scenario_cosim(sc)
    fmu = build_user_tool(tmp_path / "good", "user_gripper_tool", mass=m, m_f=1000.0 * V, r=r, Ic=Ic)
    theirs = run_scenario_cosim(sc, units={"payload": fmu})
    assert "payload.p_1" not in theirs.columns  # the user's FMU has no such output: not recorded
    assert any("payload" in n for n in theirs.info["notes"])  # held, and the run says so
    worst = 0.0
    for c in theirs.columns[1:]:
        if c.startswith(("vehicle.p_", "vehicle.roll", "vehicle.pitch", "vehicle.yaw")) or ".q_" in c:
            worst = max(worst, float(np.max(np.abs(theirs.column(c) - ours.column(c)))))
    print("user tool vs payload unit", worst)
    assert worst < 1e-5
    assert np.max(np.abs(ours.column("arm1.q_1"))) > 1e-3  # the gripper's weight moves joint 1
    bad = build_user_tool(tmp_path / "bad", "user_gripper_tool_bad", mass=m, m_f=1000.0 * V, r=r, Ic=Ic,
                          drop_b=(6,))
    with pytest.raises(ConnectorMismatch, match="connector 'b_6'"):
        scenario_system(sc, units={"payload": bad})


@pytest.mark.parametrize("edit,field", [
    (lambda d: d.update(approach="fine"), "approach"),
    (lambda d: d["payload"].update(arm="arm9"), "payload.arm"),
    (lambda d: d["payload"].update(release_time=-1), "payload.release_time"),
    (lambda d: d["payload"]["body"].pop("mass"), "payload.body.mass"),
])
def test_bad_approach_or_payload_is_named(tmp_path, edit, field):
    """A bad ``approach`` or ``payload`` key: an error naming the file and the field."""
    import yaml

    from tests.conftest import ROOT
    from uvmms_control import ScenarioFileError, load_scenario

    d = yaml.safe_load((ROOT / "scenarios" / "payload_release.yaml").read_text())
    d["system"] = str(ROOT / "systems" / "paper_uvmms.yaml")
    edit(d)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(d))
    with pytest.raises(ScenarioFileError) as exc:
        load_scenario(path)
    lines = str(exc.value).splitlines()
    assert any(line.startswith(f"{path}: {field}:") for line in lines), lines


@pytest.mark.parametrize("paper_links", [True, False])
def test_carried_payload_with_drag_equals_merged_last_link(paper_links):
    """A payload with quadratic damping (a shape's default drag, about its shape's centre)
    on an arm whose last link has none: the merged link keeps that damping about the
    payload's reference frame (its M_A and D_l expressed there), which is exact. The
    units' sweep (arm with the payload at its port) equals the merged model's forward
    dynamics to 1e-10 relative at random states with large velocities (the drag matters:
    without it the accelerations differ by far more). ``paper_links`` False: the links
    are Fossen bodies without quadratic damping."""
    from random_systems import with_fossen

    rng = np.random.default_rng(7 + paper_links)
    spec = up.parse_system(random_system(rng, 1, fluid=False))
    if not paper_links:
        spec = with_fossen(spec, rng, damping=False)
    d = {k: v for k, v in TOOL.items()}
    d["shape"] = {k: v for k, v in TOOL["shape"].items() if "drag" not in k}  # the shape's default drag
    tool = payload_body(d)
    assert np.any(tool.hydrodynamics.quadratic_damping)
    port = (spec.arms[0].end_effector, rng.uniform(-np.pi, np.pi, 3))
    model = up.build_model(merged_last_link(spec, 0, tool, port))
    data = up.create_data(model)
    notool = up.build_model(merged_last_link(spec, 0, dataclasses.replace(
        tool, hydrodynamics=dataclasses.replace(tool.hydrodynamics, quadratic_damping=np.zeros(6))), port))
    worst, least = 0.0, np.inf
    for _ in range(6):
        s = random_state(rng, model)
        s["nu"], s["qd"] = s["nu"] * 4, s["qd"] * 4
        veh = VehicleUnit(spec, np.concatenate([s["p"], s["Q"], s["nu"]]))
        veh.w_thr[:] = s["w_thr"]
        arm = ArmUnit(spec, 0, np.concatenate([s["q"], s["qd"]]), ports=[(len(spec.arms[0].joints), *port)])
        arm.tau[:] = s["tau"]
        sweep(veh, [[arm, PayloadUnit(spec, tool)]])
        f_ee = np.zeros((1, 6))
        args = (s["p"], s["Q"], s["nu"], s["q"], s["qd"], s["tau"], s["w_thr"], f_ee)
        a0, qdd = up.forward_dynamics(model, data, *args)
        worst = max(worst, _rel(veh.nu_dot, a0), _rel(arm.qdd, qdd))
        _, qdd0 = up.forward_dynamics(notool, up.create_data(notool), *args)
        least = min(least, _rel(qdd0, qdd))
    print(worst, least)
    assert worst < 1e-10, worst
    assert least > 1e-6, least


def test_both_drags_merge_exactly():
    """Quadratic damping on the last link (random Fossen links with damping, each about
    its own reference frame) and on the payload (a shape's default drag): the merged link
    keeps both terms, each about its own frame (``FossenHydro.extra_quadratic``), and the
    units' sweep (the arm with the payload unit at its port) equals the merged model's
    forward dynamics to 1e-10 relative at random states with large velocities; without
    the payload's term (the one-term merge the reference used to be limited to) they
    differ by more than 1e-6."""
    from random_systems import with_fossen

    rng = np.random.default_rng(11)
    spec = with_fossen(up.parse_system(random_system(rng, 1, fluid=False)), rng, damping=True)
    assert np.any(spec.arms[0].joints[-1].link.hydrodynamics.quadratic_damping)
    d = {k: v for k, v in TOOL.items()}
    d["shape"] = {k: v for k, v in TOOL["shape"].items() if "drag" not in k}
    tool = payload_body(d)
    port = (spec.arms[0].end_effector, rng.uniform(-np.pi, np.pi, 3))
    merged = merged_last_link(spec, 0, tool, port)
    assert len(merged.arms[0].joints[-1].link.hydrodynamics.extra_quadratic) == 1
    model = up.build_model(merged)
    one = merged.arms[0].joints[-1].link
    one = dataclasses.replace(one, hydrodynamics=dataclasses.replace(one.hydrodynamics, extra_quadratic=()))
    single = up.build_model(dataclasses.replace(merged, arms=(dataclasses.replace(
        merged.arms[0], joints=merged.arms[0].joints[:-1] + (dataclasses.replace(merged.arms[0].joints[-1],
                                                                                  link=one),)),)))
    worst, least = 0.0, np.inf
    for _ in range(6):
        s = random_state(rng, model)
        s["nu"], s["qd"] = s["nu"] * 4, s["qd"] * 4
        veh = VehicleUnit(spec, np.concatenate([s["p"], s["Q"], s["nu"]]))
        veh.w_thr[:] = s["w_thr"]
        arm = ArmUnit(spec, 0, np.concatenate([s["q"], s["qd"]]), ports=[(len(spec.arms[0].joints), *port)])
        arm.tau[:] = s["tau"]
        sweep(veh, [[arm, PayloadUnit(spec, tool)]])
        args = (s["p"], s["Q"], s["nu"], s["q"], s["qd"], s["tau"], s["w_thr"], np.zeros((1, 6)))
        a0, qdd = up.forward_dynamics(model, up.create_data(model), *args)
        worst = max(worst, _rel(veh.nu_dot, a0), _rel(arm.qdd, qdd))
        least = min(least, _rel(up.forward_dynamics(single, up.create_data(single), *args)[1], qdd))
    print(worst, least)
    assert worst < 1e-10, worst
    assert least > 1e-6, least
