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
from uvmms_physics.impulse import capture, joint_names, port_pose, release_state
from uvmms_physics.payload import (MergeRefused, PayloadSpec, PayloadUnit, merged_last_link, merged_vehicle,
                                   missed_pickup_message)

from uvmms_environment.payload_contact import PayloadContact

from .payload_flow import PayloadFlow
from .scenario import SampledController


class PayloadReferenceError(ValueError):
    """A payload the monolithic reference cannot represent (one line: file, field, why)."""


def monolithic_problem(sc) -> str | None:
    """Why the monolithic reference cannot run scenario ``sc``'s payload (one line naming
    the field that causes it), or None."""
    p = sc.payload
    if p is None:
        return None
    if p.release_signal is not None:
        return (f"{sc.source}: payload.release_signal: the monolithic reference cannot release on a unit's output "
                f"({'.'.join(p.release_signal)}: it has no units); run it through the FMUs, or give a release_time")
    if sc.current is not None:
        return (f"{sc.source}: current: the monolithic reference merges the carried payload into the last link, "
                "which is exact only without a current; run it through the FMUs")
    if _held_by_vehicle(sc) and getattr(sc, "flow", None) is not None:
        return (f"{sc.source}: payload.fixture: the monolithic reference does not sample the flow field at a payload "
                "held in the vehicle's fixture; run it through the FMUs")
    # every body merges exactly without a current (each part's quadratic damping about its
    # own frame, ``merged_body``); the system's own current is what is refused
    merge = [lambda: merged_last_link(sc.model.spec, p.arm, p.body, p.port(sc.model)[1:])]
    if _held_by_vehicle(sc):
        merge.append(lambda: merged_vehicle(sc.model.spec, p.body, p.fixture_frame(sc.model, sc.x0())))
    for f in merge:
        try:
            f()
        except MergeRefused as exc:
            return (f"{sc.system_path}: environment.fluid_velocity / fluid_acceleration: the monolithic reference "
                    f"cannot merge the payload into the body that holds it ({exc.why}); run it through the FMUs")
    return None


def _held_by_vehicle(sc) -> bool:
    p = sc.payload
    return p is not None and p.fixture == "vehicle" and not p.carried_at_start


def _before_model(sc):
    """The model before the pick-up: the payload merged into the vehicle if it is held in
    the vehicle's fixture (it loads the vehicle), else the bare system."""
    if not _held_by_vehicle(sc):
        return sc.model
    return up.build_model(merged_vehicle(sc.model.spec, sc.payload.body, sc.payload.fixture_frame(sc.model, sc.x0())))


def _joined(a, b):
    """Two consecutive segments' results; the row at the switch is the first one's."""
    if a is None:
        return b
    return coarse.SimulationResult(
        t=np.r_[a.t, b.t[1:]], x=np.vstack([a.x, b.x[1:]]), rpy=np.vstack([a.rpy, b.rpy[1:]]),
        w_arm_on_vehicle=np.concatenate([a.w_arm_on_vehicle, b.w_arm_on_vehicle[1:]]),
        tau=np.vstack([a.tau, b.tau[1:]]), w_thr=np.vstack([a.w_thr, b.w_thr[1:]]), info=a.info)


class _Snapshot:
    """The sampled controller, its state kept just before its sample at t_event: a
    segment ending at an impact samples the state before it there (its record's last
    row); ``rewind`` takes that sample back so that the next segment samples the state
    after the impact (in co-simulation the controllers sample after the event's sweep)."""

    def __init__(self, ctrl, t_events):
        self.ctrl, self.t_events, self.state = ctrl, tuple(t_events), {}

    def __call__(self, t, x):
        for te in self.t_events:
            if abs(t - te) < 1e-9 * max(1.0, abs(t)) and te not in self.state:
                self.state[te] = (self.ctrl.get_state(), len(self.ctrl.log))
        return self.ctrl(t, x)

    def rewind(self, t_event: float) -> None:
        te = next((te for te in self.state if abs(te - t_event) < 1e-9 * max(1.0, abs(te))), None)
        if te is not None:
            s, n = self.state[te]
            self.ctrl.set_state(s)
            del self.ctrl.log[n:]


