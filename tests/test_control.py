"""Unit tests of uvmms_control: references, vehicle PD and allocation, joint PID, IK,
scenario files (good and bad) and the sampled controller. Fast (a few seconds)."""
import dataclasses
import math
import re
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sl
import yaml

import uvmms_physics as up
from uvmms_physics import coarse, spatial
from uvmms_control import references as refs
from uvmms_control.ik import ArmIK, forward_position
from uvmms_control.joint_pid import JointPID, TABLE5_KD, TABLE5_KI, TABLE5_KP
from uvmms_control.scenario import (SampledController, ScenarioFileError, load_scenario, parse_scenario,
                                    run_monolithic)
from uvmms_control.vehicle_pd import VehiclePD, euler_rate_matrix, rpy_from_quat

ROOT = Path(__file__).resolve().parents[1]
SCEN = ROOT / "scenarios"


# ------------------------------------------------------------------------- references
PAPER_WINDOWS = [(2.5, 12.5), (15, 25), (27.5, 37.5), (10, 20), (25, 35), (40, 50)]


@pytest.mark.parametrize("start,end", PAPER_WINDOWS)
def test_windowed_sine_is_continuous_and_half_open(start, end):
    r = refs.Sine(amplitude=0.5, period=5.0, start=start, end=end)
    eps = 1e-9
    for edge in (start, end):
        # window edges at zeros of the sine: the jump is |r'| 2 eps = 6.3e-10 (measured); bound 2e-9
        assert abs(r.value(edge - eps) - r.value(edge + eps)) < 2e-9
    # "si start < t <= end ow offset": the formula at end, the offset at start
    assert r.rate(start) == 0.0 and r.rate(start + eps) == pytest.approx(
        0.5 * 2 * math.pi / 5 * math.cos(2 * math.pi * start / 5), rel=1e-6)
    assert r.rate(end) == pytest.approx(0.5 * 2 * math.pi / 5 * math.cos(2 * math.pi * end / 5), rel=1e-9)
    assert r.rate(end + eps) == 0.0
    assert r.value(start - 1.0) == 0.0 and r.value(end + 1.0) == 0.0
    assert r.breakpoints() == (start, end)


@pytest.mark.parametrize("ref", [
    refs.Sine(amplitude=0.5, period=5, phase=0.3, offset=0.1, start=1, end=9),
    refs.Cosine(amplitude=0.08, period=5, offset=0.11),
    refs.Cosine(amplitude=0.5, period=10, start=2, end=7),
    refs.Ramp(slope=0.5 / 20, t0=0.0),
    refs.Ramp(slope=-2.0, t0=1.0, offset=0.3, start=2.0, end=6.0),
    refs.Constant(0.7),
    refs.WrappedRamp(slope=-2 * math.pi / 10, offset=3 * math.pi / 2),
])
def test_rate_is_the_numerical_derivative(ref):
    h = 1e-6
    edges = ref.breakpoints()
    for t in np.linspace(0.013, 19.7, 157):
        if any(abs(t - e) < 10 * h for e in edges):
            continue
        num = refs.angle_error(ref.value(t + h), ref.value(t - h)) / (2 * h) if isinstance(ref, refs.WrappedRamp) \
            else (ref.value(t + h) - ref.value(t - h)) / (2 * h)
        # central difference: truncation ~h^2 = 1e-12, rounding ~eps |value| / h <= 7e-10;
        # measured 1.1e-9 at most, bound 5e-9
        assert ref.rate(t) == pytest.approx(num, rel=0, abs=5e-9), t


def test_ramp_window_holds_end_values():
    r = refs.Ramp(slope=0.5 / 20, t0=0.0, start=0.0, end=20.0)  # eq. (43) z_d with t1 = 0, t2 = 20
    assert r.value(-1) == 0.0 and r.value(20) == pytest.approx(0.5) and r.value(25) == pytest.approx(0.5)
    assert r.rate(10) == pytest.approx(0.025) and r.rate(25) == 0.0


