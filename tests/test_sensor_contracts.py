"""The sensor models' contracts, each on both sides (uvmms_sensors; docs/sensors.md): the error
chain y = sat(quant((1 + s) x + b + n)) term by term, the bias recursion against its explicit
loop, every model stepped and vectorised with drifting biases, noise off as the deterministic
chain, each validity bound (DVL altitude, USBL range, GNSS depth) inside and outside, the
sampled sensor's state, order of ticks and outputs before the first measurement, and the
geometry (quaternions against scipy, the compass's yaw, the depth cell's pressure). Analytic
cases and short records only (well under a second in all)."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from uvmms_physics import spatial
from uvmms_sensors import kinematics as kin
from uvmms_sensors import noise
from uvmms_sensors.errors import AxisErrors
from uvmms_sensors.models import (Compass, Depth, Dvl, Encoders, Environment, ForceTorque, Gnss, Imu, Motion,
                                  Mount, Usbl)
from uvmms_sensors.sampling import SampledSensor, Timing

G = 9.81
RHO = 1025.0


def _motion(N=1, p=(3.0, -2.0, 15.0), R=None, nu=None, q=None, w_arm=None):
    R = np.eye(3) if R is None else R
    return Motion(p=np.tile(np.asarray(p, float), (N, 1)), R=np.tile(R, (N, 1, 1)) if R.ndim == 2 else R,
                  nu=np.zeros((N, 6)) if nu is None else nu, nu_dot=np.zeros((N, 6)), q=q, w_arm=w_arm)


# -- the error chain ---------------------------------------------------------------------------
def test_error_chain_term_by_term_with_given_normals():
    """y_n = (1 + s) x_n + b_n + sigma_w w_n with b_0 the turn-on bias and b_{n+1} = b_n + K sqrt(T)
    w'_n (random walk), sigma_w = N / sqrt(T): against the explicit loop to 1e-15 relative; the
    returned bias is the one after the last sample; with noise off y = (1 + s) x + b_0 and the
    bias is held."""
    T, s, b0, N_d, K = 0.01, 5e-4, 0.3, 2e-3, 4e-4
    e = AxisErrors(noise_density=N_d, bias=b0, bias_model="random_walk", bias_random_walk=K, scale_factor=s)
    rng = np.random.default_rng(3)
    x, w = rng.normal(size=(7, 2)), rng.normal(size=(7, 4))
    y, b_last = e.apply(x, w, np.full(2, b0), T)  # noise_on's default: on
    b, want = np.full(2, b0), np.empty_like(x)
    for n in range(7):
        want[n] = (1 + s) * x[n] + b + N_d / math.sqrt(T) * w[n, :2]
        b = b + K * math.sqrt(T) * w[n, 2:]
    assert np.allclose(y, want, rtol=1e-15, atol=1e-15) and np.allclose(b_last, b, rtol=1e-15, atol=1e-15)
    y0, b0_out = e.apply(x, w, np.full(2, b0), T, noise_on=False)
    assert np.array_equal(y0, (1 + s) * x + b0) and np.array_equal(b0_out, [b0, b0])
    y_e, b_e = e.apply(np.empty((0, 2)), np.empty((0, 4)), np.array([0.1, -0.2]), T)
    assert y_e.shape == (0, 2) and np.array_equal(b_e, [0.1, -0.2])  # no sample: the bias is unchanged


def test_error_chain_saturates_and_quantises_on_both_sides():
    """Clipping to +-range acts on both signs; quantisation rounds to the nearest step."""
    e = AxisErrors(range=2.0, resolution=0.25)
    x = np.array([[-5.0, -1.9, 0.13, 1.9, 5.0]])
    y, _ = e.apply(x, np.zeros((1, 10)), np.zeros(5), 0.01, noise_on=False)
    assert np.array_equal(y, [[-2.0, -2.0, 0.25, 2.0, 2.0]])


def test_axis_error_problems_name_each_field_and_the_allowed_values():
    good = AxisErrors(noise_density=0.0, bias=-3.0, bias_model="gauss_markov", bias_instability=0.0,
                      correlation_time=100.0, scale_factor=-0.999, range=1e-9, resolution=0.0)
    assert good.problems("s") == [] and AxisErrors(bias_model="random_walk").problems("s") == []
    bad = AxisErrors(noise_density=-1e-300, bias=math.nan, bias_model="gauss_markov", bias_random_walk=math.inf,
                     bias_instability=math.nan, correlation_time=math.inf, scale_factor=-1.0, range=0.0,
                     resolution=-0.5)
    assert bad.problems("imu.gyro") == [
        ("imu.gyro.noise_density", "expected a finite number >= 0, got -1e-300"),
        ("imu.gyro.bias_random_walk", "expected a finite number >= 0, got inf"),
        ("imu.gyro.bias_instability", "expected a finite number >= 0, got nan"),
        ("imu.gyro.resolution", "expected a finite number >= 0, got -0.5"),
        ("imu.gyro.bias", "expected a finite number, got nan"),
        ("imu.gyro.scale_factor", "expected a finite number > -1 (a fraction: 500 ppm = 5e-4), got -1.0"),
        ("imu.gyro.range", "expected a number > 0 (the full scale, +-range), got 0.0"),
        ("imu.gyro.correlation_time", "a Gauss-Markov bias needs a finite correlation_time > 0 (s), got inf"),
    ]
    assert AxisErrors(bias_model="markov", correlation_time=0.0, scale_factor=math.inf).problems("d") == [
        ("d.scale_factor", "expected a finite number > -1 (a fraction: 500 ppm = 5e-4), got inf"),
        ("d.bias_model", "unknown value 'markov'; expected one of ['none', 'random_walk', 'gauss_markov']"),
    ]
    assert AxisErrors(bias_model="gauss_markov", bias_instability=1e-3, correlation_time=0.5).problems("d") == []
    assert AxisErrors(bias_model="gauss_markov", correlation_time=0.0).problems("d") == [
        ("d.correlation_time", "a Gauss-Markov bias needs a finite correlation_time > 0 (s), got 0.0")]


# -- the bias recursion ------------------------------------------------------------------------
@pytest.mark.parametrize("N, d", [(0, 1), (1, 3), (2, 1), (2, 3), (6, 1), (6, 3)])
def test_bias_sequence_is_the_recursion(N, d):
    """bias_sequence (vectorised) = b_0 given, b_n = phi b_{n-1} + c w_{n-1}, for every length."""
    rng = np.random.default_rng(N * 10 + d)
    w, b0, phi, c = rng.normal(size=(N, d)), rng.normal(size=d), 0.9, 0.3
    out = noise.bias_sequence(phi, c, b0, w)
    want, b = np.empty((N, d)), b0.copy()
    for n in range(N):
        want[n] = b
        b = phi * b + c * w[n]
    assert out.shape == (N, d) and np.allclose(out, want, rtol=1e-14, atol=1e-15)


def test_bias_coefficients_of_each_kind():
    T = 0.04
    assert noise.bias_coefficients("none", T, random_walk=5.0, std=2.0, correlation_time=3.0) == (1.0, 0.0)
    assert noise.bias_coefficients("random_walk", T) == (1.0, 0.0)  # no density given: no drift
    assert noise.bias_coefficients("random_walk", T, random_walk=0.5) == (1.0, 0.5 * math.sqrt(T))
    phi, c = noise.bias_coefficients("gauss_markov", T, std=2.0, correlation_time=3.0)
    assert phi == pytest.approx(math.exp(-T / 3.0), rel=1e-15)
    assert c == pytest.approx(2.0 * math.sqrt(1 - math.exp(-2 * T / 3.0)), rel=1e-12)  # stationary std 2
    assert noise.bias_coefficients("gauss_markov", T, correlation_time=3.0)[1] == 0.0  # no std given
    with pytest.raises(ValueError, match=r"^Unknown bias kind 'walk'\. Must be one of 'none', 'random_walk', "
                                         r"'gauss_markov'\.$"):
        noise.bias_coefficients("walk", T)


def test_a_constant_bias_stays_constant():
    """bias_model none: the turn-on bias is the same at every sample, over any record."""
    e = AxisErrors(bias=0.7)
    y, b = e.apply(np.zeros((500, 3)), np.random.default_rng(1).normal(size=(500, 6)), np.full(3, 0.7), 0.01)
    assert np.array_equal(y, np.full((500, 3), 0.7)) and np.array_equal(b, np.full(3, 0.7))


# -- every model: stepped = vectorised, noise off = the deterministic chain ----------------------
ENV = Environment(gravity=G, fluid_density=RHO)
DRIFT = dict(noise_density=1e-3, bias=0.05, bias_model="random_walk", bias_random_walk=2e-3, scale_factor=1e-3)


def _models():
    m = Mount("vehicle", np.array([0.2, -0.1, 0.3]), spatial.rot_from_rpy(0.1, -0.2, 0.3))
    return {
        "imu": Imu(m, ENV, AxisErrors(**DRIFT), AxisErrors(**{**DRIFT, "bias": -0.02})),
        "depth": Depth(m, ENV, AxisErrors(**{**DRIFT, "noise_density": 50.0, "bias": 30.0})),
        "compass": Compass(m, ENV, AxisErrors(**DRIFT)),
        "dvl": Dvl(m, Environment(gravity=G, fluid_density=RHO, seabed_depth=40.0), AxisErrors(**DRIFT)),
        "encoders": Encoders("b", slice(4, 8), AxisErrors(**DRIFT)),
        "force_torque": ForceTorque(m, 1, AxisErrors(**DRIFT), AxisErrors(**{**DRIFT, "bias": 0.3})),
        "usbl": Usbl(m, ENV, noise=0.1, range_noise=0.01, transceiver=np.array([1.0, 2.0, 0.0])),
        "gnss": Gnss(m, ENV, noise=1.0, noise_vertical=2.0, max_depth=100.0),
    }


def _record(N=40):
    rng = np.random.default_rng(11)
    t = 0.1 * np.arange(N)
    p = np.column_stack([t, 0.5 * t, 15.0 + 0.1 * t])
    R = np.stack([spatial.rot_from_rpy(0.05 * math.sin(a), 0.03, 0.2 * a) for a in t])
    nu = rng.normal(scale=0.2, size=(N, 6))
    return Motion(p=p, R=R, nu=nu, nu_dot=rng.normal(scale=0.1, size=(N, 6)), q=rng.normal(size=(N, 8)),
                  w_arm=rng.normal(size=(N, 2, 6)))


@pytest.mark.parametrize("kind", list(_models()))
def test_every_model_stepped_equals_vectorised_with_a_drifting_bias(kind):
    """One sample at a time (the FMU, the monolithic reference) or the whole record at once: the
    same bits, the bias carried from call to call; with noise on the readings differ from
    the truth, with noise off they are the deterministic chain (scale factor and turn-on bias)."""
    model = _models()[kind]
    m = _record()
    x = model.truth(m)
    timing = Timing(rate=10.0, latency=0.0, seed=5, every=1, delay=0)
    whole, _ = SampledSensor("s", model, timing).measure(x)
    s = SampledSensor("s", model, timing)
    steps = np.vstack([s.measure(x[n:n + 1])[0] for n in range(len(x))])
    if kind == "dvl":  # the combined velocity B^+ y: a matrix product, whose rounding depends on N (1 ulp)
        assert np.array_equal(whole[:, 3:], steps[:, 3:]) and np.allclose(whole, steps, rtol=0, atol=1e-15)
    else:
        assert np.array_equal(whole, steps)
    assert s.n_samples == len(x)
    off, _ = SampledSensor("s", model, timing, noise_on=False).measure(x)
    noisy = [i for i, name in enumerate(model.outputs or range(whole.shape[1])) if name not in ("altitude", "valid")]
    assert np.all(np.any(np.abs(whole - off)[:, noisy] > 1e-9, axis=0))  # every measured value gets its noise
    if kind in ("usbl", "gnss"):
        assert np.array_equal(off, np.hstack([x, np.ones((len(x), 1))]))
    elif kind == "dvl":
        assert np.all(off[:, 4] == 1.0)
        assert np.allclose(off[:, 5:], (1 + 1e-3) * x[:, :4] + 0.05, rtol=1e-14, atol=1e-14)
    elif kind == "compass":
        assert np.allclose(off, (1 + 1e-3) * x + 0.05, rtol=1e-14, atol=1e-14)  # headings well inside (-pi, pi)
    elif kind == "depth":
        P = (1 + 1e-3) * x + 30.0
        assert np.array_equal(off[:, :1], P) and np.allclose(off[:, 1:], (P - 101325.0) / (RHO * G), rtol=1e-14)
    else:
        b = np.array([0.05] * 3 + [{"imu": -0.02, "force_torque": 0.3}.get(kind, 0.05)] * 3)[:off.shape[1]]
        assert np.allclose(off, (1 + 1e-3) * x + (b if kind != "encoders" else 0.05), rtol=1e-14, atol=1e-14)


def test_model_measure_defaults_to_noise_on():
    """A model's measure without noise_on adds its noise (the documented default)."""
    w = np.random.default_rng(2).normal(size=(3, 12))
    for model in _models().values():
        x = model.truth(_record(3))
        y_def, _ = model.measure(x, w[:, :model.n_normals], model.initial_state(), 0.1)
        y_on, _ = model.measure(x, w[:, :model.n_normals], model.initial_state(), 0.1, True)
        assert np.array_equal(y_def, y_on), model.kind