def _free_path(sc, x0, t_from, t_to, h, n_sub, pf=None):
    """(unit, (N, 13) states on the control grid) of the free (or held) payload from x0;
    ``pf`` (``PayloadFlow``): the flow field at its CoB, step by step."""
    p = sc.payload
    fb = PayloadUnit(sc.model.spec, p.body, carried=False, n_substeps=n_sub, x0=x0,
                     fixed=p.fixture == "world" and t_from <= sc.start_time, contact=PayloadContact.for_scenario(sc))
    out = [fb.x.copy()]
    for k in range(int(round((t_to - t_from) / h))):
        if pf is not None:
            pf.free_step(fb, t_from + k * h)
        fb.step(h)
        out.append(fb.x.copy())
    return fb, np.array(out)


def _pickup_time(sc, h, dt, n_sub, x_free0, t_end, pf=None):
    """(capture time on the control grid or None, (distance, angle, t) at it or the closest
    one): the bare system and the free payload from the start to the last candidate
    time (t1; with ``pickup_after``: up to t_end), every control step."""
    p = sc.payload
    t1 = p.pickup_time
    t_last = t1 if not p.pickup_after else t_end
    if not t1 < t_end + 1e-12:
        return None, None
    seg = coarse.simulate(_before_model(sc), sc.x0(), t_last, dt, SampledController(sc, step_size=h), control_dt=h,
                          record_dt=h, t0=sc.start_time, flow=None if pf is None else pf.at)
    if _held_by_vehicle(sc):
        frame = p.fixture_frame(sc.model, sc.x0())
        free = [PayloadSpec.held_state(x, frame) for x in seg.x]
    else:
        _, free = _free_path(sc, x_free0, sc.start_time, t_last, h, n_sub, pf)
    closest = None
    for i, (t, x) in enumerate(zip(seg.t, seg.x)):
        if t < t1 - 1e-9 * h or t > t_end - 1e-9 * h:
            continue
        d, a = p.grasp_offset(sc.model, x, free[i])
        if closest is None or d < closest[0]:
            closest = (d, a, float(t))
        if p.within(d, a):
            return float(t), (d, a, float(t))
    return None, closest


