"""``run_monolithic``: a scenario through the coarse (monolithic) simulator with the
``SampledController``, and its records in ``info``."""
from __future__ import annotations

import time as _time

import numpy as np

from uvmms_physics import coarse

from . import signal_names as sn
from .arm_modes import TASK_AXES
from .sampled_controller import SampledController
from .scenario_spec import VEHICLE_DOFS, Scenario, _is_multiple


def run_monolithic(scenario: Scenario, step_size: float | None = None, integration_step: float | None = None,
                   *, method: str = "rk4", record_interval: float | None = None,
                   on_rows=None, chunk_rows: int = 1000, flow=None) -> coarse.SimulationResult:
    """Simulate the scenario with the coarse (monolithic) simulator and the SampledController.

    step_size / integration_step / record_interval override the file's (they must still fit
    the grid rules). ``flow(t, p) -> (v_f, a_f)``: a flow field evaluated at every body's
    CoB once per control step (``uvmms_physics.flow``, ``coarse.simulate``), in place of
    the scenario's uniform current. Returns ``coarse.SimulationResult``; ``info`` adds:
      references: {name: (N,)} values at the record times ("vehicle.x" ... "vehicle.yaw",
          "<arm>.q<j>" joint references (from IK for task arms), "<arm>.ee_x|y|z" task refs,
          and "<arm>.ee_roll|pitch|yaw" with an orientation)
      reference_rates: the same names, analytic rates
      thrust: (N, n_thr) thruster forces, peak_thrust (N) max |u| over the run
      thrust_demand, thrust_command: (N, n_thr) the vehicle PD's demand (N) and the
          normalised commands, with a thruster model (else None)
      alloc_residual: (N, 6) T u - w_demanded, rows Fx Fy Fz Mx My Mz (N, N m), or None
          without a vehicle controller
      ik_residual_max: m, largest IK miss (task arms)
      task_space: {arm: {p_ref (N,3) m, error (N,3) m = p_ref - p(q), residual (N,) m (the
          IK's miss), and with an orientation rpy_ref (N,3), error_rotation (N,3) rad
          (rotation vector of R_ref R^T), residual_rotation (N,) rad; else None}}, A_k axes
      control_samples: {"t", "thrust" (K, n_thr), "tau" (K, nq)} at every control sample
      signals: {name: array} the record.signals groups
      runtime_s, step_size, integration_step, scenario

    The controller's log is turned into these arrays a chunk of ``chunk_rows`` rows at a
    time and then forgotten (a run keeps its arrays, not a record per control sample).

    ``on_rows(chunk)``: streaming (memory does not grow with the run's length): the rows
    are handed over as they come, in chunks of about ``chunk_rows`` rows (coarse.simulate),
    each a SimulationResult whose ``info`` has the keys above for its rows and control
    samples (``control_samples`` those from its first row to the next chunk's); neither
    the rows nor the controller's log are kept. The returned result then has no rows; its
    ``info`` has runtime_s, step_size, integration_step, scenario, peak_thrust and
    ik_residual_max over the whole run.
    """
    sc = scenario
    h = sc.step_size if step_size is None else float(step_size)
    dt = (sc.integration_step if step_size is None else min(sc.integration_step, h)) \
        if integration_step is None else float(integration_step)
    rec = sc.record.interval if record_interval is None else float(record_interval)
    if record_interval is None and not _is_multiple(rec, h):
        rec = h
    probs = sc.timing_problems(h, dt, rec)
    if h <= 0 or dt <= 0:
        probs.insert(0, ("step_size", f"need positive steps, got step_size={h}, integration_step={dt}"))
    if probs:
        raise ValueError("; ".join(f"{f}: {m}" for f, m in probs))
    ctrl = SampledController(sc, step_size=h)
    if flow is None and getattr(sc, "flow", None) is not None:  # the scenario's flow field (docs/environment.md)
        from uvmms_environment.flow import BodyFlowSampler
        flow = BodyFlowSampler(sc.flow, sc.start_time, h)
    from uvmms_sensors.feedback import navigation_info, wrap
    outer = wrap(sc, ctrl, h, flow=flow)  # with sensors: they and the estimator around the controller (docs/sensors.md)
    every = int(round(rec / h))
    run_info = {"peak_thrust": 0.0, "ik_residual_max": 0.0}
    chunks: list[coarse.SimulationResult] = []  # (whole run: its chunks, joined at the end)

    def sink(chunk):  # the chunk's rows with its control samples; the log is then forgotten
        log, ctrl.log = ctrl.log, []
        if log:
            run_info["t_last"] = log[-1]["t"]
        _fill_info(sc, chunk, log, every)
        chunk.info["navigation"] = navigation_info(outer, every, len(chunk.t))  # (None without sensors)
        if hasattr(flow, "take"):  # the field at the bodies at the record times
            chunk.info["flow"] = flow.take(chunk.t)
        run_info["peak_thrust"] = max(run_info["peak_thrust"], chunk.info["peak_thrust"])
        run_info["ik_residual_max"] = max(run_info["ik_residual_max"], chunk.info["ik_residual_max"])
        (chunks.append if on_rows is None else on_rows)(chunk)

    wall = _time.perf_counter()
    try:
        res = coarse.simulate(sc.model, sc.x0(), sc.stop_time, dt, outer, control_dt=h, record_dt=rec,
                              t0=sc.start_time, on_rows=sink, chunk_rows=chunk_rows, flow=flow)
    except KeyboardInterrupt as exc:
        if on_rows is None:  # the complete rows so far, as coarse.simulate keeps them
            exc.partial = _rows_of(chunks, exc.partial)
        raise
    except (FloatingPointError, np.linalg.LinAlgError) as exc:
        if on_rows is None and isinstance(exc, FloatingPointError):
            exc.partial = _rows_of(chunks, exc.partial)
        t_fail = ctrl.log[-1]["t"] if ctrl.log else run_info.get("t_last", sc.start_time)
        raise FloatingPointError(
            f"{sc.source}: the monolithic run diverged near t = {t_fail:.6g} s (step_size {h:g} s, integration_step "
            f"{dt:g} s): {str(exc).rstrip('.')}. Either a loop is unstable as configured (e.g. the literal Table 5 "
            "q1 PID) or step_size is too large for the gains (the Table 4 attitude PD needs <= ~5 ms); see "
            "docs/scenario-file.md, 'Choosing step_size'.") from exc
    runtime = _time.perf_counter() - wall
    run_info.pop("t_last", None)
    if on_rows is None:
        res = _joined(chunks, res)
    res.info.update(run_info)
    res.info.update(runtime_s=runtime, step_size=h, integration_step=dt, scenario=sc.name)
    return res


