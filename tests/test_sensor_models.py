"""The sensor models against their parameters and against analytic motion
(uvmms_sensors; docs/sensors.md). Statistics come from 1-hour stationary records made by
the library directly (vectorised), not by stepping units."""
from __future__ import annotations

import math

import allantools
import numpy as np
import pytest

import uvmms_physics as up
from uvmms_physics import spatial
from uvmms_physics.system_file import FieldReader
from uvmms_sensors import kinematics as kin
from uvmms_sensors.config import read_sensors
from uvmms_sensors.errors import AxisErrors
from uvmms_sensors.models import Environment, Imu, Motion, Mount
from uvmms_sensors.sampling import SampledSensor, Timing

ROOT = __import__("pathlib").Path(__file__).resolve().parents[1]
G = 9.80665
HOUR = 3600.0


@pytest.fixture(scope="module")
def bluerov():
    return up.load_model(ROOT / "systems" / "bluerov2_heavy.yaml")


def _imu(gyro=AxisErrors(), accel=AxisErrors(), r=(0, 0, 0), rpy=(0, 0, 0)):
    return Imu(Mount("vehicle", np.array(r, float), spatial.rot_from_rpy(*rpy)), Environment(gravity=G), gyro, accel)


def _at_rest(N=1, R=None, p=(3.0, -2.0, 15.0)):
    R = np.eye(3) if R is None else R
    return Motion(p=np.tile(p, (N, 1)).astype(float), R=np.tile(R, (N, 1, 1)), nu=np.zeros((N, 6)),
                  nu_dot=np.zeros((N, 6)))


def _hour(model, rate, seed=7):
    """A 1-hour stationary record of ``model`` at ``rate``: (measured - true) (N, d), period."""
    timing = Timing(rate=rate, latency=0.0, seed=seed, every=1, delay=0)
    s = SampledSensor("s", model, timing)
    n = int(HOUR * rate)
    x = np.zeros((n, len(model.outputs)))
    y, _ = s.measure(x)
    return y - x, 1.0 / rate


def _slope(taus, adev):
    return np.polyfit(np.log(taus), np.log(adev), 1)[0]


# -- the IMU's noise statistics ------------------------------------------------------------------
def test_white_noise_density_and_allan_slope_minus_half():
    """Gyro ARW 7e-5 rad/s/sqrt(Hz) and accelerometer VRW 9.8e-4 m/s^2/sqrt(Hz) at 100 Hz: the
    Allan deviation at tau = 1 s equals the density (sigma_A(tau) = N / sqrt(tau), IEEE 952)
    within 5 %, and its log-log slope over 0.1 .. 10 s is -1/2 within 0.05. allantools'
    overlapping Allan deviation is the oracle."""
    N_g, N_a = 7.0e-5, 9.8e-4
    err, T = _hour(_imu(AxisErrors(noise_density=N_g), AxisErrors(noise_density=N_a)), 100.0)
    taus = np.array([0.1, 0.3, 1.0, 3.0, 10.0])
    for col, N in ((0, N_g), (2, N_g), (3, N_a), (5, N_a)):
        t, ad, _, _ = allantools.oadev(err[:, col], rate=1 / T, data_type="freq", taus=taus)
        assert ad[t == 1.0][0] == pytest.approx(N, rel=0.05)
        assert _slope(t, ad) == pytest.approx(-0.5, abs=0.05)
        # the sample std is the density over sqrt(T) (5 %)
        assert err[:, col].std() == pytest.approx(N / math.sqrt(T), rel=0.05)


def test_bias_random_walk_allan_slope_plus_half():
    """A bias random walk K = 1e-5 rad/s^2/sqrt(Hz) (no white noise): sigma_A(tau) = K sqrt(tau/3)
    (IEEE 952, rate random walk). Over the three gyro axes (independent) of a 1-hour record: the
    log-log slope over 3 .. 100 s is +1/2 within 0.1 and K (from tau = 10 s) within 10 %. (Over 20
    seeds the pooled slope spreads 0.017 and K 2.3 %: the bounds are 4-6 of those.)"""
    K = 1.0e-5
    err, T = _hour(_imu(AxisErrors(bias_model="random_walk", bias_random_walk=K)), 10.0)
    taus = np.array([3.0, 10.0, 30.0, 100.0])
    slopes, ks = [], []
    for col in range(3):
        t, ad, _, _ = allantools.oadev(err[:, col], rate=1 / T, data_type="freq", taus=taus)
        slopes.append(_slope(t, ad))
        ks.append(ad[t == 10.0][0] / math.sqrt(10.0 / 3))
    assert np.mean(slopes) == pytest.approx(0.5, abs=0.1)
    assert np.mean(ks) == pytest.approx(K, rel=0.10)


