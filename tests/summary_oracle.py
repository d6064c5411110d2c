"""The run summary as it was computed before it streamed (uvmms/summary.py and
uvmms/task_summary.py at a0cd479): whole-array statistics over a record held in memory.
Kept only here, as the oracle that tests/test_summary_stream.py compares the streaming
summary with; the helpers it shares with the streaming one (Record, wrap, the windows)
are imported, since they are not what changed."""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from uvmms.summary import (ANGLE_DOFS, VEHICLE_DOFS, Record, SATURATION_TOL, ALLOC_RESIDUAL_TOL, _controlled_dofs,
                           _is_angle_unit, arm_motion_windows, vehicle_motion_start, wrap)
from uvmms_control.allocation import ALLOC_ROWS
from uvmms_control.signal_names import task_signals


def _stats(err: np.ndarray, angle: bool) -> dict:
    e = np.abs(err)
    out = {"rms": float(np.sqrt(np.mean(err ** 2))), "max": float(e.max())}
    if angle:
        out["rms_deg"] = math.degrees(out["rms"])
        out["max_deg"] = math.degrees(out["max"])
    return out


def summarize_full(columns, units, data, scenario, extra: dict | None = None,
                   tracking_window: tuple[float, float] | None = None, control_peaks: dict | None = None,
                   warnings: list[str] | None = None) -> dict:
    """Metrics of one scenario record (see the module docstring for the keys).

    ``tracking_window=(a, b)`` restricts the tracking statistics (vehicle and joints) to
    a <= t <= b, e.g. to leave out the start-up transient; default: the whole record.
    ``control_peaks``: {signal: {"peak", "time", "samples", ...}} over every control
    sample (orchestrator.peaks); the thrust and joint torque peaks are taken from it.
    """
    rec = Record(columns, units, data)
    t0, t1 = rec.t0, rec.t1
    tw = (t0, t1) if tracking_window is None else (max(t0, float(tracking_window[0])), min(t1, float(tracking_window[1])))
    sel = rec.mask(*tw)
    ctrl = _controlled_dofs(scenario)
    s: dict[str, Any] = {
        "scenario": scenario.name,
        "time": {"start": t0, "stop": t1, "samples": int(len(rec.t)),
                 "scenario_stop": float(scenario.stop_time)},
        "tracking_window": [float(tw[0]), float(tw[1])],
        "controlled_dofs": list(ctrl),
        "vehicle_tracking": {},
        "joint_tracking": {},
        "induced_motion": [],
        "passive_excursion": None,
        "reactions": {},
        "thrust": None,
        "joint_torque": {},
        "allocation": None,
        "thrusters": thruster_summary(rec, scenario),
        "depth_hold": None,
        "task_space": _task_space_summary(rec, scenario, sel),
        "extra": dict(extra or {}),
        "warnings": list(warnings or []),
    }

    # -- vehicle tracking (controlled DOF) ---------------------------------------------
    if sel.any():
        for d in (d for d in ctrl if rec.has_vehicle(d)):
            ang = d in ANGLE_DOFS
            err = rec.vehicle_reference(d, scenario) - rec.vehicle(d)
            if ang:
                err = wrap(err)
            s["vehicle_tracking"][d] = {"unit": "rad" if ang else "m", **_stats(err[sel], ang)}

    # -- joint tracking (controlled joints) --------------------------------------------
    for a in scenario.arms:
        if not a.control.controlled:
            continue
        l = 0
        while rec.has(f"{a.name}.q_{l + 1}"):
            ref = rec.joint_reference(a, l)
            if ref is not None and sel.any():
                name = f"{a.name}.q_{l + 1}"
                unit = rec.unit(name)
                s["joint_tracking"][f"{a.name}.q{l + 1}"] = {"unit": unit, "mode": a.mode,
                                                            **_stats((ref - rec[name])[sel], _is_angle_unit(unit))}
            l += 1

    # -- motion induced on the DOF the vehicle does not control ------------------------
    free = [d for d in VEHICLE_DOFS if d not in ctrl and rec.has_vehicle(d)]
    windows = arm_motion_windows(scenario, t0, t1)
    if free and windows:
        rows = []
        if windows[0]["start"] > t0:
            rows.append({"start": t0, "end": windows[0]["start"], "moving": [], "label": "before arms move"})
        rows += windows
        for w in rows:
            m = rec.mask(w["start"], w["end"])
            if not m.any():
                continue
            entry = {"start": float(w["start"]), "end": float(min(w["end"], t1)), "label": w["label"],
                     "moving": [f"{arm}.{j}" for arm, j in w["moving"]], "dofs": {}}
            for d in free:
                v = rec.vehicle(d)[m]
                ang = d in ANGLE_DOFS
                dv = wrap(v - v[0]) if ang else v - v[0]
                vv = wrap(v) if ang else v
                row = {"unit": "rad" if ang else "m", "peak": float(np.abs(vv).max()),
                       "change": float(np.abs(dv).max()), "range": float(np.ptp(vv))}
                if ang:
                    row.update(peak_deg=math.degrees(row["peak"]), change_deg=math.degrees(row["change"]),
                               range_deg=math.degrees(row["range"]))
                entry["dofs"][d] = row
            s["induced_motion"].append(entry)

    # -- passive joints while the vehicle moves ----------------------------------------
    passive = [a for a in scenario.arms if not a.control.controlled]
    if passive:
        tm = vehicle_motion_start(scenario, t0, t1)
        before = rec.t <= tm + 1e-12 if tm is not None else np.ones(len(rec.t), bool)
        after = rec.t >= tm - 1e-12 if tm is not None else np.zeros(len(rec.t), bool)
        joints = {}
        for a in passive:
            l = 0
            while rec.has(f"{a.name}.q_{l + 1}"):
                name = f"{a.name}.q_{l + 1}"
                q = rec[name]
                dq = np.abs(q - q[0])
                unit = rec.unit(name)
                row = {"unit": unit, "before": float(dq[before].max()) if before.any() else None,
                       "after": float(dq[after].max()) if after.any() else None}
                if _is_angle_unit(unit):
                    row.update({f"{k}_deg": (None if row[k] is None else math.degrees(row[k]))
                                for k in ("before", "after")})
                joints[f"{a.name}.q{l + 1}"] = row
                l += 1
        s["passive_excursion"] = {"t_vehicle_moves": tm, "joints": joints}

    # -- reaction wrenches --------------------------------------------------------------
    for a in scenario.arms:
        if not all(rec.has(f"{a.name}.w_{i}") for i in range(1, 7)):
            continue
        n = np.linalg.norm(np.column_stack([rec[f"{a.name}.w_{i}"] for i in (1, 2, 3)]), axis=1)
        f = np.linalg.norm(np.column_stack([rec[f"{a.name}.w_{i}"] for i in (4, 5, 6)]), axis=1)
        i_f, i_n = int(np.argmax(f)), int(np.argmax(n))
        s["reactions"][a.name] = {"force_peak": float(f[i_f]), "force_peak_time": float(rec.t[i_f]),
                                  "force_min": float(f.min()),
                                  "moment_peak": float(n[i_n]), "moment_peak_time": float(rec.t[i_n]),
                                  "moment_min": float(n.min()),
                                  "force_unit": rec.unit(f"{a.name}.w_4"), "moment_unit": rec.unit(f"{a.name}.w_1")}

    # -- thrusters and joint torques ------------------------------------------------------
    s["thrust"], s["joint_torque"] = output_peaks(rec, scenario, control_peaks)

    # -- allocation residual (bounded allocation) ---------------------------------------
    res_cols = [f"vehicle_controller.alloc_residual_{r}" for r in ALLOC_ROWS]
    if all(rec.has(c) for c in res_cols) and len(rec.t):
        r = np.column_stack([rec[c] for c in res_cols])
        f, n = np.linalg.norm(r[:, :3], axis=1), np.linalg.norm(r[:, 3:], axis=1)
        off = (f > ALLOC_RESIDUAL_TOL) | (n > ALLOC_RESIDUAL_TOL)
        i_f, i_n = int(np.argmax(f)), int(np.argmax(n))
        s["allocation"] = {"unreachable_share": float(np.mean(off)), "force_peak": float(f[i_f]),
                           "force_peak_time": float(rec.t[i_f]), "moment_peak": float(n[i_n]),
                           "moment_peak_time": float(rec.t[i_n]), "threshold": ALLOC_RESIDUAL_TOL}

    # -- depth hold -----------------------------------------------------------------------
    if "z" in ctrl and rec.has_vehicle("z"):
        ez = rec.vehicle("z") - rec.vehicle_reference("z", scenario)
        i = int(np.argmax(np.abs(ez)))
        s["depth_hold"] = {"max_error": float(abs(ez[i])), "time": float(rec.t[i]),
                           "rms": float(np.sqrt(np.mean(ez ** 2))), "unit": "m"}
    return s