def test_spiral_heading_wraps_and_points_at_the_centre():
    psi = refs.WrappedRamp(slope=-2 * math.pi / 10, offset=3 * math.pi / 2)
    for t in np.linspace(0, 20, 401):
        v = psi.value(t)
        assert -math.pi < v <= math.pi
        # vehicle on the spiral (x, y) = 0.5 (sin, cos)(2 pi t / 10): the heading points to (0, 0)
        x, y = 0.5 * math.sin(2 * math.pi * t / 10), 0.5 * math.cos(2 * math.pi * t / 10)
        assert refs.angle_error(v, math.atan2(-y, -x)) == pytest.approx(0.0, abs=2e-14)  # measured 2.2e-15
    assert psi.value(0.0) == pytest.approx(-math.pi / 2)


def test_angle_error_shortest_signed_difference():
    assert refs.angle_error(math.pi, -math.pi) == pytest.approx(0.0, abs=1e-15)
    assert refs.angle_error(-math.pi + 0.1, math.pi - 0.1) == pytest.approx(0.2)
    assert refs.angle_error(math.pi - 0.1, -math.pi + 0.1) == pytest.approx(-0.2)
    assert refs.angle_error(0.3, 0.1 + 4 * math.pi) == pytest.approx(0.2)
    assert refs.wrap_angle(-math.pi) == pytest.approx(math.pi)  # (-pi, pi]
    rng = np.random.default_rng(0)
    for a, b in rng.uniform(-20, 20, size=(200, 2)):
        e = refs.angle_error(a, b)
        assert -math.pi < e <= math.pi
        # rounding of a - b up to 40 rad: measured 4.8e-15; bound 5e-14 (rel_tol 0: isclose's default 1e-9 hid it)
        assert math.isclose(math.cos(e), math.cos(a - b), rel_tol=0, abs_tol=5e-14)
        assert math.isclose(math.sin(e), math.sin(a - b), rel_tol=0, abs_tol=5e-14)


def test_make_reference_forms_and_errors():
    assert refs.make_reference("pi/4", "w").value(3.0) == pytest.approx(math.pi / 4)
    s = refs.make_reference({"type": "sine", "amplitude": "pi/4", "period": 5, "start": 10, "end": 20}, "w")
    assert isinstance(s, refs.Sine) and s.to_dict()["end"] == 20
    assert refs.make_reference(s.to_dict(), "w") == s
    cases = [
        ({"type": "sinus", "amplitude": 1, "period": 1}, "w.type", "unknown reference type"),
        ({"amplitude": 1, "period": 1}, "w.type", "missing required key 'type'"),
        ({"type": "sine", "amplitude": 1}, "w.period", "missing required key"),
        ({"type": "sine", "amplitude": 1, "period": 1, "frequency": 2}, "w.frequency", "unknown key"),
        ({"type": "sine", "amplitude": "one", "period": 1}, "w.amplitude", "finite number"),
        ({"type": "sine", "amplitude": 1, "period": -5}, "w.period", "positive period"),
        ({"type": "sine", "amplitude": 1, "period": 5, "start": 3, "end": 2}, "w.end", "after its start"),
        ([1, 2], "w", "expected a number"),
    ]
    for spec, field, msg in cases:
        with pytest.raises(refs.ReferenceSpecError) as ei:
            refs.make_reference(spec, "w")
        assert any(f == field and msg in m for f, m in ei.value.problems), (spec, ei.value.problems)


# ------------------------------------------------------------------------- vehicle PD
@pytest.fixture(scope="module")
def model():
    return up.load_model(ROOT / "systems" / "paper_uvmms.yaml")


def _random_pose(rng, tilt=0.6):
    rpy = rng.uniform(-tilt, tilt, 3)
    rpy[2] = rng.uniform(-math.pi, math.pi)
    return rng.normal(size=3), spatial.quat_from_rpy(*rpy), rng.normal(size=6), rpy


