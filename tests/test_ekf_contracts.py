"""The error-state Kalman filter (uvmms_sensors.ekf; docs/sensors.md) step by step against its
equations and analytic motion, without a simulation: the strapdown propagation exact for a
constant acceleration and a constant rate (the lever arm's centripetal part removed), the
covariance Phi P Phi^T + Q_d with the stated F and Q_d, the bias decay, a linear measurement
against the textbook Kalman update, the angle innovation wrapped, a delayed measurement
compared with the state of its sample time, the Jacobian by central differences, the outputs
and the model taken from the IMU's datasheet numbers. Well under a second."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from uvmms_physics import spatial
from uvmms_sensors import ekf as ek
from uvmms_sensors.errors import AxisErrors
from uvmms_sensors.models import Environment, Imu, Mount

G = 9.81


def _imu(r=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0), gyro=AxisErrors(), accel=AxisErrors()):
    return Imu(Mount("vehicle", np.array(r, float), spatial.rot_from_rpy(*rpy)), Environment(gravity=G), gyro, accel)


def _filter(imu=None, p0=(1.0, 2.0, 3.0), rpy0=(0.2, -0.1, 0.7), v0=(0.3, -0.2, 0.1), **kw):
    imu = _imu() if imu is None else imu
    return ek.Eskf(ek.ekf_model_for(imu), list(p0), spatial.quat_from_rpy(*rpy0), list(v0), **kw)


# -- propagation ------------------------------------------------------------------------------
def test_constant_acceleration_is_integrated_exactly():
    """An ideal IMU reading the specific force f = R^T (a - g e_z) of a constant world
    acceleration a and no rotation: p = p0 + v0 t + a t^2 / 2 and v = v0 + a t (the step's
    update is exact for a constant a), the attitude unchanged."""
    f = _filter()
    R = f.R()
    a = np.array([0.2, -0.1, 0.05])
    acc = R.T @ (a - np.array([0.0, 0.0, G]))
    h, n = 0.01, 50
    for _ in range(n):
        f.predict(np.zeros(3), acc, h)
    t = n * h
    assert np.allclose(f.p, np.array([1.0, 2.0, 3.0]) + np.array([0.3, -0.2, 0.1]) * t + 0.5 * a * t * t,
                       rtol=0, atol=1e-12)
    assert np.allclose(f.v, np.array([0.3, -0.2, 0.1]) + a * t, rtol=0, atol=1e-13)
    assert np.allclose(f.R(), R, rtol=0, atol=1e-14)


def test_constant_rate_composes_the_rotation_and_the_lever_arm_is_taken_out():
    """An IMU at r (mounted rotated) on a vehicle turning at a constant body rate omega about O_0,
    which stays at rest: the gyro reads R_vi^T omega, the accelerometer R_vi^T (omega x (omega x r)
    - R^T g e_z); the filter's O_0 stays at rest and R(t) = R0 exp([omega]x t) (to 1e-12)."""
    r, rpy_m = np.array([0.3, -0.2, 0.1]), (0.1, 0.2, -0.3)
    imu = _imu(r=r, rpy=rpy_m)
    f = _filter(imu, v0=(0.0, 0.0, 0.0))
    R_vi = spatial.rot_from_rpy(*rpy_m)
    om = np.array([0.1, -0.3, 0.5])
    R0 = f.R()
    h, n = 0.01, 40
    for k in range(n):
        Rk = R0 @ _rotvec(om * k * h)
        f.predict(R_vi.T @ om, R_vi.T @ (np.cross(om, np.cross(om, r)) - Rk.T @ np.array([0.0, 0.0, G])), h)
    assert np.allclose(f.R(), R0 @ _rotvec(om * n * h), rtol=0, atol=1e-12)
    assert np.max(np.abs(f.v)) < 1e-12 and np.max(np.abs(f.p - [1.0, 2.0, 3.0])) < 1e-12
    assert np.allclose(f.twist(), np.concatenate([om, f.R().T @ f.v]), rtol=0, atol=1e-15)


