"""The monolithic (coarse) reference of a scenario with a payload: the whole system with
the payload merged into the carrying arm's last link while it is carried
(``uvmms_physics.payload.merged_last_link``), the system without it otherwise, with the
same sampled-data controllers carried across the switches; while free, the payload as a
free body (``PayloadUnit``): from its initial state until a pick-up at t1, from the end
effector's pose and twist at a release t2. The same kernels throughout: no second copy
of the dynamics.

The pick-up is the payload unit's inelastic attachment: the whole-system state carries
over unchanged into the merged model (the arm's and the vehicle's velocities are left as
they are, as the co-simulation's units leave them); the payload takes the end effector's
twist, its momentum change I (v_C - v_p) is returned as the impulse. A release on a unit's
output signal (``release_signal``) has no counterpart here (no units): refused.
"""
from __future__ import annotations

import dataclasses

import numpy as np

import uvmms_physics as up
from uvmms_physics import coarse
from uvmms_physics.layout import SL_NU
from uvmms_physics.payload import PayloadUnit, end_effector_frame, merged_last_link

from .scenario import SampledController


class PayloadReferenceError(ValueError):
    """A payload the monolithic reference cannot represent (one line: file, field, why)."""


def monolithic_problem(sc) -> str | None:
    """Why the monolithic reference cannot run scenario ``sc``'s payload (one line), or None."""
    p = sc.payload
    if p is None:
        return None
    if p.release_signal is not None:
        return (f"{sc.source}: payload.release_signal: the monolithic reference cannot release on a unit's output "
                f"({'.'.join(p.release_signal)}: it has no units); run it through the FMUs, or give a release_time")
    if sc.current is not None:
        return (f"{sc.source}: current: the monolithic reference merges the carried payload into the last link, "
                "which is exact only without a current; run it through the FMUs")
    try:
        merged_last_link(sc.model.spec, p.arm, p.body, p.port(sc.model)[1:])
    except ValueError as exc:  # a current in the system file, or the payload's quadratic damping (drag)
        field = "payload.body" if "quadratic" in str(exc) else "system environment"
        return (f"{sc.source}: {field}: the monolithic reference cannot merge the carried payload into the last "
                f"link ({str(exc).split(': ', 1)[-1]}; e.g. drag_coefficient: 0 in its shape); run it through the FMUs")
    return None


def _joined(a, b):
    """Two consecutive segments' results; the row at the switch is the first one's."""
    if a is None:
        return b
    return coarse.SimulationResult(
        t=np.r_[a.t, b.t[1:]], x=np.vstack([a.x, b.x[1:]]), rpy=np.vstack([a.rpy, b.rpy[1:]]),
        w_arm_on_vehicle=np.concatenate([a.w_arm_on_vehicle, b.w_arm_on_vehicle[1:]]),
        tau=np.vstack([a.tau, b.tau[1:]]), w_thr=np.vstack([a.w_thr, b.w_thr[1:]]), info=a.info)


