"""What a run summary reads: the recorded columns as a ``Record``, the windows in which
each arm and the vehicle move (from the scenario's references), and the peaks of the
controller outputs.

Shared by the summary of a whole record (``summary.py``) and the streaming one that reads
a run in chunks (``summary_stream.py``), which is why it is a module of its own: both
stand on it, neither on the other.
"""
from __future__ import annotations

import math
from typing import Iterable

import numpy as np

from uvmms_control import signal_names as sn

__all__ = ["Record", "active_windows", "arm_motion_windows", "vehicle_motion_start", "wrap", "output_peaks",
           "peaks_of_outputs", "VEHICLE_DOFS", "ANGLE_DOFS", "ALLOC_RESIDUAL_TOL", "SATURATION_TOL"]

VEHICLE_DOFS = ("x", "y", "z", "roll", "pitch", "yaw")
ANGLE_DOFS = ("roll", "pitch", "yaw")
_VEHICLE_COLUMN = {"x": "vehicle.p_1", "y": "vehicle.p_2", "z": "vehicle.p_3",
                   "roll": "vehicle.roll", "pitch": "vehicle.pitch", "yaw": "vehicle.yaw"}
ALLOC_RESIDUAL_TOL = 1e-6  # N and N m: a larger allocation residual means an unreachable wrench
SATURATION_TOL = 1e-9  # relative: a demand this close to a thrust limit counts as at the limit
_PROBES = 64  # samples per segment used to decide whether a reference is constant on it


def wrap(a) -> np.ndarray:
    """Angles wrapped to (-pi, pi] (rad), elementwise."""
    w = np.mod(np.asarray(a, float) + math.pi, 2.0 * math.pi)
    w = np.where(w <= 0.0, w + 2.0 * math.pi, w)
    return w - math.pi


class Record:
    """Column access to a record ``(columns, units, data)``."""

    def __init__(self, columns: Iterable[str], units: Iterable[str], data):
        self.columns = [str(c) for c in columns]
        self.units = [str(u) for u in units]
        d = np.asarray(data, dtype=float)
        self.data = d.reshape(1, -1) if d.ndim == 1 else d
        if self.data.shape[1] != len(self.columns):
            raise ValueError(f"record has {len(self.columns)} columns but data is {self.data.shape}")
        if not self.columns or self.columns[0] != "time":
            raise ValueError("column 0 of a record must be 'time'")
        self._index = {c: i for i, c in enumerate(self.columns)}
        self.t = self.data[:, 0]

    def has(self, name: str) -> bool:
        return name in self._index

    def __getitem__(self, name: str) -> np.ndarray:
        return self.data[:, self._index[name]]

    def unit(self, name: str) -> str:
        return self.units[self._index[name]]

    @property
    def t0(self) -> float:
        return float(self.t[0]) if len(self.t) else 0.0

    @property
    def t1(self) -> float:
        return float(self.t[-1]) if len(self.t) else 0.0

    def mask(self, a: float, b: float) -> np.ndarray:
        return (self.t >= a - 1e-12) & (self.t <= b + 1e-12)

    def vehicle(self, dof: str) -> np.ndarray:
        return self[_VEHICLE_COLUMN[dof]]

    def has_vehicle(self, dof: str) -> bool:
        return self.has(_VEHICLE_COLUMN[dof])

    def vehicle_reference(self, dof: str, scenario) -> np.ndarray:
        """Recorded vehicle reference, or the scenario's reference evaluated at the samples."""
        name = sn.column(sn.REFERENCES, sn.vehicle_reference(dof))
        if self.has(name):
            return self[name]
        ref = scenario.vehicle_reference[dof]
        return np.array([ref.value(float(t)) for t in self.t])

    def joint_reference(self, arm_spec, l: int) -> np.ndarray | None:
        """Recorded reference of joint l (0-based) of an arm, or the scenario's joint
        reference evaluated at the samples; None when there is none (passive arm, or a
        task arm whose IK output was not recorded)."""
        name = sn.column(sn.REFERENCES, sn.joint_reference(arm_spec.name, l + 1))
        if self.has(name):
            return self[name]
        if not arm_spec.control.task_space and arm_spec.joint_reference is not None:
            ref = arm_spec.joint_reference[l]
            return np.array([ref.value(float(t)) for t in self.t])
        return None


