"""The estimation error in a run summary (a section of its own, beside the tracking errors).

From the recorded columns of the navigation unit (``navigation.p_hat_*``, ``roll_hat``
..., ``nu_hat_*``, ``std_*``; docs/sensors.md) and the true state (``vehicle.p_*``,
``vehicle.roll`` ..., ``vehicle.nu_*``), over the samples selected (the tracking window):

    per DOF x y z (m), roll pitch yaw (rad, wrapped), and the twist's u v w (m/s):
        RMS and max of |estimate - true|, the time of the max
    position NEES: its mean and the share of samples below the chi-square(3) 95 % point
        (7.81) with the covariance's diagonal (std_x, std_y, std_z)

A record without the estimate columns gives None.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["EstimationStream", "format_estimation"]

_PAIRS = [("x", "navigation.p_hat_1", "vehicle.p_1", "m"), ("y", "navigation.p_hat_2", "vehicle.p_2", "m"),
          ("z", "navigation.p_hat_3", "vehicle.p_3", "m"), ("roll", "navigation.roll_hat", "vehicle.roll", "rad"),
          ("pitch", "navigation.pitch_hat", "vehicle.pitch", "rad"), ("yaw", "navigation.yaw_hat", "vehicle.yaw", "rad"),
          ("u", "navigation.nu_hat_4", "vehicle.nu_4", "m/s"), ("v", "navigation.nu_hat_5", "vehicle.nu_5", "m/s"),
          ("w", "navigation.nu_hat_6", "vehicle.nu_6", "m/s")]
CHI2_3_95 = 7.814727903251178  # scipy.stats.chi2.ppf(0.95, 3)


class EstimationStream:
    def __init__(self, rec):
        from .running_stats import Running

        self.pairs = [(d, e, t, u, Running()) for d, e, t, u in _PAIRS if rec.has(e) and rec.has(t)]
        self.std = [f"navigation.std_{a}" for a in "xyz"]
        self.nees = [0, 0.0, 0] if self.pairs and all(rec.has(c) for c in self.std) else None

    def add(self, rec, sel) -> None:
        if not self.pairs:
            return
        t = rec.t[sel]
        for d, e, tr, u, r in self.pairs:
            err = rec[e][sel] - rec[tr][sel]
            if u == "rad":
                err = (err + math.pi) % (2 * math.pi) - math.pi
            r.add(np.abs(err), t)
        if self.nees is not None:
            E = np.column_stack([rec[e][sel] - rec[tr][sel] for _, e, tr, _, _ in self.pairs[:3]])
            S = np.column_stack([rec[c][sel] for c in self.std])
            ok = np.all(S > 0, axis=1)
            nees = ((E[ok] / S[ok]) ** 2).sum(axis=1)
            self.nees[0] += len(nees)
            self.nees[1] += float(nees.sum())
            self.nees[2] += int(np.count_nonzero(nees <= CHI2_3_95))

    def result(self) -> dict | None:
        if not self.pairs or not self.pairs[0][4].n:
            return None
        out = {"error": {d: {"unit": u, "rms": r.rms, "max": r.max, "time": r.t_max,
                             **({"rms_deg": math.degrees(r.rms), "max_deg": math.degrees(r.max)} if u == "rad" else {})}
                         for d, _, _, u, r in self.pairs}}
        if self.nees is not None and self.nees[0]:
            n, s, k = self.nees
            out["position_nees"] = {"mean": s / n, "share_below_chi2_95": k / n, "dof": 3}
        return out


def format_estimation(est: dict | None, rule: str) -> list[str]:
    """The summary's lines of the section (angles in degrees)."""
    if not est:
        return []
    L = [rule, "Estimation error, estimate - true (the navigation unit's estimate)",
         f"  {'DOF':<12}{'unit':<6}{'RMS err':>10}{'max err':>10}"]
    for d, row in est["error"].items():
        ang = row["unit"] == "rad"
        rms, mx = (row["rms_deg"], row["max_deg"]) if ang else (row["rms"], row["max"])
        L.append(f"  {d:<12}{'deg' if ang else row['unit']:<6}{rms:>10.4g}{mx:>10.4g}")
    pn = est.get("position_nees")
    if pn:
        L.append(f"  position NEES: mean {pn['mean']:.3g} (3 for a consistent filter), "
                 f"{100 * pn['share_below_chi2_95']:.1f} % of samples below the chi-square(3) 95 % point")
    return L
