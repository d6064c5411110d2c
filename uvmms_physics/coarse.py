"""The coarse approach (paper Section 5.3, Algorithm 5) as a monolithic simulator.

The whole state x = [p, Q, nu, q, qd] (see ``dynamics``) is integrated at once, either
with fixed-step classical RK4 (compiled, inputs held over each step: the sampled-data
setting the co-simulation is compared in) or with scipy's adaptive DOP853 over the same
hold intervals, as a cross-check. This is the accuracy reference for co-simulation work.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from . import flow as _flow
from . import kernels, spatial
from .dynamics import _fee, _fluid, thrust_wrench
from .model import Model, create_data


@dataclass
class Inputs:
    """Inputs held over one control interval."""

    tau: np.ndarray  # (nq,) N m or N
    w_thr: np.ndarray  # (6,) thruster wrench [n; f] at O_0, vehicle axes
    f_ee: np.ndarray | None = None  # (K,6)
    # (3,) uniform or (nb,3) per body (row i: body i at its CoB), world axes (``flow``):
    fluid_velocity: np.ndarray | None = None  # m/s, at the interval's start (None: the model's)
    fluid_acceleration: np.ndarray | None = None  # m/s^2; the velocity's slope over the interval
    w_ext: np.ndarray | None = None  # (6,) another wrench [n; f] at O_0, vehicle axes (a disturbance), or None
    # x (nx,) -> (nb,6): a wrench [n; f] on each link at its origin, link axes (the seabed's contact; row 0
    # unused), sampled at the start of every integration step and held over it; or None
    link_wrench: Callable[[np.ndarray], np.ndarray] | None = None

    def vehicle_wrench(self) -> np.ndarray:
        """The wrench on the vehicle at O_0 the kernels take: w_thr (+ w_ext)."""
        w = np.asarray(self.w_thr, float)
        return w if self.w_ext is None else w + self.w_ext


Controller = Callable[[float, np.ndarray], Inputs]


def initial_state(model: Model, p=(0, 0, 0), rpy=(0, 0, 0), nu=None, q=None, qd=None) -> np.ndarray:
    """State vector from a position, roll/pitch/yaw (rad), twist and joint values."""
    x = np.zeros(model.nx)
    x[0:3] = p
    x[3:7] = spatial.quat_from_rpy(*rpy)
    if nu is not None:
        x[7:13] = nu
    nq = model.nq
    if q is not None:
        x[13:13 + nq] = q
    if qd is not None:
        x[13 + nq:] = qd
    return x


@dataclass
class SimulationResult:
    t: np.ndarray  # (N,) s
    x: np.ndarray  # (N, nx) states
    rpy: np.ndarray  # (N, 3) rad, roll pitch yaw (ZYX, eq. 11)
    w_arm_on_vehicle: np.ndarray  # (N, K, 6) each arm's reaction wrench on the vehicle at O_0
    tau: np.ndarray  # (N, nq) inputs applied over the interval starting at t
    w_thr: np.ndarray  # (N, 6)
    info: dict = field(default_factory=dict)

    def q(self, model: Model) -> np.ndarray:
        return self.x[:, 13:13 + model.nq]

    def qd(self, model: Model) -> np.ndarray:
        return self.x[:, 13 + model.nq:]


class CoarseSimulator:
    """Monolithic simulator: owns a model, a workspace and a state."""

    def __init__(self, model: Model, x0: np.ndarray):
        self.model = model
        self.data = create_data(model)
        x0 = np.array(x0, dtype=float)
        if x0.shape != (model.nx,):
            raise ValueError(f"x0: expected shape ({model.nx},), got {x0.shape}")
        if not np.all(np.isfinite(x0)):
            raise ValueError("x0: contains NaN or inf")
        x0[3:7] /= np.linalg.norm(x0[3:7])
        self.x = x0
        self._xdot = np.zeros(model.nx)

    def _hold(self, inp: Inputs, x) -> None:
        """The links' wrench of ``inp`` at state x into the workspace (``Data.w_held``; none: off)."""
        d = self.data
        if inp.link_wrench is None:
            if d.n_held[0] != 0.0:
                d.w_held[:] = 0.0
                d.n_held[0] = 0.0
            return
        d.w_held[:] = inp.link_wrench(x)
        d.n_held[0] = 1.0

    def derivative(self, x, inp: Inputs, s: float = 0.0) -> np.ndarray:
        """xdot at state x, s seconds after the start of the interval inp holds over (the
        fluid velocity is then v_f + a_f s)."""
        m = self.model
        self._hold(inp, x)
        v_f, a_f = _fluid(m, inp.fluid_velocity, inp.fluid_acceleration)
        if s:
            v_f = v_f + a_f * s
        out = np.zeros(m.nx)
        kernels.state_derivative_t(m.kernel, self.data.kernel, np.ascontiguousarray(x, float),
                                   np.asarray(inp.tau, float), inp.vehicle_wrench(), _fee(m, inp.f_ee),
                                   v_f, a_f, out)
        return out

    def step_rk4(self, dt: float, inp: Inputs, n_steps: int = 1) -> None:
        """n_steps RK4 steps of dt; the fluid velocity is inp's value at the start plus
        its acceleration times the time since the start (a current linear over the call)."""
        m = self.model
        v_f, a_f = _fluid(m, inp.fluid_velocity, inp.fluid_acceleration)
        if inp.link_wrench is not None:  # the links' contact: sampled at every step's start, held over it
            tau, w, fee = np.asarray(inp.tau, float), inp.vehicle_wrench(), _fee(m, inp.f_ee)
            for j in range(n_steps):
                self._hold(inp, self.x)
                kernels.rk4_steps_t(m.kernel, self.data.kernel, self.x, dt, 1, tau, w, fee,
                                    v_f + a_f * (j * dt) if j else v_f, a_f)
            return
        self._hold(inp, self.x)
        kernels.rk4_steps_t(m.kernel, self.data.kernel, self.x, dt, n_steps, np.asarray(inp.tau, float),
                            inp.vehicle_wrench(), _fee(m, inp.f_ee), v_f, a_f)

    def step_scipy(self, dt: float, inp: Inputs, rtol=1e-11, atol=1e-12) -> None:
        from scipy.integrate import solve_ivp

        sol = solve_ivp(lambda t, x: self.derivative(x, inp, t), (0.0, dt), self.x, method="DOP853",
                        rtol=rtol, atol=atol)
        if not sol.success:
            raise RuntimeError(f"scipy integrator failed: {sol.message}")
        self.x = sol.y[:, -1].copy()
        self.x[3:7] /= np.linalg.norm(self.x[3:7])

    def reactions(self, inp: Inputs) -> np.ndarray:
        """(K,6) reaction wrench of each arm on the vehicle at O_0 (vehicle axes) at the
        current state: minus the wrench the vehicle exerts on the arm (eq. 32, Alg. 3)."""
        self.derivative(self.x, inp)
        return -np.einsum("kji,kj->ki", self.model.XA, self.data.wA)