# -- geometry -----------------------------------------------------------------------------------
def test_rot_from_quat_is_scipys_rotation():
    Q = np.random.default_rng(4).normal(size=(50, 4))
    Q /= np.linalg.norm(Q, axis=1)[:, None]
    want = Rotation.from_quat(Q[:, [1, 2, 3, 0]]).as_matrix()  # scipy: scalar last
    assert np.max(np.abs(kin.rot_from_quat(Q) - want)) <= 1e-14


def test_cross_broadcasts_either_argument():
    a, b = np.random.default_rng(5).normal(size=(2, 4, 3))
    for u, v in ((a, b[0]), (a[0], b), (a, b)):
        assert np.allclose(kin.cross(u, v), np.cross(u, v), rtol=1e-15, atol=1e-15)


def test_compass_reads_the_yaw_at_any_roll_and_pitch_and_wraps():
    """heading = the ZYX yaw of the sensor's axes, whatever the roll and pitch (|pitch| < 90 deg);
    a bias that takes it past pi wraps it into [-pi, pi)."""
    rng = np.random.default_rng(6)
    rpy = np.column_stack([rng.uniform(-1.2, 1.2, 30), rng.uniform(-1.2, 1.2, 30), rng.uniform(-3.1, 3.1, 30)])
    R = np.stack([spatial.rot_from_rpy(*a) for a in rpy])
    c = Compass(Mount(), ENV, AxisErrors())
    assert np.allclose(c.truth(_motion(30, R=R))[:, 0], rpy[:, 2], rtol=0, atol=1e-12)
    biased = Compass(Mount(), ENV, AxisErrors(bias=0.5))
    x = np.array([[3.0], [-3.0], [0.2]])
    y, _ = biased.measure(x, np.zeros((3, 2)), biased.initial_state(), 0.1, noise_on=False)
    assert np.allclose(y[:, 0], [3.5 - 2 * math.pi, -2.5, 0.7], rtol=0, atol=1e-15)