def _rotvec(phi):
    return Rotation.from_rotvec(phi).as_matrix()


def test_quaternion_exponential_small_and_large_angles():
    for phi in (np.array([1e-14, -2e-14, 3e-14]), np.array([0.3, -1.2, 2.0]), np.zeros(3)):
        q = ek._quat_exp(phi)
        assert abs(np.linalg.norm(q) - 1) < 1e-15
        assert np.allclose(spatial.quat_to_rot(q), _rotvec(phi), rtol=0, atol=1e-15)


def _F(f_, w, R, tau_a, tau_g):
    F = np.zeros((15, 15))
    F[0:3, 3:6] = np.eye(3)
    F[3:6, 6:9] = -R @ spatial.skew(f_)
    F[3:6, 9:12] = -R
    F[6:9, 6:9] = -spatial.skew(w)
    F[6:9, 12:15] = -np.eye(3)
    if math.isfinite(tau_a):
        F[9:12, 9:12] = -np.eye(3) / tau_a
    if math.isfinite(tau_g):
        F[12:15, 12:15] = -np.eye(3) / tau_g
    return F


@pytest.mark.parametrize("bias", ["random_walk", "gauss_markov"])
def test_covariance_propagation_is_phi_p_phi_t_plus_q_d(bias):
    """P+ = Phi P Phi^T + Q_d, Phi = I + F h + (F h)^2 / 2 with the docstring's F (the bias rows
    -I / tau for a Gauss-Markov bias), Q_d = diag(0, VRW^2 h, ARW^2 h, q_a h, q_g h) with q the
    bias's driving PSD (K^2; 2 sigma^2 / tau); a Gauss-Markov bias estimate decays by exp(-h / tau)."""
    if bias == "random_walk":
        g = AxisErrors(noise_density=2e-4, bias_model="random_walk", bias_random_walk=3e-5)
        a = AxisErrors(noise_density=1e-3, bias_model="random_walk", bias_random_walk=4e-4)
        qg, qa, tg, ta = 3e-5 ** 2, 4e-4 ** 2, math.inf, math.inf
    else:
        g = AxisErrors(noise_density=2e-4, bias_model="gauss_markov", bias_instability=1e-4, correlation_time=50.0)
        a = AxisErrors(noise_density=1e-3, bias_model="gauss_markov", bias_instability=2e-3, correlation_time=80.0)
        qg, qa, tg, ta = 2 * 1e-4 ** 2 / 50.0, 2 * 2e-3 ** 2 / 80.0, 50.0, 80.0
    f = _filter(_imu(gyro=g, accel=a))
    f.P = np.cov(np.random.default_rng(1).normal(size=(15, 40)))  # a full covariance
    f.b_a, f.b_g = np.array([0.01, -0.02, 0.03]), np.array([1e-3, 2e-3, -1e-3])
    P0, R, ba0, bg0 = f.P.copy(), f.R(), f.b_a.copy(), f.b_g.copy()
    gyro, acc, h = np.array([0.05, -0.1, 0.2]), np.array([0.3, 0.1, -9.7]), 0.02
    w = gyro - bg0
    f.predict(gyro, acc, h)
    Fh = _F(acc - ba0 - np.cross(w, np.cross(w, np.zeros(3))), w, R, ta, tg) * h
    Phi = np.eye(15) + Fh + 0.5 * Fh @ Fh
    Qd = np.concatenate([np.zeros(3), np.full(3, 1e-3 ** 2 * h), np.full(3, 2e-4 ** 2 * h), np.full(3, qa * h),
                         np.full(3, qg * h)])
    want = Phi @ P0 @ Phi.T + np.diag(Qd)
    assert np.allclose(f.P, want, rtol=1e-12, atol=1e-18) and np.array_equal(f.P, f.P.T)
    assert np.allclose(f.b_a, ba0 * math.exp(-h / ta), rtol=1e-15) and np.allclose(f.b_g, bg0 * math.exp(-h / tg), rtol=1e-15)
    assert np.allclose(f.w, w, rtol=1e-15, atol=0)


