"""The navigation system of a scenario: its sensors run on the control grid and the
error-state filter (``ekf``) fed by them, stepped once per control tick. The same object
serves the monolithic reference (``feedback.EstimatedFeedback``) and a sensor unit.

At tick k (t_k = t0 + k h): every sensor updates (samples when due, releases what its
latency lets out); the filter propagates from t_{k-1} with the IMU output of tick k-1
held over the step, then folds in each aiding sensor's measurement that came out at t_k
(with its latency), and its estimate is the output at t_k.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from uvmms_physics import spatial

from . import ekf as ek
from . import models as sm
from .ekf import _cross

AFTER_INPUTS = ("imu", "force_torque")  # sensors of what the inputs over the coming step make (nu_dot, wrenches)
ESTIMATE_NAMES = (["p_hat_1", "p_hat_2", "p_hat_3", "roll_hat", "pitch_hat", "yaw_hat"]
                  + [f"nu_hat_{i}" for i in range(1, 7)]
                  + [f"std_{s}" for s in ("x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw")])
ESTIMATE_UNITS = (["m"] * 3 + ["rad"] * 3 + ["rad/s"] * 3 + ["m/s"] * 3 + ["m"] * 3 + ["m/s"] * 3 + ["rad"] * 3)


@dataclass(frozen=True)
class EstimatorSpec:
    """The ``estimator`` section: the IMU and the aiding sensors by name, the process
    noise scale and the initial standard deviations (15,)."""

    imu: str
    aiding: tuple[str, ...]
    tuning: float = 1.0
    initial_std: np.ndarray | None = None
    feedback: bool = False  # the vehicle controller reads the estimate (vehicle_controller.feedback: estimated)
    seed: int = 0  # the initial estimate's error: drawn from N(0, initial_std^2) (position, velocity, attitude)


def _yaw(R):
    return math.atan2(R[1, 0], R[0, 0])


class Navigation:
    """Sensors (``config.SensorSpec`` built) and, with an ``EstimatorSpec``, the filter."""

    def __init__(self, sensor_specs, estimator: EstimatorSpec | None, x0: np.ndarray, step_size: float,
                 noise_on: bool = True, model=None, joints: tuple = ()):
        self.specs = {s.name: s for s in sensor_specs}
        self.model = model  # the system's (the links' motion of sensors fixed on links)
        self._on_links = any(getattr(getattr(s.model, "mount", None), "body", 0) != 0 for s in sensor_specs)
        if self._on_links and model is None:
            raise ValueError("navigation: sensors on links need the system's model")
        self._kin_data = None
        self._joint_ft = any(s.model.kind == "force_torque" and s.model.mount.body != 0 for s in sensor_specs)
        self.sensors = {s.name: s.build(noise_on) for s in sensor_specs}
        self.estimator = estimator
        self.h = float(step_size)
        self.x0 = np.asarray(x0, float)
        self.joint_specs = tuple(joints)  # joint_estimator.JointEstimatorSpec: arms read through their estimate
        if self.joint_specs and model is None:
            raise ValueError("navigation: a joint estimate needs the system's model (its initial joints)")
        self.reset()

    def reset(self):
        for s in self.sensors.values():
            s.reset()
        self.k = None
        self.filter = None
        self._imu_last = None
        if self.estimator is not None:
            imu = self.specs[self.estimator.imu].model
            md = ek.ekf_model_for(imu, self.estimator.initial_std, tuning=self.estimator.tuning)
            delay = max((self.specs[n].timing.delay for n in self.estimator.aiding), default=0)
            R0 = spatial.quat_to_rot(self.x0[3:7])
            # the filter starts from the true initial state plus an error drawn from its own P0 (seeded):
            # it knows the start only as well as it says (a consistent start for the NEES)
            d0 = md.initial_std[:9] * np.random.Generator(np.random.PCG64(self.estimator.seed)).standard_normal(9)
            Q0 = ek._quat_mul(self.x0[3:7], ek._quat_exp(d0[6:9]))
            self.filter = ek.Eskf(md, self.x0[0:3] + d0[0:3], Q0, R0 @ self.x0[10:13] + d0[3:6], history=delay)
        self.nis: dict[str, list] = {n: [] for n in (self.estimator.aiding if self.estimator else ())}
        self.joints = {}
        if self.joint_specs:
            from uvmms_physics.layout import sl_q, sl_qd

            from .joint_estimator import JointEstimator

            nq = self.model.nq
            q0, qd0 = self.x0[sl_q(nq)], self.x0[sl_qd(nq)]
            self.joints = {j.arm: JointEstimator(j, self.specs[j.sensor].timing, q0[j.joints], qd0[j.joints], self.h)
                           for j in self.joint_specs}

    def observe(self, k: int, motion: sm.Motion) -> None:
        """Tick k (in order) with the true motion at t_k (p, R, nu; one sample): every sensor
        but the IMUs updates, the filter propagates over [t_{k-1}, t_k] with the IMU output of
        tick k-1 and folds in what came out at t_k. Then the estimate at t_k is ready."""
        if self.k is not None and k == self.k:
            return
        if self.k is not None and k != self.k + 1:
            raise ValueError(f"navigation: tick {k} after tick {self.k}; ticks must come in order")
        self.k = k
        motion = self._with_links(motion)
        for s in self.sensors.values():
            if s.model.kind not in AFTER_INPUTS:
                s.update(k, motion)
        for j in self.joints.values():
            enc = self.sensors[j.spec.sensor]
            j.step(enc.fresh, enc.y)
        f = self.filter
        if f is None:
            return
        if self._imu_last is not None:
            f.predict(self._imu_last[:3], self._imu_last[3:], self.h)
        for name in self.estimator.aiding:
            s = self.sensors[name]
            if s.fresh and s.valid > 0:
                self.nis[name].append(self._update(s))

    def preload(self, motion: sm.Motion, n_ticks: int) -> None:
        """Every sensor's measurements of a whole record at once (``SampledSensor.preload``;
        ``motion`` the true motion at the ticks 0 .. n_ticks-1, nu_dot the acceleration over
        each coming step): ``observe`` and ``sample_inertial`` then take motion None and give
        what stepping with those motions gives (the filter fed by a recorded truth)."""
        motion = self._with_links(motion)
        for s in self.sensors.values():
            s.preload(motion, n_ticks)

    def sample_inertial(self, k: int, motion: sm.Motion) -> None:
        """Tick k's inertial sample (IMUs, force/torque sensors), after the inputs of the step [t_k, t_k+1] are known:
        ``motion.nu_dot`` is the acceleration at t_k with them (the right limit, the
        acceleration over the coming step); the filter propagates with it at tick k+1."""
        motion = self._with_links(motion)
        for s in self.sensors.values():
            if s.model.kind in AFTER_INPUTS:
                s.update(k, motion)
        if self.filter is not None:
            imu = self.sensors[self.estimator.imu]
            if imu.valid:
                self._imu_last = imu.y.copy()

    def _with_links(self, motion: sm.Motion) -> sm.Motion:
        """``motion`` with every link's motion (``kinematics.link_motion``) when a sensor sits on a link."""
        if not self._on_links or motion is None:
            return motion
        from uvmms_physics.model import create_data

        from .kinematics import joint_wrenches, link_motion

        self._kin_data = self._kin_data or create_data(self.model)
        if motion.links is None:
            motion = dataclasses.replace(motion, links=link_motion(self.model, self._kin_data, motion))
        if self._joint_ft and motion.nu_dot is not None and motion.f_joint is None:  # (the model's current, no load)
            motion = dataclasses.replace(motion, f_joint=joint_wrenches(self.model, self._kin_data, motion))
        return motion

    def _update(self, s) -> float:
        m, f, d = s.model, self.filter, s.timing.delay
        y, h, R_n, H = measurement(m, s.y, s.timing.period, f)
        return f.update(y, h, R_n, H=H, delay=d, angle=(0,) if m.kind == "compass" else ())

    # -- outputs ---------------------------------------------------------------------------
    def estimate(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(p (3,), Q (4,), nu (6,)) the filter's estimate at the present tick."""
        f = self.filter
        return f.p.copy(), f.Q.copy(), f.twist()

    def estimate_row(self) -> np.ndarray:
        """The values of ``ESTIMATE_NAMES``."""
        p, Q, nu = self.estimate()
        return np.concatenate([p, spatial.rpy_from_rot(spatial.quat_to_rot(Q)), nu, self.filter.std()[:9]])

    def joint_estimate(self, arm: str) -> tuple[np.ndarray, np.ndarray]:
        """(q_hat (L,), qd_hat (L,)) of arm ``arm`` at the present tick (``joint_estimator``)."""
        j = self.joints[arm]
        return j.q.copy(), j.qd.copy()

    def joint_names(self) -> list[str]:
        """The joint estimate's values: q_hat_<arm>_<l> then qd_hat_<arm>_<l>, per arm."""
        return [f"{v}_{a}_{l}" for a, j in self.joints.items() for v in ("q_hat", "qd_hat")
                for l in range(1, len(j.q) + 1)]

    def joint_units(self) -> list[str]:
        arms = {a.name: a for a in self.model.spec.arms} if self.joints else {}
        out = []
        for a in self.joints:
            u = ["rad" if jt.type == "revolute" else "m" for jt in arms[a].joints]
            out += u + [x + "/s" for x in u]
        return out

    def joint_row(self) -> np.ndarray:
        return np.concatenate([np.concatenate([j.q, j.qd]) for j in self.joints.values()]) if self.joints \
            else np.zeros(0)

    def measurement_names(self) -> list[str]:
        return [f"{n}.{o}" for n, s in self.sensors.items() for o in s.model.outputs]

    def measurement_units(self) -> list[str]:
        return [u for s in self.sensors.values() for u in s.model.units]

    def measurement_row(self) -> np.ndarray:
        return np.concatenate([s.y for s in self.sensors.values()]) if self.sensors else np.zeros(0)


def _skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def measurement(m, y: np.ndarray, period: float, f: ek.Eskf):
    """(y, h(p, v, Q, w), R_n, H) of an aiding sensor's output y for the filter f: what it
    measures of the state, its noise covariance and the analytic Jacobian at f's present
    state (the error state [dp, dv, dtheta, db_a, db_g]; R_true = R exp([dtheta]x), w = w_m - b_g):

        USBL, GNSS  y = p + R r               H_dp = I, H_dth = -R [r]x
        depth  y = (p + R r)_z                the third row of those
        DVL    y = R_vs^T (R^T v + w x r)     H_dv = R_vs^T R^T, H_dth = R_vs^T [R^T v]x, H_dbg = R_vs^T [r]x
        compass y = atan2(M_10, M_00), M = R R_vs: dy = (M_00 dM_10 - M_10 dM_00) / (M_00^2 + M_10^2),
               dM/dth_i = R [e_i]x R_vs
    """
    r, Rvs = m.mount.r, m.mount.R_vs
    R = f.R()
    H = np.zeros((3, ek.N_ERR))
    if m.kind in ("usbl", "gnss", "depth"):
        H[:, ek.SL_DP] = np.eye(3)
        H[:, ek.SL_DTH] = -R @ _skew(r)
        if m.kind in ("usbl", "gnss"):
            var = np.diag(m.std() ** 2) if m.kind == "gnss" else np.eye(3) * float(m.std(y[None, :3])[0]) ** 2
            return y[:3], lambda p, v, Q, w: p + spatial.quat_to_rot(Q) @ r, var, H
        e = m.pressure
        var = (e.noise_density ** 2 / period + e.resolution ** 2 / 12) / (m.env.fluid_density * m.env.gravity) ** 2
        return y[1:2], lambda p, v, Q, w: [(p + spatial.quat_to_rot(Q) @ r)[2]], np.array([[var]]), H[2:3]
    if m.kind == "dvl":
        e = m.beam
        B = m.beams
        var = e.noise_density ** 2 / period + e.resolution ** 2 / 12
        H[:, ek.SL_DV] = Rvs.T @ R.T
        H[:, ek.SL_DTH] = Rvs.T @ _skew(R.T @ f.v)
        H[:, ek.SL_BG] = Rvs.T @ _skew(r)
        return (y[:3], lambda p, v, Q, w: Rvs.T @ (spatial.quat_to_rot(Q).T @ v + _cross(w, r)),
                var * np.linalg.inv(B.T @ B), H)
    if m.kind == "compass":
        e = m.heading
        var = e.noise_density ** 2 / period + e.resolution ** 2 / 12
        M = R @ Rvs
        h1 = np.zeros((1, ek.N_ERR))
        n2 = M[0, 0] ** 2 + M[1, 0] ** 2
        for i in range(3):
            dM = R @ _skew(np.eye(3)[i]) @ Rvs
            h1[0, 6 + i] = (M[0, 0] * dM[1, 0] - M[1, 0] * dM[0, 0]) / n2
        return (y[0:1] - e.bias, lambda p, v, Q, w: [_yaw(spatial.quat_to_rot(Q) @ Rvs)], np.array([[var]]), h1)
    raise ValueError(f"estimator: a {m.kind} cannot aid the filter; expected a usbl, gnss, depth, compass or dvl")