def test_gauss_markov_bias_std_and_correlation_time():
    """A Gauss-Markov bias (bias instability 1e-3 m/s^2, correlation time 5 s) at 10 Hz over an
    hour, three independent axes pooled: the stationary std within 10 % (about 360 independent
    stretches per axis: the pooled estimate's own spread is about 2 %), the autocorrelation at
    lag tau e^-1 within 0.1 (spread about 0.03), and the Allan deviation's peak near 1.89 tau
    (the first-order Markov process's known shape) within 25 %."""
    s_b, tau = 1.0e-3, 5.0
    a = AxisErrors(bias_model="gauss_markov", bias_instability=s_b, correlation_time=tau, bias=0.0)
    model = _imu(accel=a)
    s = SampledSensor("s", model, Timing(rate=10.0, latency=0.0, seed=3, every=1, delay=0))
    s.state["b_accel"] = s_b * s.rng.standard_normal(3)  # start in the stationary distribution
    y, _ = s.measure(np.zeros((36000, 6)))
    b = y[:, 3:]
    assert math.sqrt((b ** 2).mean()) == pytest.approx(s_b, rel=0.10)
    lag = int(tau * 10)
    x = b - b.mean(axis=0)
    rho = (x[:-lag] * x[lag:]).mean() / x.var()
    assert rho == pytest.approx(math.exp(-1), abs=0.1)
    peaks = []
    for c in range(3):
        t, ad, _, _ = allantools.oadev(b[:, c], rate=10.0, data_type="freq", taus=np.linspace(2, 30, 57))
        peaks.append(t[np.argmax(ad)])
    assert np.mean(peaks) == pytest.approx(1.89 * tau, rel=0.25)


def test_default_suite_white_noise_equals_parameters(bluerov):
    """Each default sensor's stationary 1-hour record: the std of its error equals its noise
    parameter within 5 % (the quantisation's Delta^2 / 12 added for a cell with a resolution)."""
    from uvmms_sensors.defaults import DEFAULT_SENSORS

    rd = FieldReader("defaults")
    specs = {s.name: s for s in read_sensors(rd, DEFAULT_SENSORS, bluerov, 0.01)}
    assert rd.problems == []
    motion = _at_rest(1)
    for name in ("depth", "compass", "dvl", "usbl"):
        spec = specs[name]
        cfg = DEFAULT_SENSORS[name]
        s = SampledSensor(name, spec.model, spec.timing)
        n = int(HOUR * spec.timing.rate)
        x = np.repeat(spec.model.truth(motion), n, axis=0)
        y, _ = s.measure(x)
        ideal, _ = SampledSensor(name, spec.model, spec.timing, noise_on=False).measure(x)
        e = y - ideal
        if name == "depth":
            expect = math.hypot(cfg["noise"], cfg["resolution"] / math.sqrt(12))
            assert e[:, 0].std() == pytest.approx(expect, rel=0.05)
        elif name == "compass":
            assert e[:, 0].std() == pytest.approx(cfg["noise"], rel=0.05)
        elif name == "dvl":
            assert e[:, 5:9].std(axis=0) == pytest.approx(np.full(4, cfg["noise"]), rel=0.05)
        else:
            rng = np.linalg.norm(x[0] - np.array(cfg["transceiver"]))
            assert e[:, :3].std(axis=0) == pytest.approx(np.full(3, math.hypot(cfg["noise"], cfg["range_noise"] * rng)),
                                                          rel=0.05)


