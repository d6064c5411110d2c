"""An arm's controller on its joint estimate (``arms.<arm>.feedback: estimated``;
uvmms_sensors/joint_estimator.py): the g-h filter against its analytic properties, the arm of
the BlueROV2 station keeping holding its reference on the estimate, an encoder bias and
noise showing in the tracking as the loop predicts, and the scenario keys' bad input.
(The FMUs against the monolithic reference: tests/test_sensor_fmu.py.)"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.linalg import solve_discrete_lyapunov

from uvmms_control.monolithic import run_monolithic
from uvmms_control.scenario_reader import ScenarioFileError, parse_scenario
from uvmms_sensors import joint_estimator as je
from uvmms_sensors.sampling import Timing

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "bluerov2_station_keeping.yaml"
ENC_14BIT = {"noise": 1e-4, "resolution": 2 * np.pi / 16384}  # a 14-bit absolute encoder, 0.1 mrad noise
STOP = 5.0


def _filter(bandwidth=150.0, every=1, delay=0, h=0.01, L=1):
    spec = je.JointEstimatorSpec("arm", "enc", slice(0, L), bandwidth)
    return je.JointEstimator(spec, Timing(1 / (every * h), delay * h, 0, every, delay), np.zeros(L), np.zeros(L), h)


def test_gh_filter_poles_and_noise_gains():
    """Both poles of the filter's error dynamics at theta = exp(-omega T), and its steady-state
    variance per unit measurement noise (``noise_gains``, Brookner's closed forms) equal the
    discrete Lyapunov solution of that error dynamics to 1e-12; over 20000 samples of white noise
    (std 1e-3) the stepped filter's q_hat and qd_hat scatter as predicted within 5 % (a
    variance estimate from 20000 correlated samples: its standard error about 2 %)."""
    for bw, T in ((150.0, 0.01), (60.0, 0.01), (30.0, 0.1)):
        g, h = je.gains(bw, T)
        A = np.array([[1.0, 1.0], [0.0, 1.0]])  # [q, qd T] predicted over T
        K = np.array([[g], [h]])
        F = (np.eye(2) - K @ np.array([[1.0, 0.0]])) @ A
        assert np.allclose(np.abs(np.linalg.eigvals(F)), np.exp(-bw * T), rtol=1e-6, atol=0)
        P = solve_discrete_lyapunov(F, K @ K.T)
        assert je.noise_gains(bw, T) == pytest.approx((P[0, 0], P[1, 1]), rel=1e-12)
    f = _filter(150.0)
    y = 1e-3 * np.random.default_rng(3).standard_normal(20000)
    out = []
    for v in y:
        f.step(True, v[None])
        out.append((f.q[0], f.qd[0]))
    out = np.array(out)[100:]
    vq, vd = je.noise_gains(150.0, 0.01)
    assert out[:, 0].std() == pytest.approx(1e-3 * np.sqrt(vq), rel=0.05)
    assert out[:, 1].std() == pytest.approx(1e-3 * np.sqrt(vd) / 0.01, rel=0.05)


@pytest.mark.parametrize("every,delay", [(1, 0), (4, 0), (2, 3)])
def test_gh_filter_tracks_a_ramp_without_lag(every, delay):
    """A constant velocity (the filter's model) is tracked with no steady-state error, at any
    encoder rate and latency (the latency through the kept estimate at the sample time):
    after 1 s of a 0.5 rad/s ramp sampled every ``every`` ticks and out ``delay`` ticks late,
    q_hat and qd_hat equal the ramp to 1e-9."""
    f = _filter(60.0, every, delay)
    h, v = 0.01, 0.5
    for k in range(300):
        s = k - delay  # the sample out at tick k: of tick s, when s is a sample tick
        fresh = s >= 0 and s % every == 0
        f.step(fresh, np.array([v * s * h]))
    assert f.q[0] == pytest.approx(v * 299 * h, abs=1e-9) and f.qd[0] == pytest.approx(v, abs=1e-9)


def _scenario(feedback: bool, **enc):
    d = yaml.safe_load(SCENARIO.read_text())
    d["stop_time"] = STOP
    d.pop("current")
    d["arms"]["alpha"]["reference"] = {"q1": {"type": "step", "value": 0.3, "start": 0.2}, "q2": 0.2, "q3": -0.2,
                                       "q4": 0.0}
    d["sensors"] = {"enc": {"type": "encoders", "arm": "alpha", "seed": 7, **enc}}
    if feedback:
        d["arms"]["alpha"]["feedback"] = "estimated"
    return parse_scenario(d, str(SCENARIO))


@pytest.fixture(scope="module")
def runs():
    out = {}
    for name, fb, enc in (("exact", False, ENC_14BIT), ("estimate", True, ENC_14BIT),
                          ("bias", True, {**ENC_14BIT, "bias": 0.01}), ("noisy", True, {"noise": 2e-3})):
        sc = _scenario(fb, **enc)
        out[name] = (sc, run_monolithic(sc))
    return out


def _q(run):
    sc, res = run
    return res.q(sc.model)


def test_arm_holds_its_reference_on_the_estimate(runs):
    """The arm on q_hat, qd_hat of 14-bit encoders (0.38 mrad counts, 0.1 mrad noise; the g-h
    filter at 150 rad/s) tracks as on the exact joints: after the 0.3 rad step of q1 has settled
    (t > 1 s) its joints are within 2 mrad of the exact-feedback run's (measured 1.5 mrad: a
    few counts), within 0.04 rad during the step (measured 0.031 rad: the filter's lag in the
    transient); and the estimate itself is within 3 counts of the true joints after 1 s."""
    t = runs["exact"][1].t
    d = np.abs(_q(runs["estimate"]) - _q(runs["exact"]))
    assert d[t > 1.0].max() < 2e-3 and d.max() < 0.04, (d[t > 1.0].max(0), d.max(0))
    sc, res = runs["estimate"]
    nav = res.info["navigation"]
    assert nav["joint_names"][:4] == [f"q_hat_alpha_{l}" for l in range(1, 5)]
    assert np.abs(nav["joints"][:, :4] - _q(runs["estimate"]))[t > 1.0].max() < 3 * ENC_14BIT["resolution"]


def test_encoder_bias_shows_in_the_tracking(runs):
    """A 0.01 rad bias of the encoders: the controller holds q_hat = q + b at its reference, so
    the true joints settle 0.01 rad below the bias-free run's (PID and PD alike: the bias
    enters as a reference offset); over the last second within 5 % of -0.01 rad (measured
    2.5 %: the integrators of q1-q3 not quite settled after 5 s, the gravity torque's change
    over 0.01 rad). On the exact joints the encoders' bias changes nothing."""
    last = runs["exact"][1].t >= STOP - 1.0
    dq = (_q(runs["bias"]) - _q(runs["estimate"]))[last].mean(axis=0)
    assert np.all(np.abs(dq + 0.01) < 5e-4), dq