def test_allocation_reproduces_the_wrench_when_unsaturated(model):
    T = model.thruster_matrix
    pd = VehiclePD(T)
    assert np.allclose(T @ pd.T_pinv, np.eye(6), rtol=0, atol=5e-14)  # T T^+ = I on the six DOF (measured 8.6e-15)
    rng = np.random.default_rng(1)
    for _ in range(20):
        p, Q, nu, _ = _random_pose(rng)
        out = pd.evaluate(p, Q, nu, rng.normal(size=6), rng.normal(size=6))
        assert not out.saturated.any()
        # rounding of T T^+ w: measured 1.5e-12 N (N m); bound 1e-11 (rtol 0: the default 1e-5 would dominate)
        assert np.allclose(out.wrench_body, out.wrench_body_cmd, rtol=0, atol=1e-11)
        assert np.allclose(up.thrust_wrench(model, out.thrust), out.wrench_body_cmd, rtol=0, atol=1e-11)


def test_saturation_is_respected(model):
    lo, hi = np.full(8, -40.0), np.full(8, 50.0)
    pd = VehiclePD(model.thruster_matrix, thrust_min=lo, thrust_max=hi)
    rng = np.random.default_rng(2)
    n_sat = 0
    for _ in range(50):
        p, Q, nu, _ = _random_pose(rng)
        out = pd.evaluate(p, Q, nu, 3 * rng.normal(size=6), 3 * rng.normal(size=6))
        assert np.all(out.thrust >= lo) and np.all(out.thrust <= hi)
        n_sat += out.saturated.any()
        assert np.array_equal(out.thrust[out.saturated] >= 50.0, out.thrust[out.saturated] > 0)
    assert n_sat > 10


def test_world_depth_mode_is_a_vertical_world_force(model):
    pd = VehiclePD(model.thruster_matrix, mode="world_depth")
    full_z = VehiclePD(model.thruster_matrix, dof_mask=[False, False, True, False, False, False])
    rng = np.random.default_rng(3)
    for _ in range(20):
        p, Q, nu, _ = _random_pose(rng, tilt=0.4)
        ref, rate = rng.normal(size=6), rng.normal(size=6)
        out = pd.evaluate(p, Q, nu, ref, rate)
        R = spatial.quat_to_rot(Q)
        n_b, f_b = out.wrench_body_cmd[:3], out.wrench_body_cmd[3:]
        f_world = R @ f_b
        assert np.allclose(n_b, 0.0, rtol=0, atol=5e-13) and np.allclose(f_world[:2], 0.0, rtol=0, atol=5e-13)  # measured 7.2e-14
        v_world = R @ nu[3:]
        fz = 300.0 * (ref[2] - p[2]) + 100.0 * (rate[2] - v_world[2])
        assert f_world[2] == pytest.approx(fz, rel=1e-12)
        assert np.allclose(out.wrench_body, out.wrench_body_cmd, rtol=0, atol=1e-11)  # unsaturated (measured 1.9e-12)
        assert np.allclose(full_z.thrust(p, Q, nu, ref, rate), out.thrust, rtol=0, atol=1e-12)  # measured 0
    with pytest.raises(ValueError, match="world_depth"):
        VehiclePD(model.thruster_matrix, mode="world_depth", dof_mask=[True] * 6)


def test_euler_rate_matrix_is_fossen(model):
    rng = np.random.default_rng(4)
    h = 1e-6
    for _ in range(10):
        rpy = rng.uniform(-1.0, 1.0, 3)
        w = rng.normal(size=3)
        R = spatial.rot_from_rpy(*rpy)
        # rotate by omega (body axes) for +-h and read the Euler angles back
        Rp = R @ sl.expm(spatial.skew(w * h))
        Rm = R @ sl.expm(spatial.skew(-w * h))
        num = (spatial.rpy_from_rot(Rp) - spatial.rpy_from_rot(Rm)) / (2 * h)
        assert np.allclose(euler_rate_matrix(rpy) @ w, num, rtol=0, atol=1e-9)  # central difference: measured 1.2e-10