def run_monolithic_payload(sc, step_size: float | None = None, with_impulse: bool = False,
                           with_events: bool = False):
    """(SimulationResult of the system on the record grid, payload states (N, 13) on the
    same grid [p, Q, nu]: the port frame while carried, the free body otherwise).
    ``with_impulse``: also the pick-up's impulse P (6,) on the system at the port (zeros
    without one); ``with_events``: also the events' log (as the co-simulation's
    ``info["events"]``). The pick-up is an inelastic impact (``uvmms_physics.impulse``)
    at the communication point where it happens (t1 if the jaw is within the grasp
    tolerance then; with ``pickup_after`` the first point from t1 on where it is); the
    release at t2 keeps every velocity. The co-simulation's convention at a switch: the
    row at the pick-up is still free (its left limit), at t2 still carried."""
    p = sc.payload
    problem = monolithic_problem(sc)
    if problem:
        raise PayloadReferenceError(problem)
    h = sc.step_size if step_size is None else float(step_size)
    dt = min(sc.integration_step, h)
    rec = h * max(1, round(sc.record.interval / h))
    n_rec, n_sub = int(round(rec / h)), int(round(h / dt))
    t2 = min(p.release_time, sc.stop_time)
    port = p.port(sc.model)[1:]
    merged = up.build_model(merged_last_link(sc.model.spec, p.arm, p.body, port))
    I_p = PayloadUnit(sc.model.spec, p.body).I
    pf = PayloadFlow(sc, h) if getattr(sc, "flow", None) is not None else None  # the field at the payload too
    events, impulse = [], np.zeros(6)
    x_free0 = None
    if p.carried_at_start:
        t1 = sc.start_time
    else:
        x_free0 = p.free_start(sc.model, sc.x0())
        t1, seen = _pickup_time(sc, h, dt, n_sub, x_free0, min(t2, sc.stop_time), pf)
        if t1 is None:
            if seen is not None:
                events.append({"event": "missed pick-up", "time": seen[2], "distance": seen[0], "angle": seen[1]})
                if p.strict:
                    raise PayloadReferenceError(f"{sc.source}: " + missed_pickup_message(p, seen[2], *seen[:2]))
            t1 = t2 = sc.stop_time  # never carried
    ctrl = SampledController(sc, step_size=h)
    i_ff = next((i for i, a in enumerate(sc.arms) if a.index == p.arm), None)
    ff = ctrl.feedforwards[i_ff] if p.feedforward and i_ff is not None else None
    if ff is not None:  # the carrying arm's feed-forward holds the payload while carried
        ff.carrying, ff._data_c = merged, up.create_data(merged)
        ff.carried = p.carried_at_start
    snap = _Snapshot(ctrl, (t1, t2))
    on_grid = lambda t: abs((t - sc.start_time) / rec - round((t - sc.start_time) / rec)) < 1e-6  # noqa: E731
    seg_rec = rec if all(on_grid(t) for t in (t1, t2)) else h  # a switch between rows: record every step
    res, x, t = None, sc.x0(), sc.start_time
    at = {t: x}  # the whole-system state at each switch (the right limit)
    before = None
    held = _held_by_vehicle(sc)
    frame = p.fixture_frame(sc.model, sc.x0()) if held else None
    for model, t_end in ((_before_model(sc), t1), (merged, t2), (sc.model, sc.stop_time)):  # free, carried, free
        if t_end > t + 1e-12:
            if model is merged and not p.carried_at_start:  # the capture: an impact at t
                if held:  # out of the vehicle's fixture with its velocity (no impulse), then captured
                    before = np.array([p.held_state(x, frame)])
                else:
                    fb, before = _free_path(sc, x_free0, sc.start_time, t, h, n_sub, pf)
                c = capture(sc.model, x, p.arm, port, I_p, before[-1])
                d, a = p.grasp_offset(sc.model, x, before[-1])
                nq = sc.model.nq
                events.append({"event": "pick-up", "time": t, "distance": d, "angle": a,
                               "impulse": (-c.impulse).tolist(),  # the payload's momentum change, at C
                               "energy_before": c.energy_before,
                               "energy_lost": c.energy_lost, "vehicle_jump": c.du[:6].tolist(),
                               "joint_jump": c.du[6:6 + nq].tolist(), "joints": joint_names(sc.model)})
                impulse = -c.impulse
                x = c.x
                snap.rewind(t)  # the controllers sample the state after the impact at t, as the units' do
                if ff is not None:
                    ff.carried = True
            elif model is sc.model and t > t1 + 1e-12 and t_end > t:  # the release at t2
                events.append({"event": "release", "time": t, "energy_lost": 0.0, "impulse": [0.0] * 6})
                if ff is not None:  # the controllers sample again after the release (feed-forward without it)
                    ff.carried = False
                    snap.rewind(t)
            fl = {}
            if pf is not None:  # the field at every body; carried: the payload's part at its own CoB
                fl = {"flow": pf.at}
                if model is merged:
                    fl["flow_points"] = pf.flow_points
            run = pf.carried_controller(merged, snap) if pf is not None and model is merged else snap
            seg = coarse.simulate(model, x, t_end, dt, run, control_dt=h, record_dt=seg_rec, t0=t, **fl)
            res, x, t = _joined(res, seg), seg.x[-1], t_end
            at[t_end] = x
    if seg_rec != rec:  # back on the record grid
        keep = np.array([on_grid(t) for t in res.t])
        res = dataclasses.replace(res, t=res.t[keep], x=res.x[keep], rpy=res.rpy[keep],
                                  w_arm_on_vehicle=res.w_arm_on_vehicle[keep], tau=res.tau[keep],
                                  w_thr=res.w_thr[keep])
    if x_free0 is not None and before is None and not held:  # never picked up: free (or held) throughout
        before = _free_path(sc, x_free0, sc.start_time, sc.stop_time, h, n_sub, pf)[1]
    after = None
    if t2 < sc.stop_time:  # released: a free body from the port frame at t2
        after = _free_path(sc, release_state(sc.model, at[t2], p.arm, port), t2, sc.stop_time, h, n_sub, pf)[1]
    states = []
    for t, x in zip(res.t, res.x):
        if held and t <= t1 + 1e-9:  # in the vehicle's fixture (the row at t1: its left limit)
            states.append(p.held_state(x, frame))
        elif before is not None and t <= t1 + 1e-9:
            states.append(before[int(round((t - sc.start_time) / h))])
        elif after is not None and t > t2 + 1e-9:
            states.append(after[int(round((t - t2) / h))])
        else:
            pC, RC, vC = port_pose(sc.model, x, p.arm, port)
            states.append(np.r_[pC, up.spatial.rot_to_quat(RC), vC])
    states = np.array(states)
    pc = PayloadContact.for_scenario(sc) if not p.carried_at_start else None
    if pc is not None:  # the seabed's force on the free payload, as its unit records it: at each row's state
        rows = np.zeros((len(res.t), 4))  # [F (3) N world, the normal forces' sum N]; 0 while carried or held
        for i, (t, xp) in enumerate(zip(res.t, states)):
            if (t <= t1 + 1e-9 and not held and p.fixture != "world") or t > t2 + 1e-9:
                pc(xp)
                rows[i] = np.r_[pc.force, pc.normal]
        res.info["payload_contact"] = rows
    if pf is not None:  # the fluid unit's outputs, as the co-simulation records them (the payload's row last)
        res.info["flow"] = pf.record(res, states)
    out = (res, states) + ((impulse,) if with_impulse else ()) + ((events,) if with_events else ())
    return out