def thruster_summary(rec: "Record", scenario) -> list[dict] | None:
    """Per thruster: peak |force| (N) and when, and the share of samples in which its
    demand was saturated (at or beyond a thrust limit of the vehicle controller, which
    with a thruster model are the thrusters' limits). None without recorded forces."""
    vc = scenario.vehicle_controller
    rows = []
    j = 1
    while rec.has(f"vehicle.u_{j}") and len(rec.t):
        f = rec[f"vehicle.u_{j}"]
        dem = rec[f"vehicle_controller.u_{j}"] if rec.has(f"vehicle_controller.u_{j}") else f
        lo, hi = float(vc.thrust_min[j - 1]), float(vc.thrust_max[j - 1])
        sat = (dem >= hi - SATURATION_TOL * max(1.0, abs(hi))) | (dem <= lo + SATURATION_TOL * max(1.0, abs(lo)))
        i = int(np.argmax(np.abs(f)))
        rows.append({"thruster": j, "peak": float(abs(f[i])), "peak_time": float(rec.t[i]),
                     "saturation_share": float(np.mean(sat)), "min_limit": lo, "max_limit": hi,
                     "unit": rec.unit(f"vehicle.u_{j}")})
        j += 1
    return rows or None


def output_peaks(rec: Record, scenario, control_peaks: dict | None) -> tuple[dict | None, dict]:
    """(thrust, joint_torque) peaks of the controller outputs: from ``control_peaks`` (every
    control sample) where it has the signal, else from the recorded rows. A peak between
    two recorded rows is missed by the rows alone (6.4: 23 N in the 10 ms rows, 132 N at
    t = 15.002 s over the 2 ms control samples)."""
    cp = control_peaks or {}

    def peak(name):  # (peak, time, samples, basis, share of samples at the limit or None) or None
        if name in cp:
            p = cp[name]
            at = p.get("at_bound")
            return p["peak"], p["time"], p["samples"], "control", (at / p["samples"] if at is not None and p["samples"]
                                                                    else None)
        if rec.has(name) and len(rec.t):
            v = np.abs(rec[name])
            i = int(np.argmax(v))
            return float(v[i]), float(rec.t[i]), int(len(v)), "rows", None
        return None

    def basis(kind, n):
        return f"every control sample ({n})" if kind == "control" else f"recorded rows only ({n})"

    thrust = None
    n_thr = scenario.model.thruster_matrix.shape[1] if scenario.vehicle_controller.enabled else 0
    found = [(j + 1, peak(f"vehicle.u_{j + 1}")) for j in range(n_thr)]
    found = [(j, p) for j, p in found if p is not None]
    if found:
        j, (pk, tp, n, kind, _) = max(found, key=lambda jp: jp[1][0])
        thrust = {"peak": pk, "thruster": j, "time": tp, "unit": "N", "n_thrusters": n_thr, "samples": n,
                  "basis": basis(kind, n)}
    torque = {}
    for a in scenario.arms:
        if not a.control.controlled:
            continue
        for l, jt in enumerate(scenario.model.spec.arms[a.index].joints):
            p = peak(f"{a.name}.tau_{l + 1}")
            if p is not None:
                torque[f"{a.name}.tau{l + 1}"] = {"peak": p[0], "time": p[1], "samples": p[2],
                                                  "basis": basis(p[3], p[2]), "at_limit_share": p[4],
                                                  "unit": "N.m" if jt.type == "revolute" else "N"}
    return thrust, torque


