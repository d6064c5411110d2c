"""``SampledController``: all controllers of a scenario as one sampled-data unit (the
monolithic reference's controller; the FMUs wrap the same classes)."""
from __future__ import annotations

import numpy as np

import uvmms_physics as up
from uvmms_physics import coarse
from uvmms_physics.disturbance import body_wrench
from uvmms_physics.layout import SL_NU, SL_P, SL_Q, sl_q, sl_qd
from uvmms_physics.thrusters import ThrusterBank

from .scenario_spec import Scenario


def _f(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=float)


class SampledController:
    """All controllers of a scenario as one sampled-data unit: ``controller(t, x) -> Inputs``.

    Called at t_k = start_time + k * step_size (k = 0, 1, 2, ... in order; repeating the
    last k returns the same inputs without advancing), it evaluates from the state x(t_k):
    the references at t_k (values and analytic rates), the inverse kinematics of task-space
    arms (warm-started), the vehicle PD (thruster forces -> w_thr), the joint PIDs with
    their integrators I_k, and then advances every integrator to I_{k+1} = I_k + e_k h.

    With ``feedforward: gravity`` an arm's PID adds the static joint torques at x(t_k)
    (``feedforward.py``); a task arm's record also holds its end-effector tracking error
    at t_k (``task_space.py``).

    State (``get_state``/``set_state``): [k_last, PID integrators of the joint/task arms
    in arm order, IK warm starts of the task arms, thruster forces (with a thruster model)].
    ``log`` keeps one record per sample.

    With a thruster model (``scenario.thrusters``) the vehicle PD's output is the demand:
    the ``ThrusterBank`` turns it into commands and lagged forces, the forces f_k (the
    bank's state at t_k) act over the step, and the bank then advances with the demand
    held, as the thruster FMU does.
    """

    def __init__(self, scenario: Scenario, step_size: float | None = None):
        self.scenario = sc = scenario
        self.model = m = scenario.model
        self.step_size = float(step_size if step_size is not None else sc.step_size)
        self.t0 = sc.start_time
        vc = sc.vehicle_controller
        self.vehicle = vc.build(m) if vc.enabled else None
        self.n_thr = m.thruster_matrix.shape[1]
        x0 = sc.x0()
        self.pids = [a.build_pid(m, x0) for a in sc.arms]
        self.tasks = [a.build_task(m, q0=x0[sl_q(m.nq, m.arm_slice(a.index).start, m.arm_slice(a.index).stop)])
                      for a in sc.arms]
        self.feedforwards = [a.build_feedforward(m) for a in sc.arms]
        self._slices = [m.arm_slice(a.index) for a in sc.arms]
        # an arm whose joint reference is constant (holding a pose) is evaluated once
        self._const_refs = [None if ts is not None else a.control.constant_reference(a)
                            for a, ts in zip(sc.arms, self.tasks)]
        self._nan = np.full(m.nq, np.nan)
        self.current = sc.current_sampler(self.step_size)  # None: the system file's fluid velocity
        self.thrusters = ThrusterBank(sc.thrusters) if sc.thrusters is not None else None
        self.environment = None  # the tether and the seabed contact (uvmms_environment), sampled like their FMUs
        if getattr(sc, "tether", None) is not None or getattr(sc, "seabed", None) is not None:
            from .environment_step import EnvironmentStep
            self.environment = EnvironmentStep(sc, self.step_size)
        self.reset()

    def reset(self) -> None:
        for c in self._stateful():
            c.reset()
        self._k = None
        self._last = None
        self.log: list[dict] = []

    # -- state ----------------------------------------------------------------------------
    def _stateful(self) -> list:
        return [c for c in (*self.pids, *self.tasks, self.thrusters, self.environment) if c is not None]

    def get_state(self) -> np.ndarray:
        parts = [np.array([-1.0 if self._k is None else float(self._k)])]
        parts += [c.get_state() for c in self._stateful()]
        return np.concatenate(parts)

    def set_state(self, state) -> None:
        s = np.asarray(state, dtype=float).ravel()
        comps = self._stateful()
        need = 1 + sum(c.n for c in comps)
        if s.shape != (need,):
            raise ValueError(f"SampledController state: expected {need} values, got shape {s.shape}")
        self._k = None if s[0] < 0 else int(round(s[0]))
        self._last = None
        i = 1
        for c in comps:
            c.set_state(s[i:i + c.n])
            i += c.n

    # -- references -----------------------------------------------------------------------
    def vehicle_reference(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(eta_ref (6,), eta_ref_rate (6,)) at t: x y z (m) roll pitch yaw (rad)."""
        return self.scenario.vehicle_reference_at(t)

    # -- the control law ------------------------------------------------------------------
    def __call__(self, t: float, x: np.ndarray) -> coarse.Inputs:
        h = self.step_size
        k = int(round((t - self.t0) / h))
        if abs(t - (self.t0 + k * h)) > 1e-9 * max(1.0, abs(t)):
            raise ValueError(f"SampledController called at t = {t!r}, not on its grid t0 + k*{h:g}")
        if self._k is not None and k == self._k and self._last is not None:
            return self._last
        if self._k is not None and k != self._k + 1:
            raise ValueError(f"SampledController called at sample {k} after sample {self._k}: samples must come "
                             "in order (use get_state/set_state to roll back)")
        m = self.model
        nq = m.nq
        x = np.ascontiguousarray(x, dtype=float)
        p, Q, nu = x[SL_P], x[SL_Q], x[SL_NU]
        q, qd = x[sl_q(nq)], x[sl_qd(nq)]
        rec: dict = {"t": t}
        eta_ref, eta_rate = self.vehicle_reference(t)
        rec["eta_ref"], rec["eta_ref_rate"] = eta_ref, eta_rate
        if self.vehicle is not None:
            u, rec["alloc_residual"] = self.vehicle.thrust_and_residual(p, Q, nu, eta_ref, eta_rate)
        else:
            u = np.zeros(self.n_thr)
        if self.thrusters is not None:  # u is the demand; the lagged force f_k acts over the step
            rec["thrust_demand"] = u
            rec["thrust_command"], u = self.thrusters.outputs(u)
            self.thrusters.advance(rec["thrust_demand"], h)
        w_thr = up.thrust_wrench(m, u) if self.n_thr else np.zeros(6)
        tau = np.zeros(nq)
        q_ref = self._nan.copy()
        qd_ref = self._nan.copy()
        task = {}
        for a, pid, ts, ff, sl, const in zip(self.scenario.arms, self.pids, self.tasks, self.feedforwards,
                                             self._slices, self._const_refs):
            if pid is None:
                tq = a.control.open_loop_torque(a, t)  # an open-loop arm (mode torque): the torques as given
                if tq is not None:
                    tau[sl] = tq
                continue
            if ts is not None:  # task space: IK of the end-effector reference, and the tracking error at t_k
                smp = ts.evaluate(t)
                qr, qdr = _f(smp.q_ref), _f(smp.qd_ref)
                task[a.name] = (smp, *ts.error(q[sl], smp))
            elif const is not None:
                qr, qdr = const
            else:
                qr, qdr = a.reference_at(t)
                qr, qdr = _f(qr), _f(qdr)
            pid.step_into(q[sl], qd[sl], qr, qdr, None if ff is None else _f(ff.torque(Q, q[sl])), h, tau[sl])
            q_ref[sl], qd_ref[sl] = qr, qdr
        v_f = a_f = None
        if self.current is not None:  # linear over the step: V_k, (V_{k+1} - V_k) / h
            v_f, a_f = self.current.inputs(k)
        rec.update(thrust=u, tau=tau, q_ref=q_ref, qd_ref=qd_ref, task=task, v_f=v_f, a_f=a_f)
        self.log.append(rec)
        self._k = k
        d = self.scenario.disturbance  # the wrench at t_k, held over the step like the FMU's output
        w_ext = None if d is None else body_wrench(*d.wrench_at(t), d.frame == "world", Q)
        if self.environment is not None:  # the tether's and the seabed's wrench at t_k, held over the step
            w_env, rec["environment"] = self.environment(k, t, x, self.model.spec.environment.fluid_velocity
                                                         if v_f is None else v_f)
            w_ext = w_env if w_ext is None else w_ext + w_env
            if self.environment.joint_torque is not None:  # a tether on a link: its J^T F on the joints
                tau = tau + self.environment.joint_torque
        self._last = coarse.Inputs(tau=tau, w_thr=w_thr, fluid_velocity=v_f, fluid_acceleration=a_f, w_ext=w_ext,
                                   link_wrench=None if self.environment is None or not self.environment.links
                                   else self.environment.link_wrench)
        return self._last


