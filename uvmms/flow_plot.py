"""``flow.png``: the flow field of a scenario with a ``flow`` (docs/environment.md), from the
fluid unit's recorded outputs: the wave elevation above the vehicle, a payload and each end
effector, the flow speed |v_f| there, and the flow's components at the vehicle, the payload
and the end effectors (world frame). Part of ``plots.make_plots``."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .flow_summary import flow_points
from .summary import Record


def flow_figure(rec: Record, scenario) -> Figure | None:
    """The figure, or None when the record has no fluid-unit columns."""
    pts = [p for p in flow_points(rec, scenario) if p["kind"] != "link"]
    if not pts:
        return None
    t = rec.t
    fig = Figure(figsize=(13, 8.5), layout="constrained")
    ax_e, ax_s, ax_c = fig.subplots(3, 1, sharex=True)
    colors = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple")
    for p, col in zip(pts, colors):
        ax_e.plot(t, rec[p["eta"]], color=col, linewidth=1.2, label=p["label"])
        v = np.column_stack([rec[c] for c in p["v_f"]])
        ax_s.plot(t, np.linalg.norm(v, axis=1), color=col, linewidth=1.2, label=p["label"])
        for c, (ls, axis) in enumerate(zip(("-", "--", ":"), ("north", "east", "down"))):
            ax_c.plot(t, v[:, c], color=col, linestyle=ls, linewidth=1.0, label=f"{p['label']}, {axis}")
    ax_e.set_ylabel("wave elevation eta [m]\n(up, above still water)")
    ax_s.set_ylabel("flow speed |v_f| [m/s]")
    ax_c.set_ylabel("v_f components [m/s]\n(world NED)")
    ax_c.set_xlabel("time [s]")
    for ax in (ax_e, ax_s, ax_c):
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=7, ncol=3)
    payload = ", the payload" if any(p["kind"] == "payload" for p in pts) else ""
    fig.suptitle(f"{scenario.name} - flow field at the vehicle{payload} and the end effectors", fontsize=11)
    return fig


def plot_flow(rec: Record, scenario, path: Path) -> Path | None:
    fig = flow_figure(rec, scenario)
    if fig is None:
        return None
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=110)
    return path