def test_depth_cell_reads_the_hydrostatic_pressure_of_its_point():
    """P = P_atm + rho g z at the sensor's point (z its depth, NED), depth = (P - P_atm) / (rho g)."""
    r = np.array([0.4, 0.0, 0.25])
    R = spatial.rot_from_rpy(0.0, 0.5, 0.0)
    d = Depth(Mount("vehicle", r), ENV, AxisErrors(), atmospheric_pressure=1.0e5)
    z = 15.0 + (R @ r)[2]
    x = d.truth(_motion(R=R))
    assert x[0, 0] == pytest.approx(1.0e5 + RHO * G * z, rel=1e-15)
    y, _ = d.measure(x, np.zeros((1, 2)), d.initial_state(), 0.1, noise_on=False)
    assert y[0, 1] == pytest.approx(z, rel=1e-14)


# -- validity bounds, inside and outside ----------------------------------------------------------
def _slant_ranges(dvl, m):
    """Each beam's slant range to the seabed from the geometry alone (nan: it does not reach it)."""
    z = m.p[:, 2] + np.einsum("nij,j->ni", m.R, dvl.mount.r)[:, 2]
    out = np.full((len(z), 4), np.nan)
    for i, d in enumerate(dvl.beams):
        down = np.einsum("nij,j->ni", m.R @ dvl.mount.R_vs, d)[:, 2]
        ok = down > 0
        out[ok, i] = (dvl.env.seabed_depth - z[ok]) / down[ok]
    return out


