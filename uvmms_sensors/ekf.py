"""An error-state Kalman filter (ESKF; Sola, "Quaternion kinematics for the error-state
Kalman filter", 2017, sec. 5-7) for the vehicle's pose and twist, driven by the IMU and
corrected by the DVL, depth, compass and USBL.

Nominal state: p (3) m world NED of O_0, v (3) m/s world velocity of O_0, Q (4) vehicle
to world, b_a (3) m/s^2 and b_g (3) rad/s the accelerometer and gyro biases (vehicle axes).
Error state (15): dx = [dp, dv, dtheta, db_a, db_g], dtheta a rotation vector in vehicle
axes (R_true = R exp([dtheta]x)).

Propagation over the control step h with the IMU's angular rate w_m and specific force
f_m (turned into vehicle axes; the lever arm's centripetal part omega x (omega x r) taken
out):

    w = w_m - b_g,  a = R (f_m - b_a) + [0, 0, g]
    p += v h + a h^2 / 2,  v += a h,  Q = Q (x) exp(w h)
    F = d(dx_dot)/d(dx):  dp' = dv,  dv' = -R [f]x dtheta - R db_a,  dtheta' = -[w]x dtheta - db_g
    Phi = I + F h + (F h)^2 / 2,  P = Phi P Phi^T + Q_d

Q_d per step: VRW^2 h (dv), ARW^2 h (dtheta) and the biases' driving noise (random walk
K^2 h; Gauss-Markov 2 sigma_b^2 h / tau). A measurement y = h(x) + n, n ~ N(0, R_n), is
folded in by the Joseph form, H = dh/d(dx) by central differences on the error state;
then the error is injected into the nominal state and reset. A measurement with latency L
is compared with h of the nominal state at its sample time (kept for the last ticks) and
corrects the present state (the delayed-measurement approximation of Larsen et al., 1998,
with the present H).

Outputs: p, Q, the body twist nu = [w; R^T v] and the covariance's diagonal
(dp, dv, dtheta, db_a, db_g).
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from uvmms_physics import spatial

N_ERR = 15
SL_DP, SL_DV, SL_DTH, SL_BA, SL_BG = slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12), slice(12, 15)
_EYE = np.eye(N_ERR)


def _cross(a, b):
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def _quat_exp(phi):
    """Unit quaternion (w, x, y, z) of the rotation vector phi (rad)."""
    a = float(np.linalg.norm(phi))
    if a < 1e-12:
        return np.array([1.0, 0.5 * phi[0], 0.5 * phi[1], 0.5 * phi[2]]) / math.sqrt(1 + 0.25 * a * a)
    s = math.sin(0.5 * a) / a
    return np.array([math.cos(0.5 * a), s * phi[0], s * phi[1], s * phi[2]])


def _quat_mul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


@dataclass(frozen=True)
class EkfModel:
    """The filter's parameters (SI): the IMU's noise densities and bias processes (from the
    IMU's own model unless the ``estimator`` section overrides them), the IMU's mount,
    the initial standard deviations and the gravity."""

    gravity: float
    r_imu: np.ndarray  # (3,) m, vehicle axes
    R_vi: np.ndarray  # (3,3) IMU axes to vehicle axes
    arw: float  # rad/s/sqrt(Hz)
    vrw: float  # m/s^2/sqrt(Hz)
    gyro_bias_psd: float  # (rad/s)^2/s, driving noise of the gyro bias
    accel_bias_psd: float  # (m/s^2)^2/s
    gyro_bias_tau: float  # s (inf: random walk)
    accel_bias_tau: float
    initial_std: np.ndarray  # (15,) std of dp, dv, dtheta, db_a, db_g
    initial_bias_std: tuple = (0.0, 0.0)


def _bias_psd(err) -> tuple[float, float]:
    """(driving PSD, time constant) of an AxisErrors' bias process."""
    if err.bias_model == "random_walk":
        return err.bias_random_walk ** 2, math.inf
    if err.bias_model == "gauss_markov":
        return 2 * err.bias_instability ** 2 / err.correlation_time, err.correlation_time
    return 0.0, math.inf


def ekf_model_for(imu_model, initial_std=None, *, tuning: float = 1.0) -> EkfModel:
    """The filter's model from the IMU's model (``models.Imu``); ``tuning`` scales the
    process noise (1: the IMU's own numbers)."""
    g, a = imu_model.gyro, imu_model.accel
    qg, tg = _bias_psd(g)
    qa, ta = _bias_psd(a)
    if initial_std is None:
        initial_std = np.concatenate([np.full(3, 0.1), np.full(3, 0.02), np.full(3, math.radians(1.0)),
                                      np.full(3, max(a.bias_instability, 1e-4)),
                                      np.full(3, max(g.bias_instability, 1e-5))])
    return EkfModel(gravity=imu_model.env.gravity, r_imu=imu_model.mount.r, R_vi=imu_model.mount.R_vs,
                    arw=g.noise_density * tuning, vrw=a.noise_density * tuning, gyro_bias_psd=qg * tuning ** 2,
                    accel_bias_psd=qa * tuning ** 2, gyro_bias_tau=tg, accel_bias_tau=ta,
                    initial_std=np.asarray(initial_std, float))


class Eskf:
    """The filter's workspace: nominal state, covariance, the recent nominal states."""

    def __init__(self, model: EkfModel, p0, Q0, v0_world, history: int = 1):
        self.model = model
        self.p = np.array(p0, float)
        self.v = np.array(v0_world, float)
        self.Q = np.array(Q0, float) / np.linalg.norm(Q0)
        self.b_a = np.zeros(3)
        self.b_g = np.zeros(3)
        self.P = np.diag(model.initial_std ** 2)
        self.w = np.zeros(3)  # the last bias-corrected angular rate, vehicle axes
        self.history: deque = deque(maxlen=max(1, history + 1))
        self._push()

    # -- state -------------------------------------------------------------------------
    def R(self):
        return spatial.quat_to_rot(self.Q)

    def _push(self):
        self.history.append((self.p.copy(), self.v.copy(), self.Q.copy(), self.b_g.copy(), self.w.copy()))

    def nominal(self, delay: int = 0):
        """(p, v, Q, b_g, w) ``delay`` ticks ago (the oldest kept if further)."""
        return self.history[max(0, len(self.history) - 1 - delay)]

    # -- propagation ---------------------------------------------------------------------
    def predict(self, gyro: np.ndarray, accel: np.ndarray, h: float) -> None:
        """Advance over h with the IMU's outputs (its own axes) held over the step."""
        md = self.model
        w = md.R_vi @ gyro - self.b_g
        f = md.R_vi @ accel - self.b_a - _cross(w, _cross(w, md.r_imu))  # at O_0 (omega_dot x r left out)
        R = self.R()
        a = R @ f + np.array([0.0, 0.0, md.gravity])
        self.p = self.p + self.v * h + 0.5 * a * h * h
        self.v = self.v + a * h
        self.Q = _quat_mul(self.Q, _quat_exp(w * h))
        self.Q /= np.linalg.norm(self.Q)
        F, Qd = self._constants(h)
        self.b_a *= self._decay[0]
        self.b_g *= self._decay[1]
        self.w = w
        F[SL_DV, SL_DTH] = -R @ _skew(f)
        F[SL_DV, SL_BA] = -R
        F[SL_DTH, SL_DTH] = -_skew(w)
        Fh = F * h
        Phi = _EYE + Fh + 0.5 * Fh @ Fh
        self.P = Phi @ self.P @ Phi.T + Qd
        self.P = 0.5 * (self.P + self.P.T)
        self._push()

    def _constants(self, h: float):
        """(F with its state-independent blocks, diag Q_d, the biases' decay) for step h (computed once per h)."""
        if getattr(self, "_h", None) != h:
            md = self.model
            F = np.zeros((N_ERR, N_ERR))
            F[SL_DP, SL_DV] = np.eye(3)
            F[SL_DTH, SL_BG] = -np.eye(3)
            if math.isfinite(md.accel_bias_tau):
                F[SL_BA, SL_BA] = -np.eye(3) / md.accel_bias_tau
            if math.isfinite(md.gyro_bias_tau):
                F[SL_BG, SL_BG] = -np.eye(3) / md.gyro_bias_tau
            Qd = np.zeros(N_ERR)
            Qd[SL_DV] = md.vrw ** 2 * h
            Qd[SL_DTH] = md.arw ** 2 * h
            Qd[SL_BA] = md.accel_bias_psd * h
            Qd[SL_BG] = md.gyro_bias_psd * h
            self._h, self._F, self._Qd = h, F, np.diag(Qd)
            self._decay = (math.exp(-h / md.accel_bias_tau), math.exp(-h / md.gyro_bias_tau))
        return self._F, self._Qd

    # -- correction ----------------------------------------------------------------------
    def _perturbed(self, dx, base):
        p, v, Q, b_g, w = base
        return (p + dx[SL_DP], v + dx[SL_DV], _quat_mul(Q, _quat_exp(dx[SL_DTH])), b_g + dx[SL_BG],
                w - dx[SL_BG])

    def jacobian(self, hfun, eps: float = 1e-6) -> np.ndarray:
        """(m, 15) dh/d(dx) at the present state by central differences (the oracle of the
        analytic Jacobians, and the fallback without one)."""
        cur = self.nominal(0)
        cols = []
        for i in range(N_ERR):
            d = np.zeros(N_ERR)
            d[i] = eps
            xp, xm = self._perturbed(d, cur), self._perturbed(-d, cur)
            cols.append((np.asarray(hfun(*xp[:3], xp[4]), float) - np.asarray(hfun(*xm[:3], xm[4]), float)) / (2 * eps))
        return np.column_stack(cols)

    def update(self, y: np.ndarray, hfun, R_n: np.ndarray, *, H: np.ndarray | None = None, delay: int = 0,
               angle: tuple = ()) -> float:
        """Fold in y (m,) ~ hfun(p, v, Q, w) + N(0, R_n); H (m, 15) its Jacobian at the
        present state (None: by central differences); ``delay`` ticks of latency;
        ``angle``: indices of y that are angles (innovation wrapped). Returns the
        innovation's NIS (normalised innovation squared)."""
        y = np.asarray(y, float)
        base = self.nominal(delay)
        y_hat = np.asarray(hfun(*base[:3], base[4]), float)
        if H is None:
            H = self.jacobian(hfun)
        e = y - y_hat
        for i in angle:
            e[i] = (e[i] + math.pi) % (2 * math.pi) - math.pi
        S = H @ self.P @ H.T + R_n
        K = np.linalg.solve(S, H @ self.P).T
        dx = K @ e
        IKH = np.eye(N_ERR) - K @ H
        self.P = IKH @ self.P @ IKH.T + K @ R_n @ K.T
        self.P = 0.5 * (self.P + self.P.T)
        self.p = self.p + dx[SL_DP]
        self.v = self.v + dx[SL_DV]
        self.Q = _quat_mul(self.Q, _quat_exp(dx[SL_DTH]))
        self.Q /= np.linalg.norm(self.Q)
        self.b_a = self.b_a + dx[SL_BA]
        self.b_g = self.b_g + dx[SL_BG]
        self.w = self.w - dx[SL_BG]
        self.history[-1] = (self.p.copy(), self.v.copy(), self.Q.copy(), self.b_g.copy(), self.w.copy())
        return float(e @ np.linalg.solve(S, e))

    # -- outputs -------------------------------------------------------------------------
    def twist(self) -> np.ndarray:
        """(6,) body twist [omega (rad/s); v (m/s)] at O_0, vehicle axes."""
        return np.concatenate([self.w, self.R().T @ self.v])

    def std(self) -> np.ndarray:
        """(15,) standard deviations of dp, dv, dtheta, db_a, db_g."""
        return np.sqrt(np.maximum(np.diag(self.P), 0.0))