def test_moment_is_mapped_with_T_transpose_not_R_transpose(model):
    kp = np.array([0, 0, 0, 300.0, 300.0, 300.0])
    pd = VehiclePD(model.thruster_matrix, kp=kp, kd=np.zeros(6))
    rng = np.random.default_rng(5)
    worst_RT = 0.0
    for _ in range(20):
        rpy = np.array([rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-3, 3)])
        Q = spatial.quat_from_rpy(*rpy)
        ref = np.r_[0, 0, 0, rpy + rng.uniform(-0.3, 0.3, 3)]
        out = pd.evaluate(np.zeros(3), Q, np.zeros(6), ref, np.zeros(6))
        e = np.array([refs.angle_error(ref[3 + i], rpy_from_quat(Q)[i]) for i in range(3)])
        m_world = 300.0 * e
        Tt = euler_rate_matrix(rpy_from_quat(Q))
        assert np.allclose(out.wrench_body_cmd[:3], Tt.T @ m_world, rtol=0, atol=1e-12)  # measured 0
        assert np.allclose(out.wrench_body_cmd[3:], 0.0, rtol=0, atol=1e-12)  # measured 0
        # virtual work: body moment . omega == Euler moment . Euler rates, for any omega
        w = rng.normal(size=3)
        assert out.wrench_body_cmd[:3] @ w == pytest.approx(m_world @ (Tt @ w), rel=1e-14)  # measured 1.6e-15
        worst_RT = max(worst_RT, np.abs(spatial.quat_to_rot(Q).T @ m_world - Tt.T @ m_world).max())
    assert worst_RT > 1.0  # R^T would be a different (and, past |yaw| = 90 deg, destabilising) map


def test_pd_signs_and_dof_mask(model):
    pd = VehiclePD(model.thruster_matrix, dof_mask=[True, False, True, False, False, True])
    Q = spatial.quat_from_rpy(0, 0, 0)
    out = pd.evaluate(np.zeros(3), Q, np.zeros(6), [1.0, 1.0, -1.0, 0.2, 0.2, 0.1], np.zeros(6))
    n_b, f_b = out.wrench_body_cmd[:3], out.wrench_body_cmd[3:]
    # measured 9.5e-16 relative (pytest.approx's default rel 1e-6 was 1e9 times that)
    assert f_b == pytest.approx([300.0, 0.0, -300.0], rel=1e-14, abs=1e-12)
    assert n_b == pytest.approx([0.0, 0.0, 30.0], rel=1e-14, abs=1e-12)
    assert pd.get_state().size == 0


# ------------------------------------------------------------------------- joint PID
def test_pid_integrator_is_forward_euler_and_saturated():
    pid = JointPID(TABLE5_KP, TABLE5_KI, TABLE5_KD, effort_limit=1.1376)
    q, qd = np.array([0.1, -0.2, 0.3]), np.array([0.01, 0.02, -0.03])
    q_ref, qd_ref = np.array([0.2, 0.1, 0.0]), np.zeros(3)
    e = q_ref - q
    tau0 = pid.torque(q, qd, q_ref, qd_ref)
    assert tau0 == pytest.approx(TABLE5_KP * e + TABLE5_KD * (qd_ref - qd))  # I_0 = 0
    assert np.array_equal(pid.torque(q, qd, q_ref, qd_ref), tau0)  # torque() changes nothing
    dt = 0.01
    for k in range(1, 6):
        tau = pid.step(q, qd, q_ref, qd_ref, dt)  # uses I_{k-1}, then advances to I_k
        assert tau == pytest.approx(TABLE5_KP * e + TABLE5_KI * (k - 1) * e * dt + TABLE5_KD * (qd_ref - qd), rel=1e-12)
        assert pid.get_state() == pytest.approx(k * e * dt, rel=1e-12)
    s = pid.get_state()
    pid2 = JointPID(TABLE5_KP, TABLE5_KI, TABLE5_KD, effort_limit=1.1376)
    pid2.set_state(s)
    assert np.array_equal(pid2.torque(q, qd, q_ref, qd_ref), pid.torque(q, qd, q_ref, qd_ref))
    assert pid.torque(q, qd, q_ref, qd_ref) == pytest.approx(TABLE5_KP * e + TABLE5_KI * 5 * e * dt
                                                             + TABLE5_KD * (qd_ref - qd), rel=1e-12)
    big = pid.torque(q, qd, q_ref + 10.0, qd_ref)
    assert np.all(np.abs(big) <= 1.1376) and big[1] == 1.1376
    with pytest.raises(ValueError):
        pid.set_state([1.0, 2.0])
    pid.reset()
    assert np.all(pid.get_state() == 0)
    assert JointPID.from_preset("table5_q1_pd").ki[0] == 0.0 and JointPID.from_preset("table5").ki[0] == 0.1