# -- rate and latency ----------------------------------------------------------------------------
def test_rate_and_latency_exact_on_the_grid(bluerov):
    """A 1 Hz USBL with 0.2 s latency at h = 10 ms, the vehicle moving at 1 m/s north, noise off:
    the output changes at exactly t = i + 0.2 s and then equals the true position at t = i."""
    rd = FieldReader("s.yaml")
    (spec,) = read_sensors(rd, {"u": {"type": "usbl", "rate": 1.0, "latency": 0.2, "seed": 1}}, bluerov, 0.01)
    assert rd.problems == [] and (spec.timing.every, spec.timing.delay) == (100, 20)
    s = spec.build(noise_on=False)
    changes, values = [], []
    for k in range(501):
        t = 0.01 * k
        m = Motion(p=np.array([[t, 0.0, 0.0]]), R=np.eye(3)[None], nu=np.zeros((1, 6)), nu_dot=np.zeros((1, 6)))
        s.update(k, m)
        if s.fresh:
            changes.append(k)
            values.append(s.y[0])
    assert changes == [20, 120, 220, 320, 420]
    assert values == [0.0, 1.0, 2.0, 3.0, 4.0]


# -- the IMU's kinematics ------------------------------------------------------------------------
def test_imu_at_rest_level_reads_minus_g():
    """At rest and level (anywhere, any heading), noise off: specific force (0, 0, -g) in NED body
    axes to 1e-12 (f = a - g, g = +g along z down: the support pushes up); gyro 0. Pitched by
    30 deg it reads R^T (0, 0, -g)."""
    for yaw in (0.0, 1.1, -2.5):
        R = spatial.rot_from_rpy(0.0, 0.0, yaw)
        y = SampledSensor("i", _imu(), Timing(100.0, 0.0, 1, 1, 0), noise_on=False).update(0, _at_rest(R=R))
        assert np.max(np.abs(y - [0, 0, 0, 0, 0, -G])) <= 1e-12
    R = spatial.rot_from_rpy(0.0, math.radians(30), 0.0)
    y = SampledSensor("i", _imu(), Timing(100.0, 0.0, 1, 1, 0), noise_on=False).update(0, _at_rest(R=R))
    assert np.max(np.abs(y[3:] - R.T @ [0, 0, -G])) <= 1e-12


def test_lever_arm_centripetal_and_fixed_point():
    """Constant omega about a fixed O_0 (v = 0, nu_dot = 0), gravity aside: the IMU at r reads
    f(r) - f(0) = omega x (omega x r) to 1e-12. Spinning about the sensor's own point (v = -omega
    x r, constant in body axes) the sensor is at rest: f = R^T (0, 0, -g) to 1e-12. And against
    finite differences of the point's world trajectory R(t) r (rotation at constant omega,
    central second difference, 1e-6)."""
    w = np.array([0.3, -0.7, 1.2])
    r = np.array([0.4, -0.25, 0.15])
    R = spatial.rot_from_rpy(0.2, -0.1, 0.7)
    nu = np.concatenate([w, np.zeros(3)])[None]
    m = Motion(p=np.zeros((1, 3)), R=R[None], nu=nu, nu_dot=np.zeros((1, 6)))
    f_r = kin.specific_force(m.R, m.nu, m.nu_dot, r, G)[0]
    f_0 = kin.specific_force(m.R, m.nu, m.nu_dot, np.zeros(3), G)[0]
    assert np.max(np.abs((f_r - f_0) - np.cross(w, np.cross(w, r)))) <= 1e-12
    nu_fixed = np.concatenate([w, -np.cross(w, r)])[None]
    f = kin.specific_force(m.R, nu_fixed, np.zeros((1, 6)), r, G)[0]
    assert np.max(np.abs(f - R.T @ [0, 0, -G])) <= 1e-12
    from scipy.spatial.transform import Rotation
    dt = 1e-4
    pos = [R @ Rotation.from_rotvec(w * s * dt).as_matrix() @ r for s in (-1, 0, 1)]
    a_world = (pos[0] - 2 * pos[1] + pos[2]) / dt ** 2
    assert np.max(np.abs(R.T @ a_world - np.cross(w, np.cross(w, r)))) <= 1e-6