# -- correction -------------------------------------------------------------------------------
def _pos(p, v, Q, w):
    return p


def test_a_position_fix_is_the_textbook_kalman_update():
    """y = p + n, n ~ N(0, R_n): K = P H^T (H P H^T + R_n)^-1, dx = K (y - p), P+ = (I - K H) P
    (the Joseph form equals it for this K); the state corrected by dx (position, velocity, the
    biases and the attitude by exp(dtheta)); returns the NIS e^T S^-1 e."""
    f = _filter()
    A = np.random.default_rng(2).normal(size=(15, 15))
    f.P = A @ A.T * 1e-2 + np.eye(15) * 1e-3
    P0, p0, v0, Q0, ba0, bg0, w0 = f.P.copy(), f.p.copy(), f.v.copy(), f.Q.copy(), f.b_a.copy(), f.b_g.copy(), f.w.copy()
    H = np.zeros((3, 15))
    H[:, 0:3] = np.eye(3)
    Rn = np.diag([0.04, 0.09, 0.01])
    y = p0 + np.array([0.3, -0.2, 0.1])
    nis = f.update(y, _pos, Rn, H=H)
    S = H @ P0 @ H.T + Rn
    K = P0 @ H.T @ np.linalg.inv(S)
    e = y - p0
    dx = K @ e
    assert np.allclose(f.P, (np.eye(15) - K @ H) @ P0, rtol=1e-9, atol=1e-14) and np.array_equal(f.P, f.P.T)
    assert np.allclose(f.p, p0 + dx[0:3], rtol=0, atol=1e-14) and np.allclose(f.v, v0 + dx[3:6], rtol=0, atol=1e-14)
    assert np.allclose(f.b_a, ba0 + dx[9:12], rtol=0, atol=1e-14) and np.allclose(f.b_g, bg0 + dx[12:15], rtol=0, atol=1e-14)
    assert np.allclose(f.w, w0 - dx[12:15], rtol=0, atol=1e-14)
    assert np.allclose(f.R(), spatial.quat_to_rot(Q0) @ _rotvec(dx[6:9]), rtol=0, atol=1e-14)
    assert nis == pytest.approx(float(e @ np.linalg.solve(S, e)), rel=1e-12)
    assert np.array_equal(f.nominal(0)[0], f.p)  # the corrected state is the latest kept
    f2 = _filter()
    f2.P = P0.copy()
    f2.update(y, _pos, Rn)  # H by central differences: the same update
    assert np.allclose(f2.P, f.P, rtol=1e-7, atol=1e-12) and np.allclose(f2.p, f.p, rtol=0, atol=1e-9)


def test_an_angle_innovation_is_wrapped():
    """A heading of 3.1 rad against an estimate of -3.1 rad is an innovation of 2 pi - 6.2, not -6.2."""
    f = _filter(rpy0=(0.0, 0.0, -3.1))

    def yaw(p, v, Q, w):
        R = spatial.quat_to_rot(Q)
        return np.array([math.atan2(R[1, 0], R[0, 0])])

    P0, Hj = f.P.copy(), f.jacobian(yaw)
    nis = f.update(np.array([3.1]), yaw, np.array([[1e-4]]), angle=(0,))
    e = 2 * math.pi - 6.2
    S = Hj @ P0 @ Hj.T + 1e-4
    assert nis == pytest.approx(e * e / S[0, 0], rel=1e-6)


