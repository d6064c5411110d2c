"""Sensors and the estimator in the monolithic reference: ``EstimatedFeedback`` wraps
the scenario's ``SampledController`` (``controller(t, x) -> Inputs``). At each control
tick t_k it makes the true motion the sensors see from x(t_k), lets the ``Navigation``
observe it, hands the controller x with the vehicle's pose and twist replaced by the
estimate when the vehicle controller's feedback is ``estimated``, and each arm's q, qd by
its joint estimate (``joint_estimator``) when its ``feedback`` is ``estimated``, and then
lets the IMUs sample the acceleration over the coming step (nu_dot at t_k with the
controller's new inputs: the vehicle unit's nu_dot output once they are set), and the
force/torque sensors the arms' reactions with them. ``log`` keeps, per tick, the estimate
row, the joint estimate and the measurements."""
from __future__ import annotations

import dataclasses

import numpy as np

from uvmms_physics import coarse
from uvmms_physics.layout import SL_NU, SL_P, SL_Q, sl_q, sl_qd

from . import kinematics as kin
from .models import Motion
from .navigation import Navigation


class EstimatedFeedback:
    def __init__(self, inner, nav: Navigation, *, feedback: bool, flow=None):
        self.inner = inner
        self.nav = nav
        self.feedback = feedback
        sc = inner.scenario
        self.model = sc.model
        self.t0, self.h = inner.t0, inner.step_size
        self._sim = coarse.CoarseSimulator(self.model, sc.x0())
        self.flow = flow  # a flow field the simulator samples (coarse.simulate's flow), or None
        self._kin = None
        self._need_w = any(s.model.kind == "force_torque" for s in nav.sensors.values())
        self._need_f = any(s.model.kind == "force_torque" and s.model.mount.body != 0 for s in nav.sensors.values())
        self.log: list[dict] = []
        self._k_done = None

    def applied(self, t: float, x: np.ndarray, inp: coarse.Inputs) -> coarse.Inputs:
        """The inputs the simulator applies over the step from t (coarse._run): with a flow
        field its velocity at every body's CoB, with the model's own accelerating current
        that current at t; else the controller's."""
        m = self.model
        if self.flow is not None:
            from uvmms_physics import flow as _flow
            from uvmms_physics.model import create_data

            self._kin = self._kin or create_data(m)
            v_f, a_f = _flow.sample(self.flow, t, _flow.body_points(m, self._kin, x))
            return dataclasses.replace(inp, fluid_velocity=v_f, fluid_acceleration=a_f)
        if inp.fluid_velocity is None and np.any(m.fluid_acceleration):
            return dataclasses.replace(inp, fluid_velocity=m.fluid_velocity + m.fluid_acceleration * (t - self.t0))
        return inp

    def motion(self, x: np.ndarray, inp=None) -> Motion:
        """The true Motion (one sample) at state x; with ``inp`` (the inputs held from t_k on)
        also nu_dot (the right limit at t_k) and the arms' reaction wrenches."""
        m = self.model
        nu_dot = w_arm = qdd = None
        if inp is not None:
            dx = self._sim.derivative(x, inp, 0.0)
            nu_dot, qdd = dx[SL_NU][None], dx[sl_qd(m.nq)][None]
            if self._need_w:
                self._sim.x = np.array(x, float)
                w_arm = self._sim.reactions(inp)[None]
        mo = Motion(p=x[SL_P][None], R=kin.rot_from_quat(x[SL_Q][None]), nu=x[SL_NU][None],
                    nu_dot=nu_dot, q=x[sl_q(m.nq)][None], w_arm=w_arm, qd=x[sl_qd(m.nq)][None], qdd=qdd)
        if inp is not None and self._need_f:  # the joints' wrenches with the inputs the simulator applies
            from uvmms_physics.model import create_data

            self._kin = self._kin or create_data(m)
            mo = dataclasses.replace(mo, f_joint=kin.joint_wrenches(m, self._kin, mo, inp.f_ee, inp.fluid_velocity,
                                                                    inp.fluid_acceleration))
        return mo

    def __call__(self, t: float, x: np.ndarray) -> coarse.Inputs:
        k = int(round((t - self.t0) / self.h))
        if k == self._k_done:  # the same sample again: the same inputs (as SampledController)
            return self._inp
        x = np.asarray(x, float)
        self.nav.observe(k, self.motion(x))
        xf = x
        if (self.nav.filter is not None and self.feedback) or self.nav.joints:
            xf = x.copy()
        if self.nav.filter is not None and self.feedback:
            p, Q, nu = self.nav.estimate()
            xf[SL_P], xf[SL_Q], xf[SL_NU] = p, Q, nu
        nq = self.model.nq
        for arm, j in self.nav.joints.items():  # arms.<arm>.feedback: estimated
            sl = j.spec.joints
            xf[sl_q(nq, sl.start, sl.stop)] = j.q
            xf[sl_qd(nq)][sl] = j.qd
        inp = self.inner(t, xf)
        rec = {"t": t, "measurements": self.nav.measurement_row(),  # (the IMU's: its sample of tick k-1, as the unit's)
               "joints": self.nav.joint_row()}
        # the IMU: the acceleration over the coming step, with the inputs the simulator applies
        mo = self.motion(x, self.applied(t, x, inp))
        self.nav.sample_inertial(k, mo)
        if self.nav.filter is not None:
            rec.update(estimate=self.nav.estimate_row(), true=np.concatenate([x[SL_P], x[SL_Q], x[SL_NU]]),
                       nu_dot=mo.nu_dot[0].copy())
        self.log.append(rec)
        self._inp, self._k_done = inp, k
        return inp


