"""The summary of a run with a ``flow``: per body (the vehicle, each arm link, a payload) and per end
effector, the wave elevation's range and the peak flow speed |v_f| with its time, from the
fluid unit's recorded outputs (``uvmms_cosim.flow_field_wiring``'s columns)."""
from __future__ import annotations

import numpy as np

from .summary import Record

FLUID = "fluid"


def flow_points(rec: Record, scenario) -> list[dict]:
    """The recorded points of the field: {"label", "kind" (vehicle / link / payload / end_effector),
    "eta", "v_f" (3 column names)}; empty without fluid columns."""
    if getattr(scenario, "flow", None) is None or not rec.has(f"{FLUID}.eta_1"):
        return []
    from uvmms_cosim.flow_field_wiring import PAYLOAD, fluid_bodies

    out = []
    for i, name in enumerate(fluid_bodies(scenario), 1):
        kind = "vehicle" if i == 1 else "payload" if name == PAYLOAD else "link"
        out.append({"label": name, "kind": kind, "eta": f"{FLUID}.eta_{i}",
                    "v_f": [f"{FLUID}.v_f_{i}_{c}" for c in (1, 2, 3)]})
    for j, arm in enumerate(scenario.model.spec.arms, 1):
        if rec.has(f"{FLUID}.eta_ee_{j}"):
            out.append({"label": f"{arm.name} end effector", "kind": "end_effector", "eta": f"{FLUID}.eta_ee_{j}",
                        "v_f": [f"{FLUID}.v_f_ee_{j}_{c}" for c in (1, 2, 3)]})
    return out


def flow_summary(columns, units, data, scenario) -> tuple[dict, list[str]]:
    """({"flow": [{body, eta_min_m, eta_max_m, speed_peak_m_s, speed_peak_time_s}]}, text lines)."""
    rec = Record(columns, units, data)
    rows = []
    for p in flow_points(rec, scenario):
        eta = rec[p["eta"]]
        speed = np.linalg.norm(np.column_stack([rec[c] for c in p["v_f"]]), axis=1)
        k = int(np.argmax(speed))
        rows.append({"body": p["label"], "eta_min_m": float(eta.min()), "eta_max_m": float(eta.max()),
                     "speed_peak_m_s": float(speed[k]), "speed_peak_time_s": float(rec.t[k])})
    if not rows:
        return {}, []
    w = max(len(r["body"]) for r in rows)
    lines = ["flow field (docs/environment.md): wave elevation above each body, peak flow speed there",
             f"  {'body':<{w}}  {'eta min [m]':>11}  {'eta max [m]':>11}  {'peak |v_f| [m/s]':>16}  {'at t [s]':>8}"]
    lines += [f"  {r['body']:<{w}}  {r['eta_min_m']:>11.4f}  {r['eta_max_m']:>11.4f}  {r['speed_peak_m_s']:>16.4f}"
              f"  {r['speed_peak_time_s']:>8.3f}" for r in rows]
    return {"flow": rows}, lines