def simulate(model: Model, x0: np.ndarray, t_end: float, dt: float, controller: Controller | None = None,
             *, method: str = "rk4", control_dt: float | None = None, record_dt: float | None = None,
             t0: float = 0.0, on_rows: Callable[[SimulationResult], None] | None = None,
             chunk_rows: int = 1000, flow: _flow.BodyFlow | None = None,
             flow_points: Callable | None = None) -> SimulationResult:
    """Simulate from t0 to t_end.

    dt: integration step (s; RK4) — for method='scipy' the adaptive integrator runs over
    each control interval. controller(t, x) -> Inputs is sampled every control_dt
    (default dt) and held (zero-order hold). Records every record_dt (default control_dt).
    Unless the Inputs give a fluid velocity, the current is the model's, v_f at t0 with
    the constant acceleration a_f: v_f + a_f (t - t0), also within each step.

    ``flow(t, p) -> (v_f, a_f)`` (``flow.BodyFlow``): a flow field instead. At every control
    time it is evaluated at the bodies' CoBs (``flow.body_points``) and each body gets its
    own v_f + a_f s over the interval (replacing the Inputs' fluid fields), as the fluid
    unit of the co-simulation feeds the plant FMUs once per communication step.
    ``flow_points(model, data, x) -> (nb,3)``: the points where each body's row is evaluated
    instead of its CoB (``flow.body_points``; a merged body's row at one of its parts').

    ``on_rows(chunk)``: the records are handed over as they come, in SimulationResults of
    about ``chunk_rows`` rows (each chunk's first row is a record time, handed over just
    before the controller is called there), and not kept: memory does not grow with the
    run's length. The last chunk has at least two rows (numpy's batched solves, as in
    a record's reaction wrenches, take another path for one right-hand side and may
    differ from it in the last bit). The last chunk goes out at the end, and also before an error or an
    interrupt is raised (its ``partial`` is then empty); the returned result is empty.
    """
    if method not in ("rk4", "scipy"):
        raise ValueError(f"Unknown method {method!r}. Must be one of 'rk4', 'scipy'.")
    if dt <= 0 or t_end <= t0:
        raise ValueError(f"need dt > 0 and t_end > t0, got dt={dt}, t0={t0}, t_end={t_end}")
    control_dt = dt if control_dt is None else control_dt
    record_dt = control_dt if record_dt is None else record_dt
    sub = int(round(control_dt / dt))
    every = int(round(record_dt / control_dt))
    if abs(sub * dt - control_dt) > 1e-12 or abs(every * control_dt - record_dt) > 1e-12 or sub < 1 or every < 1:
        raise ValueError("control_dt must be a multiple of dt, and record_dt a multiple of control_dt")
    n_ctrl = int(round((t_end - t0) / control_dt))
    sim = CoarseSimulator(model, x0)
    nq = model.nq
    zero = Inputs(tau=np.zeros(nq), w_thr=np.zeros(6))
    drift = bool(np.any(model.fluid_acceleration))
    records = ([], [], [], [], [], [])
    flush = None
    if on_rows is not None:
        def flush(n=None):  # the (first n) records so far to on_rows, then forgotten
            n = min(map(len, records)) if n is None else n
            if n:
                chunk = _result(*(r[:n] for r in records), method, dt, control_dt)
                for r in records:
                    del r[:]
                on_rows(chunk)
    try:
        _run(sim, controller, zero, drift, t0, control_dt, dt, sub, every, n_ctrl, method, records,
             flush, max(1, int(chunk_rows)), flow, flow_points or _flow.body_points)
    except KeyboardInterrupt as exc:  # Ctrl-C or SIGTERM: keep the complete records so far
        n = min(map(len, records))
        if flush is not None:
            flush(n)
            n = 0
        exc.partial = _result(*(r[:n] for r in records), method, dt, control_dt)
        raise
    except FloatingPointError as exc:
        if flush is not None:
            flush()
            exc.partial = _result([], [], [], [], [], [], method, dt, control_dt)
        raise
    if flush is not None:
        flush()
    return _result(*records, method, dt, control_dt)


