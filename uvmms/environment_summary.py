"""What the summary shows for a scenario with a ``tether`` or a ``seabed``: the peak
tether tension at both ends (and when), the peak total and per-point normal contact
force, the contact's largest slip speed and the time in contact (the vehicle's, and each
arm's with contact spheres on its links). Self-contained: columns
and data of a record (time first)."""
from __future__ import annotations

import numpy as np


def environment_summary(columns, data, scenario) -> tuple[dict, list[str]]:
    cols = list(columns)
    data = np.asarray(data, float)
    t = data[:, 0]
    out: dict = {}
    lines = []
    col = lambda n: data[:, cols.index(n)]  # noqa: E731
    if getattr(scenario, "tether", None) is not None and "tether.T_vehicle" in cols:
        tv, ta = col("tether.T_vehicle"), col("tether.T_anchor")
        i, j = int(np.argmax(tv)), int(np.argmax(ta))
        out["tether"] = {"peak_tension_vehicle_N": float(tv[i]), "t_peak_vehicle": float(t[i]),
                         "peak_tension_anchor_N": float(ta[j]), "t_peak_anchor": float(t[j]),
                         "slack_fraction_vehicle": float(np.mean(tv <= 0.0))}
        lines.append(f"  tether       peak tension {tv[i]:.4g} N at the vehicle (t = {t[i]:.3g} s), "
                     f"{ta[j]:.4g} N at the surface point (t = {t[j]:.3g} s)")
    sb = getattr(scenario, "seabed", None)
    if sb is not None and "seabed.f_n_1" in cols:
        k = len(sb.radii)
        F = np.column_stack([col(f"seabed.f_n_{i}") for i in range(1, k + 1)])
        S = np.column_stack([col(f"seabed.slip_{i}") for i in range(1, k + 1)])
        tot = F.sum(axis=1)
        i = int(np.argmax(tot))
        touch = tot > 0
        dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
        out["seabed"] = {"peak_normal_force_N": float(tot[i]), "t_peak": float(t[i]),
                         "peak_point_force_N": float(F.max()), "peak_slip_m_s": float(S.max()),
                         "time_in_contact_s": float(np.sum(touch) * dt),
                         "first_contact_s": float(t[np.argmax(touch)]) if touch.any() else None}
        lines.append(f"  seabed       peak contact force {tot[i]:.4g} N (t = {t[i]:.3g} s; one point {F.max():.4g} N), "
                     f"peak slip {S.max():.3g} m/s, in contact {np.sum(touch) * dt:.3g} s"
                     + (f" from t = {t[np.argmax(touch)]:.3g} s" if touch.any() else ""))
    for a in getattr(getattr(getattr(scenario, "model", None), "spec", None), "arms", ()) if sb is not None else ():
        if a.contacts is None or f"{a.name}.f_n_1" not in cols:  # contact spheres on the arm's links
            continue
        k = len(a.contacts)
        F = np.column_stack([col(f"{a.name}.f_n_{i}") for i in range(1, k + 1)])
        S = np.column_stack([col(f"{a.name}.slip_{i}") for i in range(1, k + 1)])
        tot = F.sum(axis=1)
        i = int(np.argmax(tot))
        dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
        out.setdefault("links", {})[a.name] = {
            "peak_normal_force_N": float(tot[i]), "t_peak": float(t[i]), "peak_point_force_N": float(F.max()),
            "peak_slip_m_s": float(S.max()), "time_in_contact_s": float(np.sum(tot > 0) * dt)}
        lines.append(f"  {a.name + ' links':<12} peak contact force {tot[i]:.4g} N (t = {t[i]:.3g} s; one sphere "
                     f"{F.max():.4g} N), peak slip {S.max():.3g} m/s, in contact {np.sum(tot > 0) * dt:.3g} s")
    return out, lines