def test_dvl_valid_only_when_every_beam_is_in_range_at_any_attitude():
    """Over random attitudes and depths (some beams missing the seabed, some out of range): valid
    exactly when each beam's slant range times cos(beam angle) lies in [min, max] altitude; then
    the altitude is the smallest; otherwise velocity, altitude and beams read 0. Without a seabed
    the ranges are inf and every sample is valid."""
    rng = np.random.default_rng(8)
    N = 400
    R = np.stack([spatial.rot_from_rpy(*a) for a in rng.uniform([-1.4, -1.4, -3], [1.4, 1.4, 3], (N, 3))])
    p = np.column_stack([np.zeros(N), np.zeros(N), rng.uniform(0.0, 40.0, N)])
    nu = rng.normal(size=(N, 6))
    dvl = Dvl(Mount("vehicle", np.array([0.1, 0.0, 0.2])), Environment(G, RHO, seabed_depth=40.0), AxisErrors(),
              min_altitude=0.5, max_altitude=20.0)
    m = Motion(p=p, R=R, nu=nu, nu_dot=np.zeros((N, 6)))
    x = dvl.truth(m)
    rng_geo = _slant_ranges(dvl, m)
    hit = ~np.isnan(rng_geo)
    assert np.allclose(x[:, 4:][hit], rng_geo[hit], rtol=1e-12) and np.all(np.isinf(x[:, 4:][~hit]))
    alt = rng_geo * math.cos(dvl.beam_angle)
    valid = np.all(hit, axis=1) & np.all(np.where(hit, (alt >= 0.5) & (alt <= 20.0), False), axis=1)
    assert 40 < valid.sum() < N - 40 and np.any(hit.sum(axis=1) == 3)  # both cases, and single missing beams
    y, _ = dvl.measure(x, np.zeros((N, 8)), dvl.initial_state(), 0.1, noise_on=False)
    assert np.array_equal(y[:, 4], valid.astype(float))
    assert np.allclose(y[valid, 3], np.nanmin(alt[valid], axis=1), rtol=1e-12)
    assert np.all(y[~valid, :4] == 0.0) and np.all(y[~valid, 5:] == 0.0)
    free = Dvl(dvl.mount, ENV, AxisErrors())
    xf = free.truth(m)
    assert np.all(np.isposinf(xf[:, 4:]))
    yf, _ = free.measure(xf, np.zeros((N, 8)), free.initial_state(), 0.1, noise_on=False)
    assert np.all(yf[:, 4] == 1.0) and np.all(yf[:, 3] == 0.0)


