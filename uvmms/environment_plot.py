"""``tether_seabed.png``: the tether's shape (its nodes in the vertical plane, north and
depth, at a few times, the seabed drawn), its tension at both ends against time, and the
seabed's contact forces (normal force of each contact point, total; each arm's links'
total) against time, from the recorded signals (``tether.x_node_*``, ``tether.T_*``,
``seabed.f_n_*``, ``<arm>.f_n_*``). Part of
``plots.make_plots`` for a scenario with a ``tether`` or a ``seabed``."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .summary import Record


def environment_figure(rec: Record, scenario) -> Figure | None:
    te, sb = getattr(scenario, "tether", None), getattr(scenario, "seabed", None)
    has_t = te is not None and rec.has("tether.T_vehicle")
    has_s = sb is not None and rec.has("seabed.f_n_1")
    arms = [a for a in scenario.model.spec.arms if sb is not None and a.contacts is not None
            and rec.has(f"{a.name}.f_n_1")]  # with contact spheres on their links
    if not (has_t or has_s or arms):
        return None
    t = rec.t
    fig = Figure(figsize=(15, 5.0), layout="constrained")
    ax_shape, ax_T, ax_f = fig.subplots(1, 3)
    if has_t:
        n = te.model.n_segments + 1
        cols = [[f"tether.x_node_{i}_{c}" for i in range(n)] for c in (1, 3)]
        if all(rec.has(c) for c in cols[0] + cols[1]):
            X = np.column_stack([rec[c] for c in cols[0]])
            Z = np.column_stack([rec[c] for c in cols[1]])
            for j, i in enumerate(np.unique(np.linspace(0, len(t) - 1, 5).astype(int))):
                ax_shape.plot(X[i], Z[i], "-", linewidth=1.3, color=f"C{j}", label=f"t = {t[i]:.3g} s")
            ax_shape.plot(X[0, :1], Z[0, :1], "ks", ms=6, label="surface point")
        ax_T.plot(t, rec["tether.T_vehicle"], color="tab:blue", linewidth=1.3, label="at the vehicle |F|")
        ax_T.plot(t, rec["tether.T_anchor"], color="tab:orange", linewidth=1.1, label="at the surface point")
        ax_T.set_title(f"tether tension (peak at the vehicle {np.max(rec['tether.T_vehicle']):.3g} N)", fontsize=10)
    if sb is not None:
        xs = np.array(ax_shape.get_xlim()) if has_t else np.array([-1.0, 1.0])
        zb = [sb.seabed.depth_under(x, 0.0) for x in xs]
        ax_shape.fill_between(xs, zb, max(zb) + 0.5, color="tan", alpha=0.5, label="seabed")
    if has_s:
        k = len(sb.radii)
        F = np.column_stack([rec[f"seabed.f_n_{i}"] for i in range(1, k + 1)])
        for i in range(k):
            if np.any(F[:, i] > 0):
                ax_f.plot(t, F[:, i], linewidth=1.0, label=f"contact {i + 1}")
        ax_f.plot(t, F.sum(axis=1), color="k", linewidth=1.6, label="total normal force")
        ax_f.set_title(f"seabed contact (peak total {np.max(F.sum(axis=1)):.3g} N)", fontsize=10)
    for a in arms:
        Fa = np.column_stack([rec[f"{a.name}.f_n_{i}"] for i in range(1, len(a.contacts) + 1)])
        ax_f.plot(t, Fa.sum(axis=1), linestyle="--", linewidth=1.4, label=f"{a.name}'s links, total")
        if not has_s:
            ax_f.set_title(f"seabed contact on the links (peak total {np.max(Fa.sum(axis=1)):.3g} N)", fontsize=10)
    ax_shape.invert_yaxis()  # NED: deeper is lower
    ax_shape.set_xlabel("x (north) [m]")
    ax_shape.set_ylabel("z (depth, down) [m]")
    ax_shape.set_title("tether shape (vertical plane y = its nodes' y)", fontsize=10)
    for ax, yl in ((ax_T, "tension [N]"), (ax_f, "normal force [N]")):
        ax.set_xlabel("time [s]")
        ax.set_ylabel(yl)
    for ax in (ax_shape, ax_T, ax_f):
        ax.grid(True, alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="best", fontsize=8)
    fig.suptitle(f"{scenario.name}: tether and seabed", fontsize=11)
    return fig


def plot_environment(rec: Record, scenario, path: Path) -> Path | None:
    fig = environment_figure(rec, scenario)
    if fig is None:
        return None
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=110)
    return path