def wrap(scenario, controller, step_size: float, *, noise_on: bool = True, flow=None):
    """The scenario's controller with its sensors and estimator around it
    (``EstimatedFeedback``), or the controller itself when the scenario has none. ``flow``:
    the flow field the run's simulator samples (its velocity is in the IMU's acceleration)."""
    nav = getattr(scenario, "navigation", None)
    if nav is None or not nav.sensors:
        return controller
    est = nav.estimator
    return EstimatedFeedback(controller, nav.build(scenario.x0(), step_size, noise_on),
                             feedback=bool(est is not None and est.feedback), flow=flow)


def navigation_info(wrapped, every: int = 1, n_rows: int | None = None) -> dict | None:
    """What a run's ``info["navigation"]`` holds, from the ticks logged since the last call
    (then forgotten: a chunk's rows, ``every`` ticks per row, at most ``n_rows``): t (N,),
    the measurement names, units and rows (N, m), and with an estimator the estimate
    (N, 21: ``ESTIMATE_NAMES``), the true [p, Q, nu] rows (N, 13), the true nu_dot over each
    coming step (N, 6: the IMU's; ``consistency.truth_motion``) and the NIS per aiding
    sensor since the last call; None without sensors."""
    if not isinstance(wrapped, EstimatedFeedback):
        return None
    from .navigation import ESTIMATE_NAMES, ESTIMATE_UNITS

    log, wrapped.log = wrapped.log, []
    log = log[::every][:n_rows]
    nav = wrapped.nav
    m = len(nav.measurement_names())
    out = {"t": np.array([r["t"] for r in log]), "measurement_names": nav.measurement_names(),
           "measurement_units": nav.measurement_units(),
           "measurements": np.array([r["measurements"] for r in log]).reshape(len(log), m),
           "feedback": wrapped.feedback, "joint_names": nav.joint_names(), "joint_units": nav.joint_units(),
           "joints": np.array([r["joints"] for r in log]).reshape(len(log), len(nav.joint_names()))}
    if nav.filter is not None:
        out.update(estimate_names=list(ESTIMATE_NAMES), estimate_units=list(ESTIMATE_UNITS),
                   estimate=np.array([r["estimate"] for r in log]).reshape(len(log), len(ESTIMATE_NAMES)),
                   true=np.array([r["true"] for r in log]).reshape(len(log), 13),
                   true_nu_dot=np.array([r["nu_dot"] for r in log]).reshape(len(log), 6),
                   nis={k: np.array(v) for k, v in nav.nis.items()})
        for v in nav.nis.values():  # (each chunk its own: joined end to end)
            v.clear()
    return out


def navigation_columns(info: dict | None) -> dict[str, tuple[np.ndarray, str]]:
    """The record's columns of ``info["navigation"]``: "navigation.<estimate>" and
    "navigation.<sensor>_<value>" (the navigation unit's variable names) -> (values, unit)."""
    if not info:
        return {}
    out = {}
    for i, (n, u) in enumerate(zip(info["measurement_names"], info["measurement_units"])):
        out["navigation." + n.replace(".", "_")] = (info["measurements"][:, i], u)
    if "estimate" in info:
        for i, (n, u) in enumerate(zip(info["estimate_names"], info["estimate_units"])):
            out["navigation." + n] = (info["estimate"][:, i], u)
    for i, (n, u) in enumerate(zip(info.get("joint_names", ()), info.get("joint_units", ()))):
        out["navigation." + n] = (info["joints"][:, i], u)
    return out