def _fill_info(sc: Scenario, res: coarse.SimulationResult, all_log: list[dict], every: int) -> None:
    """run_monolithic's ``info`` entries of the rows of res, whose first row is the control
    sample all_log[0] (all_log: every control sample from there on, one record per
    ``every``)."""
    log = all_log[::every][:len(res.t)]
    m = sc.model
    refs, rates = {}, {}
    eta = np.array([r["eta_ref"] for r in log]).reshape(len(log), 6)
    deta = np.array([r["eta_ref_rate"] for r in log]).reshape(len(log), 6)
    for i, d in enumerate(VEHICLE_DOFS):
        refs[sn.info_vehicle(d)], rates[sn.info_vehicle(d)] = eta[:, i], deta[:, i]
    qr = np.array([r["q_ref"] for r in log]).reshape(len(log), m.nq)
    qdr = np.array([r["qd_ref"] for r in log]).reshape(len(log), m.nq)
    ik_res = 0.0
    task_space = {}
    for a in sc.arms:
        if not a.control.controlled:
            continue
        sl = m.arm_slice(a.index)
        for j in range(sl.stop - sl.start):
            key = sn.info_joint(a.name, j + 1)
            refs[key], rates[key] = qr[:, sl.start + j], qdr[:, sl.start + j]
        if a.control.task_space:
            smp = [r["task"][a.name][0] for r in log]
            ik_res = max(ik_res, max((r["task"][a.name][0].residual for r in all_log), default=0.0))
            pr = np.array([x.p_ref for x in smp])
            pdr = np.array([x.p_rate for x in smp])
            ts = {"p_ref": pr, "error": np.array([r["task"][a.name][1] for r in log]),
                  "residual": np.array([x.residual for x in smp]), "rpy_ref": None, "error_rotation": None,
                  "residual_rotation": None}
            if a.has_orientation:
                ts.update(rpy_ref=np.array([x.rpy_ref for x in smp]),
                          error_rotation=np.array([r["task"][a.name][2] for r in log]),
                          residual_rotation=np.array([x.residual_rotation for x in smp]))
                pr = np.column_stack([pr, ts["rpy_ref"]])
                pdr = np.column_stack([pdr, np.array([x.rpy_rate for x in smp])])
            task_space[a.name] = ts
            for i, ax in enumerate(TASK_AXES[:pr.shape[1]]):
                refs[sn.info_task(a.name, ax)], rates[sn.info_task(a.name, ax)] = pr[:, i], pdr[:, i]
    thrust = np.array([r["thrust"] for r in log])
    current = None
    if sc.current is not None:
        current = {"v_f": np.array([r["v_f"] for r in log]), "a_f": np.array([r["a_f"] for r in log])}
    all_thrust = np.array([r["thrust"] for r in all_log])
    samples = {"t": np.array([r["t"] for r in all_log]), "thrust": all_thrust,
               "tau": np.array([r["tau"] for r in all_log])}  # every control sample, for the summary's peaks
    nq = m.nq
    groups = {"vehicle.position": res.x[:, 0:3], "vehicle.rpy": res.rpy, "vehicle.twist": res.x[:, 7:13],
              "arms.q": res.x[:, 13:13 + nq], "arms.qd": res.x[:, 13 + nq:], "arms.tau": res.tau, "thrust": thrust,
              "thrust_wrench": res.w_thr, "reactions": res.w_arm_on_vehicle, "references": refs,
              "current": current}
    alloc_res = np.array([r["alloc_residual"] for r in log]) if sc.vehicle_controller.enabled else None
    thr_log = {k: np.array([r[k] for r in log]) if sc.thrusters is not None else None
               for k in ("thrust_demand", "thrust_command")}
    res.info.update(references=refs, reference_rates=rates, thrust=thrust, alloc_residual=alloc_res,
                    peak_thrust=float(np.abs(all_thrust).max()) if all_thrust.size else 0.0,
                    ik_residual_max=ik_res, current=current, task_space=task_space, control_samples=samples,
                    **thr_log,
                    signals={s: groups[s] for s in sc.record.signals if groups[s] is not None})
    if getattr(sc, "tether", None) is not None or getattr(sc, "seabed", None) is not None:
        from .environment_step import environment_info
        res.info["environment"] = environment_info(log)  # tether tension and shape, contact forces