# ------------------------------------------------------------------------------- IK
def test_forward_position_matches_forward_kinematics(model):
    data = up.create_data(model)
    rng = np.random.default_rng(6)
    for _ in range(5):
        q = rng.normal(size=model.nq)
        x = coarse.initial_state(model, p=rng.normal(size=3), rpy=rng.uniform(-1, 1, 3), q=q)
        kin = up.forward_kinematics(model, data, x[:3], x[3:7], x[7:13], q, np.zeros(model.nq))
        R0 = spatial.quat_to_rot(x[3:7])
        for k in range(model.n_arms):
            pA = forward_position(model, k, q[model.arm_slice(k)])
            oTA = model.oTA[k]
            pw = x[:3] + R0 @ (oTA[:3, 3] + oTA[:3, :3] @ pA)
            assert np.allclose(pw, kin.p_ee[k], rtol=0, atol=1e-15)  # measured 8.3e-17


@pytest.mark.parametrize("arm", [0, 2])
def test_ik_round_trip(model, arm):
    ik = ArmIK(model, arm)
    rng = np.random.default_rng(7 + arm)
    for _ in range(30):
        q_true = np.array([rng.uniform(-1, 1), rng.uniform(-1.2, 1.2), rng.uniform(-2.5, -0.3)])
        target = ik.position(q_true)
        ik.set_state(q_true + rng.normal(scale=0.1, size=3))  # warm start nearby
        q = ik.solve(target)
        # converged: within the solver's own tolerance ik.tol = 1e-12 m (measured 8.5e-13 at most)
        assert np.linalg.norm(ik.position(q) - target) <= ik.tol
        assert ik.last_residual <= ik.tol


def test_ik_follows_eq44_continuously_with_analytic_rates(model):
    ik = ArmIK(model, 0)  # warm start q = 0 (the paper's initial pose)
    w = 2 * math.pi / 5
    P = lambda t: np.array([0.08 * math.sin(w * t) + 0.24, 0.0, 0.08 * math.cos(w * t) + 0.11])
    Pd = lambda t: np.array([0.08 * w * math.cos(w * t), 0.0, -0.08 * w * math.sin(w * t)])
    q_prev = None
    h = 0.01
    for t in np.arange(0.0, 10.0 + 1e-9, h):
        q, qd = ik.solve_with_rate(P(t), Pd(t))
        assert ik.last_residual <= ik.tol  # measured 1.2e-13
        assert q[2] < -0.5  # one branch throughout: elbow bent forward
        if q_prev is not None:
            assert np.abs(q - q_prev).max() < 0.05  # continuous
            assert (q - q_prev) / h == pytest.approx(qd, abs=0.02)
        q_prev = q
    # qd = J^-1 p_dot exactly
    q, qd = ik.solve_with_rate(P(1.234), Pd(1.234))
    assert np.allclose(ik.jacobian(q) @ qd, Pd(1.234), rtol=0, atol=1e-15)  # measured 2.2e-18
    s = ik.get_state()
    ik.reset()
    assert np.all(ik.get_state() == 0)
    ik.set_state(s)
    assert np.array_equal(ik.get_state(), s)