def test_dvl_altitude_bounds_are_inclusive_on_both_sides():
    """Beams straight down (beam angle 0: the slant range is the altitude, exactly): valid at
    min_altitude and at max_altitude, not outside either."""
    dvl = Dvl(Mount(), Environment(G, RHO, seabed_depth=20.0), AxisErrors(), beam_angle=0.0, min_altitude=0.5,
              max_altitude=4.0)
    for z, valid in ((19.5, 1.0), (16.0, 1.0), (19.75, 0.0), (15.5, 0.0)):
        y, _ = dvl.measure(dvl.truth(_motion(p=(0, 0, z))), np.zeros((1, 8)), dvl.initial_state(), 0.1, False)
        assert y[0, 4] == valid, z


def test_usbl_range_is_counted_from_the_transceiver_inclusive():
    u = Usbl(Mount(), ENV, transceiver=np.array([10.0, 0.0, 0.0]), max_range=5.0)
    for p, valid in (((13.0, 4.0, 0.0), 1.0), ((13.0, 4.0, 0.5), 0.0), ((10.0, 0.0, 5.0), 1.0), ((0.0, 0.0, 1.0), 0.0)):
        y, _ = u.measure(u.truth(_motion(p=p)), np.ones((1, 3)), {}, 1.0)
        assert y[0, 3] == valid and (np.array_equal(y[0, :3], p) if valid else np.all(y[0, :3] == 0.0)), p