def test_encoder_noise_shows_in_the_tracking(runs):
    """2 mrad of encoder noise (unquantised): the joint torque's noise over the last second
    (its std) is at least 0.9 times the filter's direct noise gain (kp, kd / T) P (kp, kd / T)^T,
    P the estimate error's steady-state covariance (``noise_gains``' Lyapunov solution), and at
    most twice it (the arm's own jitter, coupled between q2 and q3, adds: measured 1.1, 1.4, 1.7,
    1.05 times); the true tracking error scatters 4 times more than with the 14-bit encoders
    at least (measured 13-17 times)."""
    sc, res = runs["noisy"]
    a = sc.arms[0]
    last = res.t >= STOP - 1.0
    g, h = je.gains(je.DEFAULT_BANDWIDTH, 0.01)
    A = np.array([[1.0, 1.0], [0.0, 1.0]])
    K = np.array([[g], [h]])
    P = solve_discrete_lyapunov((np.eye(2) - K @ np.array([[1.0, 0.0]])) @ A, K @ K.T) * 2e-3 ** 2
    for l in range(4):
        c = np.array([a.kp[l], a.kd[l] / 0.01])
        pred = np.sqrt(c @ P @ c)
        std = res.tau[last, l].std()
        assert 0.9 * pred <= std <= 2.0 * pred, (l, std, pred)
    e_noisy = (_q(runs["noisy"]) - _q(runs["exact"]))[last].std(axis=0)
    e_14bit = (_q(runs["estimate"]) - _q(runs["exact"]))[last].std(axis=0)
    assert np.all(e_noisy > 4 * e_14bit), (e_noisy, e_14bit)