# -------------------------------------------------------------------- scenario files
def test_paper_scenarios_load_as_the_notes_read_them():
    s4, s5, s6 = (load_scenario(SCEN / f"paper_6_{i}.yaml") for i in (4, 5, 6))
    assert (s4.stop_time, s5.stop_time, s6.stop_time) == (40.0, 55.0, 20.0)
    assert all(a.mode == "passive" for a in s4.arms)
    assert s4.vehicle_controller.dof_mask.all() and s4.vehicle_controller.mode == "full"
    assert s4.vehicle_reference["y"].breakpoints() == (2.5, 12.5)
    assert s4.vehicle_reference["yaw"].breakpoints() == (15.0, 25.0)
    assert s4.vehicle_reference["x"].breakpoints() == (27.5, 37.5)
    assert s4.vehicle_reference["yaw"].amplitude == pytest.approx(math.pi / 4)
    assert np.array_equal(s4.vehicle_controller.kp, [300, 500, 300, 300, 300, 300])
    assert np.array_equal(s4.vehicle_controller.kd, np.full(6, 100.0))
    assert s5.vehicle_controller.mode == "world_depth"
    assert list(s5.vehicle_controller.dof_mask) == [False, False, True, False, False, False]
    for a in s5.arms:
        assert a.mode == "joint"
        assert [r.breakpoints() for r in a.joint_reference] == [(10, 20), (25, 35), (40, 50)]
        assert np.array_equal(a.kp, TABLE5_KP) and np.array_equal(a.kd, TABLE5_KD)
        assert np.array_equal(a.ki, [0.0, TABLE5_KI[1], TABLE5_KI[2]])  # q1 as PD (notes)
        assert np.all(a.effort_limit == 1.1376)
    assert s6.arms[0].mode == "task" and all(a.mode == "joint" for a in s6.arms[1:])
    assert all(r.value(7.3) == 0.0 for a in s6.arms[1:] for r in a.joint_reference)
    assert s6.initial_state.position == pytest.approx([0, 0.5, 0])
    assert s6.initial_state.rpy == pytest.approx([0, 0, -math.pi / 2])
    for d in ("x", "y", "z", "yaw"):  # starts on its reference
        i = ("x", "y", "z", "roll", "pitch", "yaw").index(d)
        want = s6.initial_state.position[i] if i < 3 else s6.initial_state.rpy[i - 3]
        assert s6.vehicle_reference[d].value(0.0) == pytest.approx(want, abs=1e-15)
    assert s6.vehicle_reference["z"].value(20.0) == pytest.approx(0.5)


def _write(tmp_path, data, name="bad.yaml"):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(data, sort_keys=False))
    return p


@pytest.fixture
def base65():
    d = yaml.safe_load((SCEN / "paper_6_5.yaml").read_text())
    d["system"] = str(ROOT / "systems" / "paper_uvmms.yaml")
    return d


def _problems(path):
    with pytest.raises(ScenarioFileError) as ei:
        load_scenario(path)
    text = str(ei.value)
    for line in text.splitlines():  # one line per problem, each naming the file
        assert line.startswith(f"{path}: ")
    return ei.value.problems, text