def test_position_fixes_add_their_noise_to_the_truth():
    """USBL and GNSS with given normals w: y = x + sigma w per axis (sigma the USBL's
    hypot(noise, range_noise * slant range), the GNSS's (noise, noise, noise_vertical))."""
    w = np.array([[0.3, -1.2, 2.0]])
    u = Usbl(Mount(), ENV, noise=0.5, range_noise=0.1, transceiver=np.array([0.0, 0.0, 1.0]))
    x = u.truth(_motion(p=(3.0, 4.0, 1.0)))
    y, _ = u.measure(x, w, {}, 1.0)
    assert np.allclose(y[0, :3], x[0] + math.hypot(0.5, 0.5) * w[0], rtol=1e-15, atol=0)
    g = Gnss(Mount(), ENV, noise=1.5, noise_vertical=3.0)
    x = g.truth(_motion(p=(3.0, 4.0, 0.0)))
    y, _ = g.measure(x, w, {}, 1.0)
    assert np.allclose(y[0, :3], x[0] + np.array([1.5, 1.5, 3.0]) * w[0], rtol=1e-15, atol=0)


def test_gnss_fix_at_exactly_the_surface():
    g = Gnss(Mount(), ENV)
    for z, valid in ((0.0, 1.0), (-0.5, 1.0), (1e-9, 0.0)):
        y, _ = g.measure(g.truth(_motion(p=(1.0, 2.0, z))), np.zeros((1, 3)), {}, 1.0)
        assert y[0, 3] == valid, z


def test_encoders_of_a_second_arm_carry_their_turn_on_bias():
    e = Encoders("b", slice(4, 8), AxisErrors(bias=0.01))
    q = np.arange(10.0)[None] / 10
    y = SampledSensor("e", e, Timing(10.0, 0.0, 1, 1, 0), noise_on=False).update(0, _motion(q=q))
    assert np.allclose(y, q[0, 4:8] + 0.01, rtol=0, atol=1e-15)


# -- the sampled sensor ----------------------------------------------------------------------------
def _usbl_sensor(**kw):
    u = Usbl(Mount(), ENV, noise=0.2, max_range=50.0)
    return SampledSensor("u", u, Timing(rate=50.0, latency=0.04, seed=9, every=2, delay=4), **kw)


def _m(k):
    return _motion(p=(0.1 * k, 0.0, 5.0))


def test_outputs_before_the_first_measurement_are_zeros_not_valid():
    s = _usbl_sensor()
    assert np.array_equal(s.y, np.zeros(4)) and s.valid == 0.0 and not s.fresh and s.n_samples == 0
    for k in range(4):
        assert np.array_equal(s.update(k, _m(k)), np.zeros(4)) and s.valid == 0.0 and not s.fresh
    s.update(4, _m(4))
    assert s.fresh and s.valid == 1.0 and s.y[0] != 0.0 and s.n_samples == 3
    imu = SampledSensor("i", _models()["imu"], Timing(10.0, 0.0, 1, 1, 0))
    imu.update(0, _record(1))
    assert imu.valid == 1.0  # a sensor without its own validity is valid once out


def test_ticks_come_in_order_and_a_repeated_tick_does_not_sample_again():
    s = _usbl_sensor()
    y0 = s.update(0, _m(0)).copy()
    assert np.array_equal(s.update(0, _m(0)), y0) and s.n_samples == 1
    s.update(1, _m(1))
    with pytest.raises(ValueError, match=r"^sensor u: tick 3 after tick 1; ticks must come in order$"):
        s.update(3, _m(3))