@pytest.mark.parametrize("arm,sensors,msg", [
    ({"feedback": "estimated"}, None, "arms.alpha.feedback: 'estimated' needs joint encoders on arm 'alpha'"),
    ({"feedback": "estimatd"}, {"enc": {"type": "encoders", "arm": "alpha"}}, "arms.alpha.feedback: unknown value"),
    ({"feedback": {"source": "estimated", "bandwidth": -3}}, {"enc": {"type": "encoders", "arm": "alpha"}},
     "arms.alpha.feedback.bandwidth"),
    ({"feedback": {"source": "estimated", "sensor": "enc2"}}, {"enc": {"type": "encoders", "arm": "alpha"}},
     "arms.alpha.feedback.sensor: unknown value 'enc2'; the encoders on arm 'alpha' are ['enc']"),
    ({"feedback": {"bandwidth": 10}}, {"enc": {"type": "encoders", "arm": "alpha"}}, "arms.alpha.feedback.source"),
    ({"mode": "torque", "reference": {"tau1": 0, "tau2": 0, "tau3": 0, "tau4": 0}, "feedback": "estimated"},
     {"enc": {"type": "encoders", "arm": "alpha"}}, "arms.alpha.feedback: a 'torque' arm is open loop"),
])
def test_arm_feedback_bad_input_names_the_field(arm, sensors, msg):
    d = yaml.safe_load(SCENARIO.read_text())
    d["arms"]["alpha"].update(arm)
    if arm.get("mode") == "torque":
        for k in ("gains",):
            d["arms"]["alpha"].pop(k)
    if sensors is not None:
        d["sensors"] = sensors
    with pytest.raises(ScenarioFileError) as exc:
        parse_scenario(d, str(SCENARIO))
    assert msg in str(exc.value), str(exc.value)


def test_every_reader_of_a_task_arms_joints_reads_the_estimate():
    """The co-simulation wiring of a task arm (6.6's arm1) on its estimate: each connection
    from arm1's q_l, qd_l (to its joint controller and to the references unit, whose recorded
    end-effector error is then the controller's, as in the monolithic reference) comes from
    the navigation unit's q_hat_arm1_l, qd_hat_arm1_l; the torques and the other arms' joints
    are untouched. A 0.02 s monolithic run of it records the joint estimate."""
    from uvmms_cosim.sensor_wiring import arm_feedback

    path = ROOT / "scenarios" / "paper_6_6.yaml"
    d = yaml.safe_load(path.read_text())
    d["stop_time"] = 0.02
    d["sensors"] = {"enc1": {"type": "encoders", "arm": "arm1", "noise": 1e-4, "seed": 1}}
    d["arms"]["arm1"]["feedback"] = "estimated"
    sc = parse_scenario(d, str(path))
    for a in sc.arms:
        cons = a.control.connections(a, 3)
        got = arm_feedback(sc, a.name, cons)
        for (src, var, dst, dvar), (s2, v2, d2, dv2) in zip(cons, got):
            assert (dst, dvar) == (d2, dv2)
            if a.name == "arm1" and src == "arm1" and var.split("_")[0] in ("q", "qd"):
                assert (s2, v2) == ("navigation", f"{var.split('_')[0]}_hat_arm1_{var.split('_')[1]}")
            else:
                assert (s2, v2) == (src, var)
        if a.name == "arm1":
            assert sum(s == "navigation" for s, *_ in got) == 9  # q, qd to the controller, q to the references
    nav = run_monolithic(sc).info["navigation"]
    assert nav["joint_names"] == [f"{v}_arm1_{l}" for v in ("q_hat", "qd_hat") for l in (1, 2, 3)]
    assert nav["joints"].shape == (len(nav["t"]), 6)