BAD_CASES = [
    ("unknown top key", lambda d: d.update(stop_tme=3), "stop_tme", "unknown key"),
    ("unknown nested key", lambda d: d["vehicle_controller"].update(gain=1), "vehicle_controller.gain", "unknown key"),
    ("missing vehicle reference", lambda d: d.pop("vehicle_reference"), "vehicle_reference.z", "missing reference"),
    ("missing joint reference", lambda d: d["arms"]["arm2"]["reference"].pop("q3"), "arms.arm2.reference.q3",
     "missing reference"),
    ("negative step", lambda d: d.update(step_size=-0.01), "step_size", "positive"),
    ("negative integration step", lambda d: d.update(integration_step=-1e-3), "integration_step", "positive"),
    ("stop before start", lambda d: d.update(start_time=60.0), "stop_time", "must be after start_time"),
    ("stop equals start", lambda d: d.update(stop_time=0.0), "stop_time", "must be after start_time"),
    ("unknown arm name", lambda d: d["arms"].update(arm7={"mode": "passive"}), "arms.arm7", "unknown arm"),
    ("arm index out of range", lambda d: d["arms"].update({5: {"mode": "passive"}}), "arms.5", "out of range"),
    ("arm twice", lambda d: d["arms"].update({1: {"mode": "passive"}}), "arms.1", "given twice"),
    ("step not dividing windows", lambda d: d.update(step_size=0.3, integration_step=0.1),
     "arms.arm1.reference.q1", "not on the step_size grid"),
    ("step not dividing run", lambda d: d.update(stop_time=55.005), "stop_time", "not a multiple of step_size"),
    ("integration step not dividing", lambda d: d.update(integration_step=0.003), "integration_step", "not a multiple"),
    ("record interval", lambda d: d["record"].update(interval=0.015), "record.interval", "not a multiple"),
    ("bad reference type", lambda d: d["vehicle_reference"].update(z={"type": "square"}), "vehicle_reference.z.type",
     "unknown reference type"),
    ("bad mode", lambda d: d["arms"]["arm1"].update(mode="dance"), "arms.arm1.mode", "unknown arm mode"),
    ("passive with gains", lambda d: d["arms"].update(arm3={"mode": "passive", "gains": "table5"}), "arms.arm3.gains",
     "passive"),
    ("gains wrong length", lambda d: d["arms"]["arm4"]["gains"].update(kp=[1, 2]), "arms.arm4.gains.kp", "list of 3"),
    ("world_depth mask", lambda d: d["vehicle_controller"].update(dof_mask=[True] * 6), "vehicle_controller.dof_mask",
     "world_depth"),
    ("format", lambda d: d.update(format="uvmms-scenario/9"), "format", "expected"),
    ("bad signal", lambda d: d["record"].update(signals=["arms.q", "joint_angles"]), "record.signals[1]",
     "unknown signal"),
    ("missing system", lambda d: d.pop("system"), "system", "missing"),
    ("system file not found", lambda d: d.update(system="nowhere.yaml"), "system", "invalid"),
    ("thrust limits", lambda d: d["vehicle_controller"].update(thrust_limits={"min": 50, "max": -40}),
     "vehicle_controller.thrust_limits", "min must not exceed max"),
    ("allocation", lambda d: d["vehicle_controller"].update(allocation="qp"), "vehicle_controller.allocation",
     "unknown value 'qp'; expected one of ['pseudo-inverse', 'bounded']"),
    ("initial state unknown arm", lambda d: d.update(initial_state={"arms": {"armX": {"q": [0, 0, 0]}}}),
     "initial_state.arms.armX", "unknown arm"),
    ("initial q length", lambda d: d.update(initial_state={"arms": {"arm1": {"q": [0, 0]}}}),
     "initial_state.arms.arm1.q", "list of 3"),
]


@pytest.mark.parametrize("label,edit,field,msg", BAD_CASES, ids=[c[0] for c in BAD_CASES])
def test_bad_scenario_files_name_file_and_field(tmp_path, base65, label, edit, field, msg):
    edit(base65)
    path = _write(tmp_path, base65)
    problems, text = _problems(path)
    assert any(f == field and msg in m for f, m in problems), text
    assert re.search(rf"^{re.escape(str(path))}: {re.escape(field)}: ", text, re.M), text


def test_several_problems_reported_at_once(tmp_path, base65):
    base65["step_size"] = -1
    base65["arms"]["arm9"] = {"mode": "joint"}
    base65["vehicle_reference"]["depth"] = 0
    problems, text = _problems(_write(tmp_path, base65))
    fields = {f for f, _ in problems}
    assert {"step_size", "arms.arm9", "vehicle_reference.depth"} <= fields
    assert len(text.splitlines()) == len(problems)


def test_unreadable_and_invalid_yaml(tmp_path):
    with pytest.raises(ScenarioFileError, match="cannot read file"):
        load_scenario(tmp_path / "missing.yaml")
    p = tmp_path / "broken.yaml"
    p.write_text("format: uvmms-scenario/1\nsystem: [unclosed\n")
    with pytest.raises(ScenarioFileError, match=r"broken.yaml: line \d+: not valid YAML"):
        load_scenario(p)


