"""The run summary computed as the rows come (``uvmms.summary``'s sections, streaming).

    st = SummaryStream(columns, units, scenario, tracking_window=None)
    for rows in chunks:                      # (n, len(columns)) arrays, in time order
        st.add(rows)
    s = st.result(extra=..., control_peaks=..., warnings=...)   # = summarize(...) of all rows

Memory does not grow with the number of rows: every statistic of the summary is a
running one (counts, sums of squares, peaks with the time of their first occurrence,
minima, maxima), kept per section, per signal and, for the window statistics, per
elementary time segment. The windows themselves (``arm_motion_windows``,
``vehicle_motion_start``) depend on the record's end t1, which is known only at the end;
but every window starts at the record's first time t0 or at a breakpoint of a reference
and ends at a breakpoint or at t1, so the statistics are kept per segment between
consecutive candidate edges, and a window's are merged from its segments when the
windows are known:

* peak |v|, min and max of v (hence the range) of a window: max / min over its segments;
* the peak change from the window's first sample, max |v - v(start)| (wrapped for
  angles): one running maximum per (candidate start, segment), the start's first sample
  being seen before any later segment's.

Samples on an edge (within 1e-12 s, the summary's window tolerance) belong to both
neighbouring segments, as they belong to both windows. The numbers are those of the
whole-array computation: maxima, minima, counts and times exactly; an RMS is a sum of
squares added chunk by chunk (the whole-array one sums pairwise), equal to rounding,
~1e-16 relative per chunk; a single chunk gives the same bits.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from uvmms_control.allocation import ALLOC_ROWS

from . import summary_record as S
from .running_stats import Running, _later_max, _smaller
from .task_summary import TaskSpaceStream

__all__ = ["SummaryStream", "Running", "ThrusterStream"]

_TOL = 1e-12  # s: the summary's window edge tolerance (Record.mask)


def _max_of(values) -> float | None:
    out = None
    for v in values:
        if v is not None and _later_max(out, v):
            out = v
    return out


def _stats(r: Running, angle: bool) -> dict:
    out = {"rms": r.rms, "max": r.max}
    if angle:
        out["rms_deg"] = math.degrees(out["rms"])
        out["max_deg"] = math.degrees(out["max"])
    return out


class ThrusterStream:
    """``summary.thruster_summary`` as the rows come."""

    def __init__(self, columns, units, scenario):
        have = set(columns)
        vc = scenario.vehicle_controller
        self.rows = []
        j = 1
        while f"vehicle.u_{j}" in have:
            dem = f"vehicle_controller.u_{j}" if f"vehicle_controller.u_{j}" in have else f"vehicle.u_{j}"
            lo, hi = float(vc.thrust_min[j - 1]), float(vc.thrust_max[j - 1])
            self.rows.append({"j": j, "dem": dem, "lo": lo, "hi": hi, "peak": Running(), "sat": 0,
                              "unit": units[list(columns).index(f"vehicle.u_{j}")]})
            j += 1

    def add(self, rec: S.Record) -> None:
        for r in self.rows:
            f, dem = rec[f"vehicle.u_{r['j']}"], rec[r["dem"]]
            lo, hi = r["lo"], r["hi"]
            sat = (dem >= hi - S.SATURATION_TOL * max(1.0, abs(hi))) | (dem <= lo + S.SATURATION_TOL * max(1.0, abs(lo)))
            r["peak"].add(np.abs(f), rec.t)
            r["sat"] += int(np.count_nonzero(sat))

    def result(self) -> list[dict] | None:
        out = [{"thruster": r["j"], "peak": r["peak"].max, "peak_time": r["peak"].t_max,
                "saturation_share": r["sat"] / r["peak"].n, "min_limit": r["lo"], "max_limit": r["hi"],
                "unit": r["unit"]} for r in self.rows if r["peak"].n]
        return out or None


class _Segments:
    """Edges e_0 < e_1 < ... (candidate window edges) and, per chunk, which samples fall in
    segment j = [e_j, e_{j+1}] (the last one open), edges included within _TOL."""

    def __init__(self, edges):
        self.edges = list(edges)
        self.index = {e: i for i, e in enumerate(self.edges)}

    def masks(self, t: np.ndarray):
        e = self.edges
        for j in range(len(e)):
            hi = e[j + 1] + _TOL if j + 1 < len(e) else math.inf
            m = (t >= e[j] - _TOL) & (t <= hi)
            if m.any():
                yield j, m

    def find(self, x: float) -> int:
        if x in self.index:
            return self.index[x]
        j = int(np.argmin(np.abs(np.asarray(self.edges) - x)))  # (only rounding apart)
        if abs(self.edges[j] - x) > _TOL:
            raise ValueError(f"summary: window edge {x!r} is not among the references' breakpoints")
        return j


class _InducedMotion:
    """The induced_motion section: per uncontrolled DOF and segment, peak |v|, min and max
    of v; per (candidate start, segment) the peak |v - v(start)|."""

    def __init__(self, rec_columns, scenario, free: list[str]):
        self.scenario, self.free = scenario, free
        self.seg = None

    def _start(self, t0: float) -> None:
        bps = set()
        for a in self.scenario.arms:
            if not a.control.task_space and a.joint_reference is not None:
                for r in a.joint_reference:
                    bps |= {float(b) for b in r.breakpoints() if b > t0}
        self.seg = _Segments(sorted({t0, *bps}))
        n = len(self.seg.edges)
        self.v0 = {d: [None] * n for d in self.free}
        self.vals = {d: [Running() for _ in range(n)] for d in self.free}  # of v (wrapped for angles)
        self.absv = {d: [Running() for _ in range(n)] for d in self.free}  # of |v|
        self.change = {d: [[None] * n for _ in range(n)] for d in self.free}  # [start][segment]

    def add(self, rec: S.Record) -> None:
        if not self.free or not len(rec.t):
            return
        if self.seg is None:
            self._start(float(rec.t[0]))
        t = rec.t
        e = self.seg.edges
        for d in self.free:
            ang = d in S.ANGLE_DOFS
            v = rec.vehicle(d)
            v0 = self.v0[d]
            for i in range(len(e)):  # the first sample of a window starting at e_i
                if v0[i] is None:
                    k = np.flatnonzero(t >= e[i] - _TOL)
                    if len(k):
                        v0[i] = v[k[0]]
            vv_all = S.wrap(v) if ang else v
            for j, m in self.seg.masks(t):
                vj, vv = v[m], vv_all[m]
                self.vals[d][j].add(vv)
                self.absv[d][j].add(np.abs(vv))
                row = self.change[d]
                for i in range(j + 1):
                    if v0[i] is None:
                        continue
                    dv = S.wrap(vj - v0[i]) if ang else vj - v0[i]
                    c = float(np.abs(dv).max())
                    if _later_max(row[i][j], c):
                        row[i][j] = c

    def result(self, t0: float, t1: float) -> list[dict]:
        windows = S.arm_motion_windows(self.scenario, t0, t1)
        if not self.free or not windows or self.seg is None:
            return []
        rows = []
        if windows[0]["start"] > t0:
            rows.append({"start": t0, "end": windows[0]["start"], "moving": [], "label": "before arms move"})
        rows += windows
        out = []
        e = self.seg.edges
        for w in rows:
            i = self.seg.find(float(w["start"]))
            js = [j for j in range(i, len(e)) if e[j] < w["end"]] or [i]
            if not sum(self.vals[self.free[0]][j].n for j in js):
                continue
            entry = {"start": float(w["start"]), "end": float(min(w["end"], t1)), "label": w["label"],
                     "moving": [f"{arm}.{j}" for arm, j in w["moving"]], "dofs": {}}
            for d in self.free:
                ang = d in S.ANGLE_DOFS
                vals, peak = Running(), Running()
                for j in js:
                    vals.merge_max(self.vals[d][j])
                    peak.merge_max(self.absv[d][j])
                row = {"unit": "rad" if ang else "m", "peak": peak.max,
                       "change": _max_of(self.change[d][i][j] for j in js), "range": vals.max - vals.min}
                if ang:
                    row.update(peak_deg=math.degrees(row["peak"]), change_deg=math.degrees(row["change"]),
                               range_deg=math.degrees(row["range"]))
                entry["dofs"][d] = row
            out.append(entry)
        return out


class _PassiveExcursion:
    """The passive_excursion section: per passive joint, peak |q - q(t0)| up to and from
    each candidate time at which the vehicle reference may start moving."""

    def __init__(self, rec, scenario):
        self.scenario = scenario
        self.passive = [a for a in scenario.arms if not a.control.controlled]
        self.joints = []  # (key, column, unit)
        for a in self.passive:
            l = 0
            while rec.has(f"{a.name}.q_{l + 1}"):
                name = f"{a.name}.q_{l + 1}"
                self.joints.append((f"{a.name}.q{l + 1}", name, rec.unit(name)))
                l += 1
        self.edges = None

    def add(self, rec: S.Record) -> None:
        if not self.passive or not len(rec.t):
            return
        t = rec.t
        if self.edges is None:
            t0 = float(t[0])
            bps = set()
            for d in S._controlled_dofs(self.scenario):
                bps |= {float(b) for b in self.scenario.vehicle_reference[d].breakpoints() if b > t0}
            self.edges = sorted({t0, *bps})
            self.q0 = {c: float(rec[c][0]) for _, c, _ in self.joints}
            self.all = {c: None for _, c, _ in self.joints}
            self.before = {c: [None] * len(self.edges) for _, c, _ in self.joints}
            self.after = {c: [None] * len(self.edges) for _, c, _ in self.joints}
        masks = [((t <= e + _TOL), (t >= e - _TOL)) for e in self.edges]
        for _, c, _ in self.joints:
            dq = np.abs(rec[c] - self.q0[c])
            x = float(dq.max())
            if _later_max(self.all[c], x):
                self.all[c] = x
            for i, (mb, ma) in enumerate(masks):
                for store, m in ((self.before[c], mb), (self.after[c], ma)):
                    if m.any():
                        y = float(dq[m].max())
                        if _later_max(store[i], y):
                            store[i] = y

    def result(self, t0: float, t1: float) -> dict | None:
        if not self.passive:
            return None
        tm = S.vehicle_motion_start(self.scenario, t0, t1)
        joints = {}
        i = None
        if tm is not None and self.edges is not None:
            i = _Segments(self.edges).find(tm)
        for key, c, unit in self.joints:
            if self.edges is None:
                before = after = None
            elif tm is None:
                before, after = self.all[c], None
            else:
                before, after = self.before[c][i], self.after[c][i]
            row = {"unit": unit, "before": before, "after": after}
            if S._is_angle_unit(unit):
                row.update({f"{k}_deg": (None if row[k] is None else math.degrees(row[k])) for k in ("before", "after")})
            joints[key] = row
        return {"t_vehicle_moves": tm, "joints": joints}


class SummaryStream:
    """``summarize`` of a record fed in chunks of rows (see the module docstring)."""

    def __init__(self, columns, units, scenario, tracking_window: tuple[float, float] | None = None):
        self.columns, self.units = [str(c) for c in columns], [str(u) for u in units]
        head = S.Record(self.columns, self.units, np.zeros((0, len(self.columns))))  # checks the columns
        self.scenario = sc = scenario
        self.tw = None if tracking_window is None else (float(tracking_window[0]), float(tracking_window[1]))
        self.ctrl = S._controlled_dofs(sc)
        self.t0 = self.t1 = None
        self.samples = 0
        self.n_sel = 0
        self.vehicle = {d: Running() for d in self.ctrl if head.has_vehicle(d)}
        self.joints = []  # (key, arm_spec, l, column, unit, stats)
        for a in sc.arms:
            if not a.control.controlled:
                continue
            l = 0
            while head.has(f"{a.name}.q_{l + 1}"):
                name = f"{a.name}.q_{l + 1}"
                if head.joint_reference(a, l) is not None:
                    self.joints.append((f"{a.name}.q{l + 1}", a, l, name, head.unit(name), Running()))
                l += 1
        free = [d for d in S.VEHICLE_DOFS if d not in self.ctrl and head.has_vehicle(d)]
        self.induced = _InducedMotion(self.columns, sc, free)
        self.passive = _PassiveExcursion(head, sc)
        self.reactions = {}
        for a in sc.arms:
            if all(head.has(f"{a.name}.w_{i}") for i in range(1, 7)):
                self.reactions[a.name] = (Running(), Running(), head.unit(f"{a.name}.w_4"), head.unit(f"{a.name}.w_1"))
        self.peak_names = [f"vehicle.u_{j + 1}" for j in range(sc.model.thruster_matrix.shape[1])] \
            if sc.vehicle_controller.enabled else []
        for a in sc.arms:
            if a.control.controlled:
                self.peak_names += [f"{a.name}.tau_{l + 1}" for l in range(len(sc.model.spec.arms[a.index].joints))]
        self.row_peaks = {n: Running() for n in self.peak_names if head.has(n)}
        self.res_cols = [f"vehicle_controller.alloc_residual_{r}" for r in ALLOC_ROWS]
        self.alloc = (Running(), Running(), [0]) if all(head.has(c) for c in self.res_cols) else None
        self.depth = Running() if "z" in self.ctrl and head.has_vehicle("z") else None
        self.thrusters = ThrusterStream(self.columns, self.units, sc)
        self.task = TaskSpaceStream(head, sc)
        from .estimation_summary import EstimationStream
        self.estimation = EstimationStream(head)  # with a navigation unit's estimate (docs/sensors.md)

    def _sel(self, t: np.ndarray) -> np.ndarray:
        if self.tw is None:
            return np.ones(len(t), bool)
        return (t >= self.tw[0] - _TOL) & (t <= self.tw[1] + _TOL)  # = Record.mask of the clipped window

    def add(self, data) -> None:
        rec = S.Record(self.columns, self.units, np.asarray(data, float).reshape(-1, len(self.columns)))
        t = rec.t
        if not len(t):
            return
        sc = self.scenario
        if self.t0 is None:
            self.t0 = float(t[0])
        self.t1 = float(t[-1])
        self.samples += len(t)
        sel = self._sel(t)
        self.n_sel += int(np.count_nonzero(sel))
        for d, r in self.vehicle.items():
            err = rec.vehicle_reference(d, sc) - rec.vehicle(d)
            if d in S.ANGLE_DOFS:
                err = S.wrap(err)
            r.add(np.abs(err[sel]))
        for _, a, l, name, _, r in self.joints:
            r.add(np.abs((rec.joint_reference(a, l) - rec[name])[sel]))
        self.induced.add(rec)
        self.passive.add(rec)
        for arm, (fr, nr, _, _) in self.reactions.items():
            n = np.linalg.norm(np.column_stack([rec[f"{arm}.w_{i}"] for i in (1, 2, 3)]), axis=1)
            f = np.linalg.norm(np.column_stack([rec[f"{arm}.w_{i}"] for i in (4, 5, 6)]), axis=1)
            fr.add(f, t)
            nr.add(n, t)
        for name, r in self.row_peaks.items():
            r.add(np.abs(rec[name]), t)
        if self.alloc is not None:
            res = np.column_stack([rec[c] for c in self.res_cols])
            f, n = np.linalg.norm(res[:, :3], axis=1), np.linalg.norm(res[:, 3:], axis=1)
            self.alloc[0].add(f, t)
            self.alloc[1].add(n, t)
            self.alloc[2][0] += int(np.count_nonzero((f > S.ALLOC_RESIDUAL_TOL) | (n > S.ALLOC_RESIDUAL_TOL)))
        if self.depth is not None:
            self.depth.add(np.abs(rec.vehicle("z") - rec.vehicle_reference("z", sc)), t)
        self.thrusters.add(rec)
        self.task.add(rec, sel)
        self.estimation.add(rec, sel)

    def result(self, extra: dict | None = None, control_peaks: dict | None = None,
               warnings: list[str] | None = None) -> dict:
        sc = self.scenario
        t0 = self.t0 if self.t0 is not None else 0.0
        t1 = self.t1 if self.t1 is not None else 0.0
        tw = (t0, t1) if self.tw is None else (max(t0, self.tw[0]), min(t1, self.tw[1]))
        s: dict[str, Any] = {
            "scenario": sc.name,
            "time": {"start": t0, "stop": t1, "samples": int(self.samples), "scenario_stop": float(sc.stop_time)},
            "tracking_window": [float(tw[0]), float(tw[1])],
            "controlled_dofs": list(self.ctrl),
            "vehicle_tracking": {},
            "joint_tracking": {},
            "induced_motion": self.induced.result(t0, t1),
            "passive_excursion": self.passive.result(t0, t1),
            "reactions": {},
            "thrust": None,
            "joint_torque": {},
            "allocation": None,
            "thrusters": self.thrusters.result(),
            "depth_hold": None,
            "task_space": self.task.result(),
            "extra": dict(extra or {}),
            "warnings": list(warnings or []),
        }
        if self.n_sel:
            for d, r in self.vehicle.items():
                ang = d in S.ANGLE_DOFS
                s["vehicle_tracking"][d] = {"unit": "rad" if ang else "m", **_stats(r, ang)}
            for key, a, _, _, unit, r in self.joints:
                s["joint_tracking"][key] = {"unit": unit, "mode": a.mode, **_stats(r, S._is_angle_unit(unit))}
        if self.samples:
            for arm, (fr, nr, fu, nu) in self.reactions.items():
                s["reactions"][arm] = {"force_peak": fr.max, "force_peak_time": fr.t_max, "force_min": fr.min,
                                       "moment_peak": nr.max, "moment_peak_time": nr.t_max, "moment_min": nr.min,
                                       "force_unit": fu, "moment_unit": nu}

        def row_peak(name):
            r = self.row_peaks.get(name)
            return None if r is None or not r.n else (r.max, r.t_max, r.n)

        s["thrust"], s["joint_torque"] = S.peaks_of_outputs(sc, control_peaks, row_peak)
        if self.alloc is not None and self.samples:
            fr, nr, off = self.alloc
            s["allocation"] = {"unreachable_share": off[0] / fr.n, "force_peak": fr.max,
                               "force_peak_time": fr.t_max, "moment_peak": nr.max,
                               "moment_peak_time": nr.t_max, "threshold": S.ALLOC_RESIDUAL_TOL}
        est = self.estimation.result()
        if est is not None:  # (only with a navigation unit's estimate recorded)
            s["estimation"] = est
        if self.depth is not None and self.depth.n:
            d = self.depth
            s["depth_hold"] = {"max_error": d.max, "time": d.t_max, "rms": d.rms, "unit": "m"}
        return s
