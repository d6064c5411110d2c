"""Run metrics of a scenario record, and a compact terminal table of them.

A *record* is ``(columns, units, data)``: ``data`` is ``(N, len(columns))`` and column 0
is ``time`` (s); the column names are those of the co-simulation and of
``uvmms_cosim.scenario_run.monolithic_record`` (``vehicle.p_1..3``, ``vehicle.roll``,
``armK.q_L``, ``armK.w_1..6``, ``references.eta_d_x``, ``references.armK_q_d_L``,
``vehicle.u_J`` ...).

    s = summarize(columns, units, data, scenario)            # plain dict (see below)
    print(format_summary(s))                                  # fixed-width table
    s = summarize(..., extra={"RTF": 3.2, "wall time [s]": 12.0})   # or format_summary(s, extra=...)

Everything is derived from the scenario (which DOF/joints are controlled, the references'
window edges) and from the record, never from the scenario's name:

``vehicle_tracking``   per *controlled* vehicle DOF: RMS and max |reference - actual|
                       (angles wrapped to (-pi, pi]), over ``tracking_window`` (default: all).
``joint_tracking``     per controlled joint (modes 'joint' and 'task'): RMS and max error,
                       against the recorded reference (for a task arm: the IK's output).
``induced_motion``     for the DOF the vehicle does *not* control: peak |value| and peak
                       change from the window's first sample, in every time window where
                       some joint reference is non-constant (a task-space arm moves during
                       the whole run), plus the quiet interval before the first such window
                       as a baseline. Windows come from the references' breakpoints.
``passive_excursion``  passive arms only: peak |q - q(t0)| before and after the first
                       window in which a controlled vehicle reference is non-constant.
``reactions``          per arm: peak norm of the reaction force and moment on the vehicle.
``thrust``             peak |u| over all thrusters, else None: over every control sample
                       when the run counted them (``control_peaks``), else over the
                       recorded rows; ``basis`` says which.
``joint_torque``       per controlled joint: peak |tau| and its time, on the same basis, and
                       the share of control samples at the effort limit (None: not counted).
``warnings``           what the caller found wrong with the run (checks.py), as given.
``allocation``         when the allocation residual T u - w is recorded (vehicle controller
                       with ``allocation: bounded``): the time share of samples where the
                       demanded wrench was unreachable (|force residual| > 1e-6 N or
                       |moment residual| > 1e-6 N m; a reachable demand leaves only
                       rounding, ~1e-13 of the wrench) and the peak norms of the force and
                       moment residuals with their times; else None.
``thrusters``          per thruster (when its force ``vehicle.u_J`` is recorded): peak |force|
                       with its time, and the saturation share: the share of samples whose
                       demanded force (``vehicle_controller.u_J`` with a thruster model, else
                       the force) is at or beyond the thruster's limit (the vehicle
                       controller's thrust limits; within 1e-9 relative); else None.
``depth_hold``         max and RMS |z - z_ref| over the whole record when z is controlled.
``task_space``         per task-space arm: RMS and max end-effector position (and
                       orientation) error over ``tracking_window``, the IK residuals
                       (``task_summary.py``); empty without task arms.
``estimation``         only with a navigation unit's estimate recorded: per DOF RMS and
                       max |estimate - true| and the position NEES (``estimation_summary.py``).
``extra``              whatever the caller passed (RTF, wall time ...), printed as is.

Signal groups a record does not have (a scenario's ``record.signals`` may leave some out)
are skipped, not an error.

Angles are in rad, with ``*_deg`` companions. Keys are always present; a section that does
not apply is ``None`` (or empty). Works on partial records (windows beyond the record's
end are dropped, empty selections are skipped).
"""
from __future__ import annotations

import math
from typing import Any, Iterable

import numpy as np

from uvmms_control import signal_names as sn
from uvmms_control.allocation import ALLOC_ROWS

from .summary_record import (ALLOC_RESIDUAL_TOL, ANGLE_DOFS, SATURATION_TOL, VEHICLE_DOFS, _VEHICLE_COLUMN,  # noqa: F401
                             Record, _arm_label, _controlled_dofs, _is_angle_unit, _PROBES, active_windows,
                             arm_motion_windows, output_peaks, peaks_of_outputs, vehicle_motion_start, wrap)
from .task_summary import format_task_space, task_space_summary

__all__ = ["Record", "summarize", "summarize_csv", "format_summary", "active_windows", "arm_motion_windows", "vehicle_motion_start",
           "wrap", "VEHICLE_DOFS", "ANGLE_DOFS"]

def _stats(err: np.ndarray, angle: bool) -> dict:
    e = np.abs(err)
    out = {"rms": float(np.sqrt(np.mean(err ** 2))), "max": float(e.max())}
    if angle:
        out["rms_deg"] = math.degrees(out["rms"])
        out["max_deg"] = math.degrees(out["max"])
    return out