def payload_record(sc, res, states, impulse=None, events=None) -> tuple[list[str], list[str], np.ndarray]:
    """The payload's columns of a monolithic record, named as the co-simulation records
    them: ``payload.p_*`` (m), ``payload.nu_*``, ``payload.carried`` (1 while carried; the
    row at t1 still free, at t2 still carried) and, with a pick-up, ``payload.impulse_*``
    (zero before t1)."""
    p = sc.payload
    t = np.asarray(res.t)
    t1 = -np.inf if p.carried_at_start else p.pickup_time
    if events is not None and not p.carried_at_start:  # when it happened (never: inf)
        t1 = next((e["time"] for e in events if e["event"] == "pick-up"), np.inf)
    carried = ((t > t1 + 1e-9) & (t <= p.release_time + 1e-9)).astype(float)
    names = [f"payload.p_{i}" for i in (1, 2, 3)] + [f"payload.nu_{i}" for i in range(1, 7)] + ["payload.carried"]
    units = ["m"] * 3 + ["rad/s"] * 3 + ["m/s"] * 3 + ["1"]
    cols = [states[:, 0:3], states[:, 7:13], carried[:, None]]
    if not p.carried_at_start:
        names += [f"payload.impulse_{i}" for i in range(1, 7)]
        units += ["N.m.s"] * 3 + ["N.s"] * 3
        J = np.zeros(6) if impulse is None else np.asarray(impulse)
        cols.append(np.where((t > t1 + 1e-9)[:, None], J[None, :], 0.0))
    if "payload_contact" in res.info:  # the seabed's force on the free payload (payload_contact)
        names += [f"payload.F_c_{i}" for i in (1, 2, 3)] + ["payload.fn_c"]
        units += ["N"] * 4
        cols.append(res.info["payload_contact"])
    return names, units, np.hstack(cols)