def test_system_path_is_relative_to_the_scenario_file(tmp_path):
    d = yaml.safe_load((SCEN / "paper_6_4.yaml").read_text())
    (tmp_path / "sub").mkdir()
    (tmp_path / "sys").mkdir()
    (tmp_path / "sys" / "s.yaml").write_text((ROOT / "systems" / "paper_uvmms.yaml").read_text())
    d["system"] = "../sys/s.yaml"
    sc = load_scenario(_write(tmp_path / "sub", d, "ok.yaml"))
    assert sc.system_path == (tmp_path / "sys" / "s.yaml").resolve()
    assert sc.model.n_arms == 4


def test_arms_by_index_and_defaults(base65):
    base65["arms"] = {1: {"mode": "joint", "reference": {"q1": 0, "q2": 0.1, "q3": 0}}, "arm3": {"mode": "passive"}}
    sc = parse_scenario(base65, "mem.yaml")
    assert [a.mode for a in sc.arms] == ["joint", "passive", "passive", "passive"]  # unlisted arms are passive
    assert sc.arms[0].ki[0] == 0.0  # default gains: Table 5 with q1 as PD
    base65.pop("step_size"), base65.pop("integration_step")
    sc = parse_scenario(base65, "mem.yaml")
    assert sc.step_size == 1e-3 and sc.integration_step == 1e-3


# ------------------------------------------------------------------ sampled controller
def test_sampled_controller_zoh_order_and_state_roundtrip():
    sc = load_scenario(SCEN / "paper_6_6.yaml")
    c = SampledController(sc)
    x = sc.x0()
    rng = np.random.default_rng(8)
    h = sc.step_size
    for k in range(5):
        x[13:25] += rng.normal(scale=0.01, size=12)
        c(k * h, x)
    saved = c.get_state()
    assert saved[0] == 4 and saved.size == 1 + 4 * 3 + 3  # k, four PIDs, one IK warm start
    a = c(5 * h, x)
    again = c(5 * h, x + 1.0)  # same sample: the held inputs, nothing advanced
    assert again is a
    with pytest.raises(ValueError, match="in order"):
        c(7 * h, x)
    with pytest.raises(ValueError, match="grid"):
        c(5.5 * h, x)
    c.set_state(saved)  # roll back one sample
    b = c(5 * h, x)
    assert np.array_equal(a.tau, b.tau) and np.array_equal(a.w_thr, b.w_thr)


def test_passive_arms_get_exactly_zero_torque():
    sc = load_scenario(SCEN / "paper_6_4.yaml")
    res = run_monolithic(dataclasses.replace(sc, stop_time=3.0))
    assert np.all(res.tau == 0.0)
    assert res.info["references"]["vehicle.y"][res.t <= 2.5] == pytest.approx(0.0)
    assert "arm1.q1" not in res.info["references"]


@pytest.mark.parametrize("mode, mask", [("full", None), ("world_depth", None), ("full", [1, 1, 0, 1, 0, 1])])
def test_compiled_vehicle_pd_gives_the_bits_of_the_numpy_law(paper_model, mode, mask):
    """thrust_and_residual (compiled: control_kernels.vehicle_pd_pinv) against evaluate()
    (numpy: _law and the allocator) on 2000 random poses, twists and references, with
    thrusters saturating at +-40 N: equal bit for bit, thrust and residual (the FMU and
    the monolithic reference call the compiled one), and the saturation flags it leaves."""
    pd = VehiclePD(paper_model.thruster_matrix, thrust_min=-40, thrust_max=40, mode=mode, dof_mask=mask)
    rng = np.random.default_rng(7)
    clipped = 0
    for _ in range(2000):
        Q = rng.normal(size=4)
        args = (rng.normal(size=3) * 3, Q / np.linalg.norm(Q), rng.normal(size=6), rng.normal(size=6) * 3,
                rng.normal(size=6))
        u, res = pd.thrust_and_residual(*args)
        sat = pd.allocator.saturated(u)
        ref = pd.evaluate(*args)
        assert np.array_equal(u, ref.thrust) and np.array_equal(res, ref.alloc_residual)
        assert np.array_equal(sat, ref.saturated)
        clipped += bool(sat.any())
    assert clipped > 100  # the clipping branch is exercised