def _run(sim, controller, zero, drift, t0, control_dt, dt, sub, every, n_ctrl, method, records, flush=None,
         chunk_rows=1000, flow=None, flow_points=_flow.body_points):
    """The control loop of simulate(), appending to its record lists (handed to flush()
    every chunk_rows records, before the controller's call at a record time). drift: the
    model's own current accelerates (its fluid velocity is then advanced to each control time)."""
    ts, xs, rpys, wrs, taus, wts = records
    model = sim.model
    kin = create_data(model) if flow is not None else None  # the flow's kinematics: apart from the simulator's
    for k in range(n_ctrl + 1):
        t = t0 + k * control_dt  # time as an integer count of steps
        if flush is not None and k % every == 0 and len(ts) >= chunk_rows and n_ctrl - k >= every:
            flush()  # (not before the last row: a chunk of one row would be the only one of its size)
        inp = controller(t, sim.x.copy()) if controller is not None else zero
        if flow is not None:  # the field at every body's CoB, linear over the interval
            v_f, a_f = _flow.sample(flow, t, flow_points(model, kin, sim.x))
            inp = dataclasses.replace(inp, fluid_velocity=v_f, fluid_acceleration=a_f)
        elif inp.fluid_velocity is None and drift:  # the model's current: v_f(t0) + a_f (t - t0)
            inp = dataclasses.replace(inp, fluid_velocity=model.fluid_velocity + model.fluid_acceleration * (t - t0))
        if k % every == 0:
            ts.append(t)
            xs.append(sim.x.copy())
            rpys.append(spatial.rpy_from_rot(spatial.quat_to_rot(sim.x[3:7])))
            wrs.append(sim.reactions(inp))
            taus.append(np.array(inp.tau, float))
            wts.append(np.array(inp.w_thr, float))
        if k == n_ctrl:
            break
        try:
            if method == "rk4":
                sim.step_rk4(dt, inp, sub)
            else:
                sim.step_scipy(control_dt, inp)
        except (np.linalg.LinAlgError, ZeroDivisionError, FloatingPointError) as exc:
            err = FloatingPointError(f"coarse simulation diverged between t = {t:.6g} s and "
                                     f"{t + control_dt:.6g} s ({exc})")
            err.partial = _result(ts, xs, rpys, wrs, taus, wts, method, dt, control_dt)
            raise err from None
        if not np.all(np.isfinite(sim.x)):
            err = FloatingPointError(f"coarse simulation diverged at t = {t + control_dt:.6g} s (state not finite)")
            err.partial = _result(ts, xs, rpys, wrs, taus, wts, method, dt, control_dt)
            raise err


def _result(ts, xs, rpys, wrs, taus, wts, method, dt, control_dt) -> SimulationResult:
    return SimulationResult(t=np.array(ts), x=np.array(xs), rpy=np.array(rpys), w_arm_on_vehicle=np.array(wrs),
                            tau=np.array(taus), w_thr=np.array(wts),
                            info={"method": method, "dt": dt, "control_dt": control_dt})


__all__ = ["CoarseSimulator", "Inputs", "SimulationResult", "initial_state", "simulate", "thrust_wrench"]