def test_state_round_trip_and_reset_reproduce_the_outputs_bit_for_bit():
    """get_state at tick 9 (measurements queued behind the latency, a drifting bias), ten more
    ticks; set_state (into the same sensor twice, and into a fresh one) gives the same outputs and
    flags; reset gives the first run again."""
    model = _models()["imu"]
    timing = Timing(rate=50.0, latency=0.04, seed=2, every=2, delay=4)
    rec = _record(30)
    at = [Motion(p=rec.p[k:k + 1], R=rec.R[k:k + 1], nu=rec.nu[k:k + 1], nu_dot=rec.nu_dot[k:k + 1]) for k in range(30)]

    def run(s, ks):
        return [(s.update(k, at[k]).copy(), s.valid, s.fresh, s.n_samples) for k in ks]

    s = SampledSensor("i", model, timing)
    first = run(s, range(10))
    st = s.get_state()
    after = run(s, range(10, 20))
    for target in (s, s, SampledSensor("i", model, timing)):
        target.set_state(st)
        again = run(target, range(10, 20))
        assert all(np.array_equal(a[0], b[0]) and a[1:] == b[1:] for a, b in zip(after, again))
    s.reset()
    assert all(np.array_equal(a[0], b[0]) and a[1:] == b[1:] for a, b in zip(first, run(s, range(10))))


# -- sensors on links -------------------------------------------------------------------------------
def test_a_sensor_on_a_link_needs_the_links_motion():
    with pytest.raises(ValueError, match=r"^a sensor on body 2 needs the links' motion \(Motion\.links\)$"):
        _motion().at(2)


def test_link_motion_and_joint_wrenches_need_their_inputs():
    import uvmms_physics as up
    from pathlib import Path

    model = up.load_model(Path(__file__).resolve().parents[1] / "systems" / "bluerov2_heavy.yaml")
    data = up.create_data(model)
    full = dict(p=np.zeros((1, 3)), R=np.eye(3)[None], nu=np.zeros((1, 6)), nu_dot=np.zeros((1, 6)),
                q=np.zeros((1, model.nq)), qd=np.zeros((1, model.nq)), qdd=np.zeros((1, model.nq)))
    msg = r"^a sensor on a link needs the joints' q, qd \(and qdd for an IMU\)$"
    for drop in ("q", "qd", "qdd"):
        with pytest.raises(ValueError, match=msg):
            kin.link_motion(model, data, Motion(**{**full, drop: None}))
    no_acc = kin.link_motion(model, data, Motion(**{**full, "nu_dot": None, "qdd": None}))
    assert no_acc["nu_dot"] is None and no_acc["p"].shape == (1, model.nb, 3)
    dvl = Dvl(Mount("alpha.link2", np.zeros(3), np.eye(3), body=2), ENV, AxisErrors())
    links_m = Motion(**{**full, "nu_dot": None, "qdd": None, "links": no_acc})
    assert np.all(np.isfinite(dvl.truth(links_m)[:, :4]))  # a DVL on a link needs no accelerations
    usbl = Usbl(Mount("alpha.link2", np.zeros(3), np.eye(3), body=2), ENV)
    assert np.array_equal(usbl.truth(links_m)[0], no_acc["p"][0, 2])  # at the link's origin
    from uvmms_physics.dynamics import inverse_dynamics

    moving = Motion(**{**full, "nu": np.array([[0.1, -0.2, 0.05, 0.4, 0.1, -0.2]]),
                       "qd": np.full((1, model.nq), 0.3), "qdd": np.full((1, model.nq), -0.5)})
    v_f, a_f = np.array([0.5, -0.3, 0.1]), np.array([0.05, 0.02, -0.01])
    got = kin.joint_wrenches(model, data, moving, None, v_f, a_f)[0]
    Q = spatial.rot_to_quat(moving.R[0])
    want = inverse_dynamics(model, up.create_data(model), moving.p[0], Q, moving.nu[0], moving.q[0], moving.qd[0],
                            moving.nu_dot[0], moving.qdd[0], None, v_f, a_f).f
    still = kin.joint_wrenches(model, data, moving)[0]
    only_v = kin.joint_wrenches(model, data, moving, None, v_f, None)[0]
    assert np.allclose(got, want, rtol=1e-12, atol=1e-12)  # the wrench eq. 30 gives in that fluid
    assert np.abs(got - still).max() > 1e-3 and np.abs(got - only_v).max() > 1e-6  # velocity and acceleration act
    msg = r"^a joint's force/torque sensor needs the joints' q, qd, qdd and the vehicle's nu_dot$"
    for drop in ("q", "qd", "qdd", "nu_dot"):
        with pytest.raises(ValueError, match=msg):
            kin.joint_wrenches(model, data, Motion(**{**full, drop: None}))
