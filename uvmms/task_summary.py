"""End-effector tracking of task-space arms in a run summary (a section of its own).

From the recorded columns of the references unit (``uvmms_control.signal_names.task_signals``):
the position error p_ref - p(q) (m, attachment-frame axes), with an orientation the
rotation-vector error (rad), and the inverse kinematics' residuals. Per task arm, over
the samples selected (the tracking window):

    position: RMS and max of |e_p| (m), the time of the max
    orientation: RMS and max of |e_R| (rad and deg), the time of the max (or None)
    ik_residual: max IK position miss (m); ik_residual_rotation: max orientation miss (rad)

An arm whose error columns are not in the record is left out.
"""
from __future__ import annotations

import math

import numpy as np

from uvmms_control.signal_names import task_signals

__all__ = ["task_space_summary", "format_task_space"]


def task_space_summary(rec, scenario, sel) -> dict:
    """{arm: {position, orientation, ik_residual, ik_residual_rotation}} (see module doc);
    ``rec`` a ``summary.Record``, ``sel`` the boolean selection of samples."""
    st = TaskSpaceStream(rec, scenario)
    st.add(rec, np.asarray(sel, bool))
    return st.result()


class TaskSpaceStream:
    """task_space_summary as the rows come: running RMS and max of the error norms over
    the selected samples, running peak of the IK residuals over all samples."""

    def __init__(self, rec, scenario, _running=None):
        from .running_stats import Running

        self.arms = []  # (arm, position error columns, rotation error columns or None, residual, rot residual)
        for a in scenario.arms:
            if not a.control.task_space:
                continue
            names = task_signals(a.name, a.has_orientation)
            cols = lambda key: [f"references.{n}" for n in names[key]] if key in names else None
            pos = cols("e_ee")
            if not all(rec.has(c) for c in pos):
                continue
            rot = cols("e_ee_rot")
            if rot is not None and not all(rec.has(c) for c in rot):
                rot = None
            res = [c for c in (cols("ik_residual") or [])[:1] if rec.has(c)]
            rres = [c for c in (cols("ik_residual_rot") or [])[:1] if rec.has(c)] if "ik_residual_rot" in names \
                else None
            self.arms.append((a.name, pos, rot, res, rres,
                              Running(), Running() if rot else None, Running() if res else None,
                              Running() if rres else None))

    def add(self, rec, sel) -> None:
        ts = rec.t[sel]
        for _, pos, rot, res, rres, rp, rr, pk, pkr in self.arms:
            rp.add(np.linalg.norm(np.column_stack([rec[c] for c in pos])[sel], axis=1), ts)
            if rr is not None:
                rr.add(np.linalg.norm(np.column_stack([rec[c] for c in rot])[sel], axis=1), ts)
            if pk is not None:
                pk.add(np.abs(rec[res[0]]))
            if pkr is not None:
                pkr.add(np.abs(rec[rres[0]]))

    def result(self) -> dict:
        out = {}
        for name, _, _, _, rres, rp, rr, pk, pkr in self.arms:
            if not rp.n:
                continue
            pos = {"rms": rp.rms, "max": rp.max, "max_time": rp.t_max}
            rot = None
            if rr is not None and rr.n:
                rot = {"rms": rr.rms, "max": rr.max, "max_time": rr.t_max}
                rot.update(rms_deg=math.degrees(rot["rms"]), max_deg=math.degrees(rot["max"]))
            out[name] = {"position": pos, "orientation": rot,
                         "ik_residual": pk.max if pk is not None and pk.n else None,
                         "ik_residual_rotation": (pkr.max if pkr is not None and pkr.n else None)
                         if rres is not None else None}
        return out


def format_task_space(ts: dict, rule: str) -> list[str]:
    """Lines of the end-effector section (empty without task arms)."""
    if not ts:
        return []
    L = [rule, "End-effector tracking (task-space arms; |p_ref - p|, |rotation error|; IK residual = its own miss)",
         f"  {'arm':<10}{'RMS [mm]':>10}{'max [mm]':>10}{'RMS [deg]':>11}{'max [deg]':>11}"
         f"{'IK res [m]':>12}{'IK res [rad]':>14}"]
    for arm, row in ts.items():
        p, r = row["position"], row["orientation"]
        rot = f"{r['rms_deg']:>11.4g}{r['max_deg']:>11.4g}" if r else f"{'-':>11}{'-':>11}"
        rr = row["ik_residual_rotation"]
        L.append(f"  {arm:<10}{p['rms'] * 1e3:>10.4g}{p['max'] * 1e3:>10.4g}{rot}{row['ik_residual']:>12.3g}"
                 f"{('-' if rr is None else f'{rr:.3g}'):>14}")
    return L
