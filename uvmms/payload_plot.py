"""``payload_path.png``: a payload's position against time and its path in the vertical
plane (north, depth), the stretches where it is free (before a pick-up, after a release)
drawn apart from those where the arm carries it, from the recorded signals
(``payload.p_1..3``, ``payload.carried``); each event (pick-up, release) marked at its
time. Part of the
paper-style figures of ``plots.make_plots`` for a scenario with a payload."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .summary import Record

FREE_LABEL = "payload, free (after a release / before a pick-up)"
CARRIED_LABEL = "payload, carried (end-effector frame)"


def _runs(mask: np.ndarray) -> list[slice]:
    """Maximal runs of True in mask, each widened by the row before it (so that a free
    stretch starts at the release point, the last carried row)."""
    out, i, n = [], 0, len(mask)
    while i < n:
        if mask[i]:
            j = i
            while j + 1 < n and mask[j + 1]:
                j += 1
            out.append(slice(max(i - 1, 0), j + 1))
            i = j + 1
        else:
            i += 1
    return out


def payload_events(rec: Record) -> list[tuple[float, str]]:
    """[(time, "pick-up" | "release")] from ``payload.carried`` (the row at a switch is
    its left limit: the event's time); none without that column."""
    if not rec.has("payload.carried"):
        return []
    t, c = rec.t, rec["payload.carried"] > 0.5
    return [(float(t[i]), "pick-up" if c[i + 1] else "release") for i in np.flatnonzero(c[1:] != c[:-1])]


def payload_figure(rec: Record, title: str) -> Figure | None:
    """The figure, or None when the record has no payload position and state."""
    names = [f"payload.p_{i}" for i in (1, 2, 3)]
    if not all(rec.has(n) for n in names + ["payload.carried"]):
        return None
    t, P = rec.t, np.column_stack([rec[n] for n in names])
    free = rec["payload.carried"] < 0.5
    fig = Figure(figsize=(13, 5.2), layout="constrained")
    ax_t, ax_s = fig.subplots(1, 2)
    for i, (axis, col) in enumerate(zip(("x (north)", "y (east)", "z (depth, down)"), ("tab:blue", "tab:green",
                                                                                       "tab:red"))):
        ax_t.plot(t, 1e3 * (P[:, i] - P[0, i]), color=col, linewidth=1.4, label=f"{axis}")
    for k, sl in enumerate(_runs(free)):
        ax_t.axvspan(t[sl][0], t[sl][-1], color="0.85", zorder=0, label="free" if k == 0 else None)
    for te, kind in payload_events(rec):  # the events: a pick-up (free -> carried), a release (carried -> free)
        i = int(np.searchsorted(t, te - 1e-12))
        ax_t.axvline(te, color="k" if kind == "pick-up" else "tab:purple", linestyle="--", linewidth=1.0,
                     label=f"{kind} at {te:g} s")
        ax_s.plot([P[i, 0]], [P[i, 2]], "x" if kind == "pick-up" else "s", color="k", ms=7,
                  label=f"{kind} at {te:g} s")
    ax_t.set_xlabel("time [s]")
    ax_t.set_ylabel(f"payload displacement from t = {t[0]:g} s [mm] (world, NED)")
    ax_t.grid(True, alpha=0.3)
    ax_t.legend(loc="best", fontsize=8)
    ax_t.set_title(f"payload position - ({P[0, 0]:.3f}, {P[0, 1]:.3f}, {P[0, 2]:.3f}) m (shaded: free)",
                   fontsize=10)
    ax_s.plot(P[:, 0], P[:, 2], color="0.6", linewidth=1.0, label=CARRIED_LABEL)
    for k, sl in enumerate(_runs(free)):
        ax_s.plot(P[sl, 0], P[sl, 2], color="tab:red", linewidth=2.0, label=FREE_LABEL if k == 0 else None)
        ax_s.plot([P[sl][0, 0]], [P[sl][0, 2]], "o", color="tab:red", ms=5)
    ax_s.invert_yaxis()  # NED: deeper is lower
    ax_s.set_xlabel("x (north) [m]")
    ax_s.set_ylabel("z (depth, down) [m]")
    ax_s.grid(True, alpha=0.3)
    ax_s.legend(loc="best", fontsize=8)
    ax_s.set_title("path in the north-depth plane (dot: where a free stretch starts)", fontsize=10)
    fig.suptitle(title)
    return fig


def plot_payload_path(rec: Record, scenario, path: Path) -> Path | None:
    fig = payload_figure(rec, f"{scenario.name}: payload at {scenario.payload.arm_name}'s end effector"
                         if getattr(scenario, "payload", None) is not None else f"{scenario.name}: payload")
    if fig is None:
        return None
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=110)
    return Path(path)