def test_imu_scale_factor_and_saturation():
    """Scale factor 500 ppm and a range of 2 g: 1.0005 times the truth, clipped at +-2 g."""
    a = AxisErrors(scale_factor=5e-4, range=2 * G)
    m = _imu(accel=a)
    s = SampledSensor("i", m, Timing(100.0, 0.0, 1, 1, 0), noise_on=False)
    mo = Motion(p=np.zeros((1, 3)), R=np.eye(3)[None], nu=np.zeros((1, 6)), nu_dot=np.array([[0, 0, 0, 5 * G, 0.5, 0]]))
    y = s.update(0, mo)
    assert y[3] == 2 * G and y[4] == pytest.approx(1.0005 * 0.5, abs=1e-15) and y[5] == pytest.approx(-1.0005 * G)


# -- reproducibility -----------------------------------------------------------------------------
def test_stepped_equals_vectorised_and_seed_reproduces(bluerov):
    """A sensor stepped one sample at a time gives bit for bit the record made at once; the same
    seed again, the same numbers; another seed, others."""
    from uvmms_sensors.defaults import DEFAULT_SENSORS

    rd = FieldReader("d")
    imu = next(s for s in read_sensors(rd, DEFAULT_SENSORS, bluerov, 0.01) if s.name == "imu")
    rng = np.random.default_rng(0)
    x = rng.normal(size=(500, 6))
    whole, _ = imu.build().measure(x)
    s = imu.build()
    stepped = np.vstack([s.measure(x[i:i + 1])[0] for i in range(len(x))])
    assert np.array_equal(whole, stepped)
    assert np.array_equal(imu.build().measure(x)[0], whole)
    other = SampledSensor("o", imu.model, Timing(100.0, 0.0, 99, 1, 0)).measure(x)[0]
    assert not np.array_equal(other, whole)


def test_filter_jacobians_equal_central_differences(bluerov):
    """The analytic measurement Jacobians of the USBL, depth, DVL and compass (lever arms and
    tilted mounts, a rotating, moving vehicle) equal the filter's central differences to 1e-7."""
    from uvmms_sensors import ekf
    from uvmms_sensors.navigation import measurement

    sensors = {"usbl": {"type": "usbl", "position": [0.1, -0.2, -0.3], "noise": 0.05},
               "gnss": {"type": "gnss", "position": [0.0, 0.1, -0.4], "noise": 1.0, "noise_vertical": 2.0},
               "depth": {"type": "depth", "position": [0.2, 0.1, 0.05], "rate": 10, "noise": 20.0},
               "dvl": {"type": "dvl", "position": [0.3, 0.0, 0.15], "rpy": [0.0, 0.0, 0.785], "rate": 4, "noise": 2e-3},
               "compass": {"type": "compass", "rpy": [0.1, -0.2, 0.3], "rate": 10, "noise": 0.01}}
    rd = FieldReader("j")
    specs = read_sensors(rd, sensors, bluerov, 0.01)
    assert rd.problems == []
    imu = _imu()
    f = ekf.Eskf(ekf.ekf_model_for(imu), [1.0, 2.0, 3.0], spatial.quat_from_rpy(0.3, -0.2, 1.1), [0.3, -0.1, 0.05])
    f.w = np.array([0.2, -0.1, 0.3])
    for s in specs:
        y, h, _, H = measurement(s.model, np.ones(9), s.timing.period, f)
        assert np.max(np.abs(H - f.jacobian(h))) <= 1e-7, s.name