def summarize(columns, units, data, scenario, extra: dict | None = None,
              tracking_window: tuple[float, float] | None = None, control_peaks: dict | None = None,
              warnings: list[str] | None = None) -> dict:
    """Metrics of one scenario record (see the module docstring for the keys).

    ``tracking_window=(a, b)`` restricts the tracking statistics (vehicle and joints) to
    a <= t <= b, e.g. to leave out the start-up transient; default: the whole record.
    ``control_peaks``: {signal: {"peak", "time", "samples", ...}} over every control
    sample (orchestrator.peaks); the thrust and joint torque peaks are taken from it.

    The same as ``summary_stream.SummaryStream`` fed all rows at once (a run's summary is
    computed that way as its rows are read, in bounded memory: ``summarize_csv``).
    """
    from .summary_stream import SummaryStream

    rec = Record(columns, units, data)
    st = SummaryStream(rec.columns, rec.units, scenario, tracking_window=tracking_window)
    st.add(rec.data)
    return st.result(extra=extra, control_peaks=control_peaks, warnings=warnings)


def summarize_csv(path, scenario, *, chunk_rows: int = 2000, **options) -> dict:
    """``summarize`` of a results CSV (names, units, rows), read ``chunk_rows`` rows at a
    time: memory does not grow with the file's length. ``options``: as for summarize."""
    from .results import csv_chunks
    from .summary_stream import SummaryStream

    extra = {k: options.pop(k) for k in ("extra", "control_peaks", "warnings") if k in options}
    columns, units, chunks = csv_chunks(path, chunk_rows)
    st = SummaryStream(columns, units, scenario, **options)
    for rows in chunks:
        st.add(rows)
    return st.result(**extra)


def thruster_summary(rec: "Record", scenario) -> list[dict] | None:
    """Per thruster: peak |force| (N) and when, and the share of samples in which its
    demand was saturated (at or beyond a thrust limit of the vehicle controller, which
    with a thruster model are the thrusters' limits). None without recorded forces."""
    from .summary_stream import ThrusterStream

    st = ThrusterStream(rec.columns, rec.units, scenario)
    if len(rec.t):
        st.add(rec)
    return st.result()


def _thruster_lines(rows: list[dict]) -> list[str]:
    L = ["Thrusters: peak |force|, share of samples with the demand at a limit",
         f"  {'thruster':<10}{'peak [N]':>10}{'at t [s]':>10}{'saturated':>11}{'limits [N]':>22}"]
    for r in rows:
        lim = f"{r['min_limit']:.4g} .. {r['max_limit']:.4g}"
        L.append(f"  {r['thruster']:<10}{_num(r['peak'])}{_num(r['peak_time'])}"
                 f"{r['saturation_share'] * 100:>10.3g}%{lim:>22}")
    return L


# ------------------------------------------------------------------------ formatting
def _num(x, width: int = 10) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return f"{'-':>{width}}"
    ax = abs(x)
    if ax != 0 and (ax < 1e-3 or ax >= 1e5):
        return f"{x:>{width}.2e}"
    return f"{x:>{width}.4g}"


def _angle_pair(row: dict, key: str) -> tuple[float | None, str]:
    """(value in display units, unit) for a stats row: degrees for angles."""
    if f"{key}_deg" in row:
        return row[f"{key}_deg"], "deg"
    return row[key], row.get("unit", "")


def _pair_rows(rows: dict, first: str, second: str, tail=lambda row: "") -> list[str]:
    """One table line per row: name, unit, two values (angles in deg, see _angle_pair)."""
    out = []
    for name, row in rows.items():
        x, unit = _angle_pair(row, first)
        y, _ = _angle_pair(row, second)
        out.append(f"  {name:<12}{unit:<6}{_num(x)}{_num(y)}{tail(row)}")
    return out