# ------------------------------------------------------------------------ formatting


def _norm_stats(rec, names, sel) -> dict | None:
    cols = [f"references.{n}" for n in names]
    if not all(rec.has(c) for c in cols) or not sel.any():
        return None
    e = np.linalg.norm(np.column_stack([rec[c] for c in cols])[sel], axis=1)
    i = int(np.argmax(e))
    return {"rms": float(np.sqrt(np.mean(e ** 2))), "max": float(e[i]), "max_time": float(rec.t[sel][i])}


def _peak(rec, names) -> float | None:
    c = f"references.{names[0]}"
    return float(np.max(np.abs(rec[c]))) if rec.has(c) and len(rec.t) else None


def _task_space_summary(rec, scenario, sel) -> dict:
    """{arm: {position, orientation, ik_residual, ik_residual_rotation}} (see module doc);
    ``rec`` a ``summary.Record``, ``sel`` the boolean selection of samples."""
    out = {}
    for a in scenario.arms:
        if not a.control.task_space:
            continue
        names = task_signals(a.name, a.has_orientation)
        pos = _norm_stats(rec, names["e_ee"], sel)
        if pos is None:
            continue
        rot = _norm_stats(rec, names["e_ee_rot"], sel) if "e_ee_rot" in names else None
        if rot is not None:
            rot.update(rms_deg=math.degrees(rot["rms"]), max_deg=math.degrees(rot["max"]))
        out[a.name] = {"position": pos, "orientation": rot, "ik_residual": _peak(rec, names["ik_residual"]),
                       "ik_residual_rotation": _peak(rec, names["ik_residual_rot"]) if "ik_residual_rot" in names
                       else None}
    return out