def test_dvl_altitude_limit_dropout_and_lever_arm(bluerov):
    """A DVL 0.1 m below O_0 over a flat seabed at z = 10 m, max altitude 5 m, noise off: at
    z = 8 m it is valid, reads the altitude 10 - 8.1 = 1.9 m and the velocity of its own point
    v + omega x r; at z = 3 m (altitude 6.9 m) it drops out (valid 0, velocity 0)."""
    rd = FieldReader("d")
    (spec,) = read_sensors(rd, {"d": {"type": "dvl", "position": [0, 0, 0.1], "seabed_depth": 10.0,
                                      "max_altitude": 5.0, "noise": 1e-3}}, bluerov, 0.01)
    assert rd.problems == []
    nu = np.array([[0.0, 0.0, 0.2, 0.3, -0.1, 0.05]])
    for z, valid in ((8.0, 1.0), (3.0, 0.0)):
        s = spec.build(noise_on=False)
        y = s.update(0, Motion(p=np.array([[0.0, 0.0, z]]), R=np.eye(3)[None], nu=nu, nu_dot=np.zeros((1, 6))))
        assert y[4] == valid and s.valid == valid
        if valid:
            assert y[3] == pytest.approx(10.0 - z - 0.1, abs=1e-12)
            assert np.max(np.abs(y[:3] - (nu[0, 3:] + np.cross(nu[0, :3], [0, 0, 0.1])))) <= 1e-12
        else:
            assert np.all(y[:3] == 0.0)


def test_encoders_quantise_and_force_torque_moves_the_wrench(bluerov):
    """Encoders with 4096 counts per revolution read q rounded to 2 pi / 4096; a force/torque
    sensor at the arm's mounting frame reads the arm's reaction wrench [n; f] at O_0 moved to
    A_k and turned into A_k axes (the arm unit's w_* convention: f, n - r x f), to 1e-12."""
    rd = FieldReader("e")
    res = 2 * math.pi / 4096
    enc, ft = read_sensors(rd, {"enc": {"type": "encoders", "arm": "alpha", "resolution": res},
                                "ft": {"type": "force_torque", "frame": "alpha.base"}}, bluerov, 0.01)
    assert rd.problems == []
    q = np.array([[0.1234, -0.5, 1.0, 2.0]])
    w0 = np.array([[[0.3, -0.2, 0.1, 4.0, -1.0, 2.5]]])  # [n; f] at O_0, vehicle axes
    m = Motion(p=np.zeros((1, 3)), R=np.eye(3)[None], nu=np.zeros((1, 6)), nu_dot=np.zeros((1, 6)), q=q, w_arm=w0)
    y = enc.build(noise_on=False).update(0, m)
    assert np.array_equal(y, res * np.round(q[0] / res))
    y = ft.build(noise_on=False).update(0, m)
    a = bluerov.spec.arms[0]
    R_A = spatial.rot_from_rpy(*a.attachment_rpy)
    r = np.asarray(a.attachment_position, float)
    f, n = w0[0, 0, 3:], w0[0, 0, :3] - np.cross(r, w0[0, 0, 3:])
    assert np.max(np.abs(y - np.concatenate([R_A.T @ f, R_A.T @ n]))) <= 1e-12
    w_A = np.linalg.solve(bluerov.XA[0].T, w0[0, 0])  # the record's arm.w_* (monolithic_record): [n; f] at A_k
    assert np.max(np.abs(y - np.concatenate([w_A[3:], w_A[:3]]))) <= 1e-12


def test_gnss_fix_only_at_the_surface(bluerov):
    """A GNSS antenna 0.4 m above O_0 (max_depth 0): a fix while the antenna is at or above the
    surface (O_0 at z = 0.3 m: antenna at -0.1 m), none once it is under (O_0 at 1 m); with
    noise, per-axis std noise, noise, noise_vertical (1-hour record, 5 %)."""
    rd = FieldReader("g")
    (spec,) = read_sensors(rd, {"g": {"type": "gnss", "position": [0, 0, -0.4], "noise": 1.5, "noise_vertical": 3.0,
                                      "rate": 10}}, bluerov, 0.01)
    assert rd.problems == []
    for z, valid in ((0.3, 1.0), (1.0, 0.0)):
        y = spec.build(noise_on=False).update(0, _at_rest(p=(5.0, 6.0, z)))
        assert y[3] == valid and (np.array_equal(y[:3], [5.0, 6.0, z - 0.4]) if valid else not y[:3].any())
    s = spec.build()
    x = np.repeat(spec.model.truth(_at_rest(p=(0.0, 0.0, 0.0))), 36000, axis=0)
    y, _ = s.measure(x)
    assert (y[:, :3] - x).std(axis=0) == pytest.approx([1.5, 1.5, 3.0], rel=0.05)