def format_summary(summary: dict, extra: dict | None = None) -> str:
    """A compact fixed-width table of :func:`summarize`'s result (angles in degrees).
    ``extra`` (e.g. ``{"RTF": 3.1, "wall time (s)": 8.2}``) is printed after the summary's
    own ``extra`` entries."""
    s = summary
    extras = {**(s.get("extra") or {}), **(extra or {})}
    L: list[str] = []
    tm = s["time"]
    part = "" if tm["stop"] >= tm["scenario_stop"] - 1e-9 else f"  (partial: scenario ends at {tm['scenario_stop']:g} s)"
    L.append(f"Scenario {s['scenario']}: t = {tm['start']:g} .. {tm['stop']:g} s, {tm['samples']} samples{part}")
    rule = "-" * 72

    if s["vehicle_tracking"]:
        tw = s["tracking_window"]
        L += [rule, f"Vehicle tracking, controlled DOF (t = {tw[0]:g} .. {tw[1]:g} s)",
              f"  {'DOF':<12}{'unit':<6}{'RMS err':>10}{'max err':>10}"]
        L += _pair_rows(s["vehicle_tracking"], "rms", "max")

    from .estimation_summary import format_estimation
    L += format_estimation(s.get("estimation"), rule)  # beside the tracking errors

    if s["joint_tracking"]:
        L += [rule, "Joint tracking, controlled joints",
              f"  {'joint':<12}{'unit':<6}{'RMS err':>10}{'max err':>10}  mode"]
        L += _pair_rows(s["joint_tracking"], "rms", "max", tail=lambda row: f"  {row.get('mode', '')}")

    if s["induced_motion"]:
        dofs = list(s["induced_motion"][0]["dofs"])

        def show(row, key):  # angles in deg, translations in mm
            return row[f"{key}_deg"] if f"{key}_deg" in row else row[key] * 1e3

        heads = "".join(f"{d + (' [deg]' if d in ANGLE_DOFS else ' [mm]'):>11}" for d in dofs)
        L += [rule, "Motion of the uncontrolled DOF while arms move: peak |value|, peak |change| from window start",
              f"  {'window [s]':<12}{'moving':<18}{'':<5}{heads}"]
        for w in s["induced_motion"]:
            lab = w["label"] if len(w["label"]) <= 17 else w["label"][:16] + "~"
            win = f"{w['start']:g}-{w['end']:g}"
            L.append(f"  {win:<12}{lab:<18}{'|v|':<5}" + "".join(_num(show(w["dofs"][d], "peak"), 11) for d in dofs))
            L.append(f"  {'':<30}{'|dv|':<5}" + "".join(_num(show(w["dofs"][d], "change"), 11) for d in dofs))

    pe = s["passive_excursion"]
    if pe:
        tmv = pe["t_vehicle_moves"]
        when = f"vehicle reference starts moving at t = {tmv:g} s" if tmv is not None else "vehicle reference constant"
        L += [rule, f"Passive joints: peak |q - q(t0)| ({when})",
              f"  {'joint':<12}{'unit':<6}{'before':>10}{'after':>10}"]
        L += _pair_rows(pe["joints"], "before", "after")

    L += format_task_space(s.get("task_space") or {}, rule)

    if s["reactions"]:
        L += [rule, "Reaction wrench of each arm on the vehicle (norms)",
              f"  {'arm':<12}{'peak |f| [N]':>14}{'at t [s]':>10}{'peak |n| [N m]':>16}{'at t [s]':>10}"]
        for arm, row in s["reactions"].items():
            L.append(f"  {arm:<12}{_num(row['force_peak'], 14)}{_num(row['force_peak_time'])}"
                     f"{_num(row['moment_peak'], 16)}{_num(row['moment_peak_time'])}")

    if s.get("thrusters"):
        L += [rule] + _thruster_lines(s["thrusters"])
    L += _torque_lines(s.get("joint_torque") or {}, rule)
    if s["thrust"] or s["depth_hold"] or s["allocation"]:
        L.append(rule)
    if s["thrust"]:
        th = s["thrust"]
        L.append(f"  peak thrust  {th['peak']:.4g} {th['unit']} (thruster {th['thruster']} of {th['n_thrusters']}, "
                 f"t = {th['time']:g} s; over {th.get('basis', 'the recorded rows')})")
    if s["allocation"]:
        al = s["allocation"]
        if al["unreachable_share"] > 0.0:
            L.append(f"  allocation   demanded wrench unreachable in {al['unreachable_share'] * 100:.3g} % of samples: "
                     f"peak residual |f| {al['force_peak']:.4g} N (t = {al['force_peak_time']:g} s), "
                     f"|n| {al['moment_peak']:.4g} N m (t = {al['moment_peak_time']:g} s)")
        else:
            L.append("  allocation   demanded wrench always reachable (bounded allocation: residual "
                     f"<= {al['threshold']:g} N, N m)")
    if s["depth_hold"]:
        dh = s["depth_hold"]
        L.append(f"  depth hold   max |z - z_ref| = {dh['max_error'] * 1e3:.3g} mm (t = {dh['time']:g} s), "
                 f"RMS {dh['rms'] * 1e3:.3g} mm")
    if s.get("warnings"):
        import textwrap

        L += [rule, "Warnings"]
        for w in s["warnings"]:
            L += textwrap.wrap(w, 96, initial_indent="  ! ", subsequent_indent="    ", break_on_hyphens=False)
    if extras:
        L.append(rule)
        for k, v in extras.items():
            shown = _num(v).strip() if v is None or (isinstance(v, (int, float)) and not isinstance(v, bool)) else v
            L.append(f"  {str(k):<24}{shown}")
    return "\n".join(L)


def _torque_lines(torque: dict, rule: str) -> list[str]:
    """The joint torque peaks section of the summary table."""
    if not torque:
        return []
    bases = sorted({row["basis"] for row in torque.values()})
    out = [rule, f"Joint torque peaks (over {', '.join(bases)})",
           f"  {'joint':<12}{'unit':<6}{'peak |tau|':>10}{'at t [s]':>10}{'at limit':>10}"]
    for name, row in torque.items():
        share = row.get("at_limit_share")
        out.append(f"  {name:<12}{row['unit']:<6}{_num(row['peak'])}{_num(row['time'])}"
                   + (f"{share * 100:>9.3g}%" if share is not None else f"{'-':>10}"))
    return out