# ------------------------------------------------------------------------ time windows
def active_windows(ref, t0: float, t1: float) -> list[tuple[float, float]]:
    """Intervals of [t0, t1] on which reference ``ref`` is non-constant: the run is cut at
    the reference's breakpoints and each piece is probed (value spread or nonzero rate).
    Adjacent active pieces are merged."""
    if not t1 > t0:
        return []
    edges = sorted({t0, t1, *(float(b) for b in ref.breakpoints() if t0 < b < t1)})
    out: list[tuple[float, float]] = []
    for a, b in zip(edges[:-1], edges[1:]):
        ts = np.linspace(a, b, _PROBES + 2)[1:-1]
        vals = np.array([ref.value(float(t)) for t in ts])
        rates = np.array([ref.rate(float(t)) for t in ts])
        if np.ptp(vals) > 0.0 or np.any(rates != 0.0):
            if out and abs(out[-1][1] - a) <= 1e-12:
                out[-1] = (out[-1][0], b)
            else:
                out.append((a, b))
    return out


def _arm_label(arm_names: list[str], moving: list[tuple[str, str]]) -> str:
    """'q2 (all arms)', 'q1 (arm1, arm3)', 'arm1 task' ... from (arm, joint) pairs."""
    by_joint: dict[str, list[str]] = {}
    for arm, j in moving:
        by_joint.setdefault(j, []).append(arm)
    parts = []
    for j, arms in by_joint.items():
        who = "all arms" if len(arms) == len(arm_names) and len(arm_names) > 1 else ", ".join(arms)
        parts.append(f"{j} ({who})" if j != "task" else f"task ({who})")
    return "; ".join(parts)


def arm_motion_windows(scenario, t0: float, t1: float) -> list[dict]:
    """Elementary windows of [t0, t1] in which some arm is commanded to move, each
    ``{"start", "end", "moving": [(arm, "q2"), ...], "label"}``: a joint arm moves while
    one of its joint references is non-constant, a task arm during the whole run."""
    spans: list[tuple[float, float, tuple[str, str]]] = []
    for a in scenario.arms:
        if a.control.task_space:
            spans.append((t0, t1, (a.name, "task")))
        elif a.joint_reference is not None:
            for l, r in enumerate(a.joint_reference):
                spans += [(s, e, (a.name, f"q{l + 1}")) for s, e in active_windows(r, t0, t1)]
    if not spans:
        return []
    edges = sorted({x for s, e, _ in spans for x in (s, e)})
    out: list[dict] = []
    for a, b in zip(edges[:-1], edges[1:]):
        mid = 0.5 * (a + b)
        moving = sorted({who for s, e, who in spans if s <= mid <= e})
        if not moving:
            continue
        if out and out[-1]["moving"] == moving and abs(out[-1]["end"] - a) <= 1e-12:
            out[-1]["end"] = b
        else:
            out.append({"start": a, "end": b, "moving": moving})
    names = [a.name for a in scenario.arms]
    for w in out:
        w["label"] = _arm_label(names, w["moving"])
    return out


def _controlled_dofs(scenario) -> list[str]:
    vc = scenario.vehicle_controller
    if not vc.enabled:
        return []
    return [d for d, on in zip(VEHICLE_DOFS, np.asarray(vc.dof_mask, bool)) if on]


def vehicle_motion_start(scenario, t0: float, t1: float) -> float | None:
    """First time in [t0, t1] at which a controlled vehicle DOF's reference is non-constant
    (None if none is)."""
    starts = [w[0] for d in _controlled_dofs(scenario) for w in active_windows(scenario.vehicle_reference[d], t0, t1)]
    return min(starts) if starts else None


# ------------------------------------------------------------------------ statistics


def _is_angle_unit(unit: str) -> bool:
    return unit.strip().lower() in ("rad", "radian", "radians")


def output_peaks(rec: Record, scenario, control_peaks: dict | None) -> tuple[dict | None, dict]:
    """(thrust, joint_torque) peaks of the controller outputs: from ``control_peaks`` (every
    control sample) where it has the signal, else from the recorded rows. A peak between
    two recorded rows is missed by the rows alone (6.4: 23 N in the 10 ms rows, 132 N at
    t = 15.002 s over the 2 ms control samples)."""

    def row_peak(name):  # (peak |value|, its time, rows) or None
        if rec.has(name) and len(rec.t):
            v = np.abs(rec[name])
            i = int(np.argmax(v))
            return float(v[i]), float(rec.t[i]), int(len(v))
        return None

    return peaks_of_outputs(scenario, control_peaks, row_peak)


def peaks_of_outputs(scenario, control_peaks: dict | None, row_peak) -> tuple[dict | None, dict]:
    """output_peaks with the recorded rows' peaks given by ``row_peak(name)`` -> (peak,
    time, rows) or None (a running peak, summary_stream)."""
    cp = control_peaks or {}

    def peak(name):  # (peak, time, samples, basis, share of samples at the limit or None) or None
        if name in cp:
            p = cp[name]
            at = p.get("at_bound")
            return p["peak"], p["time"], p["samples"], "control", (at / p["samples"] if at is not None and p["samples"]
                                                                    else None)
        r = row_peak(name)
        return None if r is None else (*r, "rows", None)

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