def test_a_delayed_measurement_is_compared_with_its_sample_time():
    """history = 2: a fix of the position two ticks ago is compared with the state then, not now."""
    f = _filter(history=2, v0=(1.0, 0.0, 0.0), rpy0=(0.0, 0.0, 0.0))
    acc = np.array([0.0, 0.0, -G])  # level, unaccelerated
    p_then = f.p.copy()
    f.predict(np.zeros(3), acc, 0.1)
    f.predict(np.zeros(3), acc, 0.1)
    assert np.allclose(f.nominal(2)[0], p_then, rtol=0, atol=0) and np.allclose(f.nominal(5)[0], p_then)
    p_now = f.p.copy()
    H = np.zeros((3, 15))
    H[:, 0:3] = np.eye(3)
    f.update(p_then, _pos, np.eye(3) * 1e-6, H=H, delay=2)
    assert np.allclose(f.p, p_now, rtol=0, atol=1e-12)  # no innovation: it was right then


def test_jacobian_of_a_position_and_of_the_rate_by_central_differences():
    f = _filter()
    Hp = f.jacobian(_pos)
    want = np.zeros((3, 15))
    want[:, 0:3] = np.eye(3)
    assert np.allclose(Hp, want, rtol=0, atol=1e-9)
    Hw = f.jacobian(lambda p, v, Q, w: w)
    want = np.zeros((3, 15))
    want[:, 12:15] = -np.eye(3)
    assert np.allclose(Hw, want, rtol=0, atol=1e-9)


# -- outputs and the model ---------------------------------------------------------------------
def test_outputs_twist_and_standard_deviations():
    f = _filter()
    f.w = np.array([0.1, 0.2, 0.3])
    assert np.allclose(f.twist(), np.concatenate([f.w, f.R().T @ f.v]), rtol=0, atol=1e-15)
    f.P = np.diag(np.arange(15.0) ** 2)
    f.P[3, 3] = -1e-30  # rounding below zero reads 0, not nan
    assert np.array_equal(f.std(), np.where(np.arange(15) == 3, 0.0, np.arange(15.0)))


def test_filter_model_from_the_imu_datasheet_numbers():
    g = AxisErrors(noise_density=2e-4, bias_model="gauss_markov", bias_instability=3e-5, correlation_time=100.0)
    a = AxisErrors(noise_density=1e-3, bias_model="random_walk", bias_random_walk=4e-4, bias_instability=5e-3)
    imu = _imu(r=(0.1, 0.2, 0.3), rpy=(0.0, 0.1, 0.0), gyro=g, accel=a)
    m = ek.ekf_model_for(imu, tuning=2.0)
    assert (m.arw, m.vrw, m.gravity) == (4e-4, 2e-3, G)
    assert m.gyro_bias_psd == pytest.approx(2 * 3e-5 ** 2 / 100.0 * 4, rel=1e-15) and m.gyro_bias_tau == 100.0
    assert m.accel_bias_psd == pytest.approx(4e-4 ** 2 * 4, rel=1e-15) and m.accel_bias_tau == math.inf
    assert np.array_equal(m.r_imu, [0.1, 0.2, 0.3]) and np.array_equal(m.R_vi, imu.mount.R_vs)
    want = np.concatenate([np.full(3, 0.1), np.full(3, 0.02), np.full(3, math.radians(1.0)), np.full(3, 5e-3),
                           np.full(3, 3e-5)])
    assert np.allclose(m.initial_std, want, rtol=1e-15, atol=0)
    plain = ek.ekf_model_for(_imu())
    assert (plain.gyro_bias_psd, plain.accel_bias_psd, plain.gyro_bias_tau) == (0.0, 0.0, math.inf)
    assert np.allclose(plain.initial_std[9:], [1e-4] * 3 + [1e-5] * 3, rtol=1e-15)  # floors without a datasheet bias
    assert np.array_equal(ek.ekf_model_for(_imu(), np.arange(15.0)).initial_std, np.arange(15.0))
    f = ek.Eskf(m, [0, 0, 0], [2.0, 0.0, 0.0, 0.0], [0, 0, 0])
    assert np.array_equal(f.Q, [1.0, 0.0, 0.0, 0.0]) and np.array_equal(f.P, np.diag(want ** 2))
    assert np.array_equal(f.b_a, np.zeros(3)) and np.array_equal(f.b_g, np.zeros(3))