def run_monolithic_payload(sc, step_size: float | None = None, with_impulse: bool = False):
    """(SimulationResult of the system on the record grid, payload states (N, 13) on the
    same grid [p, Q, nu]: the end-effector frame while carried, the free body otherwise).
    ``with_impulse``: also the pick-up's impulse I (v_C - v_p) (6,) (zeros without one).
    The co-simulation's convention at a switch: the row at t1 is still free, at t2 still
    carried."""
    p = sc.payload
    problem = monolithic_problem(sc)
    if problem:
        raise PayloadReferenceError(problem)
    h = sc.step_size if step_size is None else float(step_size)
    dt = min(sc.integration_step, h)
    rec = h * max(1, round(sc.record.interval / h))
    n_rec, n_sub = int(round(rec / h)), int(round(h / dt))
    t1 = sc.start_time if p.carried_at_start else min(p.pickup_time, sc.stop_time)
    t2 = min(p.release_time, sc.stop_time)
    k, pos, rpy = p.port(sc.model)
    merged = up.build_model(merged_last_link(sc.model.spec, p.arm, p.body, (pos, rpy)))
    ctrl = SampledController(sc, step_size=h)
    on_grid = lambda t: abs((t - sc.start_time) / rec - round((t - sc.start_time) / rec)) < 1e-6  # noqa: E731
    seg_rec = rec if all(on_grid(t) for t in (t1, t2)) else h  # a switch between rows: record every step
    res, x, t = None, sc.x0(), sc.start_time
    at = {t: x}  # the whole-system state at each switch
    for model, t_end in ((sc.model, t1), (merged, t2), (sc.model, sc.stop_time)):  # free, carried, free
        if t_end > t + 1e-12:
            seg = coarse.simulate(model, x, t_end, dt, ctrl, control_dt=h, record_dt=seg_rec, t0=t)
            res, x, t = _joined(res, seg), seg.x[-1], t_end
            at[t_end] = x
    if seg_rec != rec:  # back on the record grid
        keep = np.array([on_grid(t) for t in res.t])
        res = dataclasses.replace(res, t=res.t[keep], x=res.x[keep], rpy=res.rpy[keep],
                                  w_arm_on_vehicle=res.w_arm_on_vehicle[keep], tau=res.tau[keep],
                                  w_thr=res.w_thr[keep])

    def free_path(x0, t_from, t_to):  # the free body on the control grid, from x0 at t_from
        fb = PayloadUnit(sc.model.spec, p.body, carried=False, n_substeps=n_sub, x0=x0)
        out = [fb.x.copy()]
        for _ in range(int(round((t_to - t_from) / h))):
            fb.step(h)
            out.append(fb.x.copy())
        return fb, np.array(out)

    impulse, before, after = np.zeros(6), None, None
    if not p.carried_at_start:
        fb, before = free_path(p.free_start(sc.model, sc.x0()), sc.start_time, t1)
        if t1 < sc.stop_time:  # picked up: the end effector's twist at once
            impulse = fb.I @ (end_effector_frame(sc.model, at[t1], p.arm)[SL_NU] - before[-1, SL_NU])
    if t2 < sc.stop_time:  # released: a free body from the end-effector frame at t2
        after = free_path(end_effector_frame(sc.model, at[t2], p.arm), t2, sc.stop_time)[1]
    states = []
    for t, x in zip(res.t, res.x):
        if before is not None and t <= t1 + 1e-9:
            states.append(before[int(round((t - sc.start_time) / h))])
        elif after is not None and t > t2 + 1e-9:
            states.append(after[int(round((t - t2) / h))])
        else:
            states.append(end_effector_frame(sc.model, x, p.arm))
    states = np.array(states)
    return (res, states, impulse) if with_impulse else (res, states)


def payload_record(sc, res, states, impulse=None) -> tuple[list[str], list[str], np.ndarray]:
    """The payload's columns of a monolithic record, named as the co-simulation records
    them: ``payload.p_*`` (m), ``payload.nu_*``, ``payload.carried`` (1 while carried; the
    row at t1 still free, at t2 still carried) and, with a pick-up, ``payload.impulse_*``
    (zero before t1)."""
    p = sc.payload
    t = np.asarray(res.t)
    t1 = -np.inf if p.carried_at_start else p.pickup_time
    carried = ((t > t1 + 1e-9) & (t <= p.release_time + 1e-9)).astype(float)
    names = [f"payload.p_{i}" for i in (1, 2, 3)] + [f"payload.nu_{i}" for i in range(1, 7)] + ["payload.carried"]
    units = ["m"] * 3 + ["rad/s"] * 3 + ["m/s"] * 3 + ["1"]
    cols = [states[:, 0:3], states[:, 7:13], carried[:, None]]
    if not p.carried_at_start:
        names += [f"payload.impulse_{i}" for i in range(1, 7)]
        units += ["N.m.s"] * 3 + ["N.s"] * 3
        J = np.zeros(6) if impulse is None else np.asarray(impulse)
        cols.append(np.where((t > t1 + 1e-9)[:, None], J[None, :], 0.0))
    return names, units, np.hstack(cols)