def _rows_of(chunks: list[coarse.SimulationResult], tail: coarse.SimulationResult) -> coarse.SimulationResult:
    """The rows of the chunks (and of tail) as one SimulationResult with coarse.simulate's
    own info (a partial run's, as coarse.simulate gives it)."""
    parts = [c for c in chunks if len(c.t)] + ([tail] if tail is not None and len(tail.t) else [])
    if not parts:
        return tail
    info = {k: parts[0].info[k] for k in ("method", "dt", "control_dt") if k in parts[0].info}
    return coarse.SimulationResult(*(np.concatenate([getattr(c, f) for c in parts]) for f in
                                     ("t", "x", "rpy", "w_arm_on_vehicle", "tau", "w_thr")), info=info)


def _join_info(values: list):
    """The chunks' info values of one key joined: arrays end to end, dicts key by key, None
    stays None, numbers (the running maxima, set again afterwards) from the first."""
    v = values[0]
    if isinstance(v, np.ndarray):
        return np.concatenate(values)
    if isinstance(v, dict):
        return {k: _join_info([x[k] for x in values]) for k in v}
    return v


def _joined(chunks: list[coarse.SimulationResult], left: coarse.SimulationResult) -> coarse.SimulationResult:
    """The whole run from its chunks: the rows and every info array end to end (the same
    numbers as a run whose controller log is kept whole and turned into arrays once)."""
    if not chunks:
        return left
    res = _rows_of(chunks, None)
    info = _join_info([c.info for c in chunks])
    res.info.update({k: v for k, v in info.items() if k not in res.info})
    groups = info["signals"]  # (views of the joined arrays, as _fill_info makes them)
    nq = (res.x.shape[1] - 13) // 2  # x = [p, Q, nu, q, qd]
    views = {"vehicle.position": res.x[:, 0:3], "vehicle.rpy": res.rpy, "vehicle.twist": res.x[:, 7:13],
             "arms.q": res.x[:, 13:13 + nq], "arms.qd": res.x[:, 13 + nq:], "arms.tau": res.tau,
             "thrust": res.info["thrust"], "thrust_wrench": res.w_thr, "reactions": res.w_arm_on_vehicle,
             "references": res.info["references"], "current": res.info["current"]}
    res.info["signals"] = {k: views[k] for k in groups}
    return res