def test_an_undelayed_update_uses_the_present_state_and_the_rate():
    """Without ``delay`` the measurement is compared with the latest state; a measurement of the
    angular rate (h = w) corrects the gyro bias by the innovation it sees."""
    f = _filter(history=2, v0=(1.0, 0.0, 0.0), rpy0=(0.0, 0.0, 0.0))
    acc = np.array([0.0, 0.0, -G])
    f.predict(np.array([0.1, 0.0, 0.0]), acc, 0.1)
    f.predict(np.array([0.1, 0.0, 0.0]), acc, 0.1)
    p_now = f.p.copy()
    H = np.zeros((3, 15))
    H[:, 0:3] = np.eye(3)
    f.update(p_now, _pos, np.eye(3) * 1e-6, H=H)
    assert np.allclose(f.p, p_now, rtol=0, atol=1e-12)  # it was right now
    w_before, bg_before = f.w.copy(), f.b_g.copy()
    f.update(w_before + np.array([0.0, 0.0, 0.01]), lambda p, v, Q, w: w, np.eye(3) * 1e-14)
    assert f.b_g[2] < bg_before[2] - 5e-3 and f.w[2] > w_before[2] + 5e-3  # the rate rose: the bias fell


def test_many_corrections_in_a_row_keep_a_unit_quaternion():
    """Updates without a prediction between them (several sensors at one tick): the attitude stays
    a unit quaternion to rounding."""
    f = _filter()

    def yaw(p, v, Q, w):
        R = spatial.quat_to_rot(Q)
        return np.array([math.atan2(R[1, 0], R[0, 0])])

    for i in range(80):
        f.update(np.array([0.7 + 0.01 * math.sin(i)]), yaw, np.array([[1e-2]]), angle=(0,))
    assert abs(np.linalg.norm(f.Q) - 1.0) < 1e-14


def test_the_default_history_keeps_one_past_tick_and_nominal_defaults_to_now():
    f = _filter(v0=(1.0, 0.0, 0.0), rpy0=(0.0, 0.0, 0.0))
    acc = np.array([0.0, 0.0, -G])
    ps = [f.p.copy()]
    for _ in range(3):
        f.predict(np.zeros(3), acc, 0.1)
        ps.append(f.p.copy())
    assert np.array_equal(f.nominal()[0], ps[-1]) and np.array_equal(f.nominal(1)[0], ps[-2])
    assert np.array_equal(f.nominal(5)[0], ps[-2])  # further back than kept: the oldest kept
    g = _filter(history=0, v0=(1.0, 0.0, 0.0), rpy0=(0.0, 0.0, 0.0))  # no latency: only the present is kept
    g.predict(np.zeros(3), acc, 0.1)
    g.predict(np.zeros(3), acc, 0.1)
    assert np.array_equal(g.nominal(1)[0], g.p) and len(g.history) == 1


def test_the_jacobian_is_taken_at_the_present_state():
    """After the attitude has moved: the Jacobian of a lever-arm point p + R r is [I, 0, -R [r]x, 0, 0]
    at the present R (R_true = R exp([dtheta]x))."""
    f = _filter(history=3)
    for _ in range(3):
        f.predict(np.array([0.3, -0.2, 0.4]), np.array([0.0, 0.0, -G]), 0.5)
    r = np.array([0.5, -0.3, 0.2])
    H = f.jacobian(lambda p, v, Q, w: p + spatial.quat_to_rot(Q) @ r)
    want = np.zeros((3, 15))
    want[:, 0:3] = np.eye(3)
    want[:, 6:9] = -f.R() @ spatial.skew(r)
    assert np.allclose(H, want, rtol=0, atol=1e-8)
