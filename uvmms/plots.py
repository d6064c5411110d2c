"""Figures of a scenario record, after the paper's Figures 13-16 (PNG, matplotlib Agg).

    paths = make_plots(columns, units, data, scenario, "out/paper_6_5")

writes, as far as the record and the scenario have them:

``vehicle_pose.png``  x, y, z [m] and roll, pitch, yaw [deg] against their references
                      (dashed; only for the DOF the vehicle controller controls).
``joints.png``        one panel per joint index (q1, q2, q3), the arms as lines, the joint
                      references dashed (for a task-space arm: the IK's output); revolute
                      joints in deg, prismatic ones in m (on a second axis where both
                      share a panel), titled by kind.
``reactions.png``     norms of the reaction force [N] and moment [N m] of every arm on the
                      vehicle (at the arm's attachment point).
``reaction_components.png``  the same reactions by component (f_x, f_y, f_z; n_x, n_y,
                      n_z in the attachment axes), one row per arm.
``path_3d.png``       for a spiral (the vehicle's x and y references both non-constant): the
                      vehicle's 3-D path with its reference, depth increasing downward,
                      and a top view.
``thrusters.png``     thruster forces [N] (when recorded), split into horizontal and
                      vertical thrusters by the thruster matrix.
``payload_path.png``  a payload's position and path, free stretches apart (``payload_plot``).
``flow.png``          with a ``flow``: wave elevation and flow at the vehicle and the end effectors (``flow_plot``).
``tether_seabed.png`` the tether's shape and tension, the seabed's contact forces (``environment_plot``).

Shaded bands mark the windows in which the arms (orange) or the vehicle reference (blue)
move, each tagged with a number (tags staggered over three heights) that the legend below
the figure explains (what moves, from when to when); bands covering the whole run are not
drawn. The figures are drawn with
``matplotlib.figure.Figure`` on an Agg canvas: no pyplot state, no backend switching.
"""
from __future__ import annotations

import gc
import math
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from .environment_plot import plot_environment
from .flow_plot import plot_flow
from .payload_plot import plot_payload_path
from .summary import (ANGLE_DOFS, VEHICLE_DOFS, Record, active_windows, arm_motion_windows, wrap)

__all__ = ["make_plots"]

_DPI = 110
_ARM_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:gray")
_ARM_BAND = "#f5c27a"
_VEH_BAND = "#9ecae1"
_REF_KW = dict(color="black", linestyle="--", linewidth=1.2)


_THIN_BINS = 2000  # a line of more than 4 points per bin is drawn from each bin's first, last, min and max


def _keep(*ys) -> np.ndarray | None:
    """Indices of the points a long line is drawn from (None: all; lines of at most
    4 * _THIN_BINS points, every paper scenario's, are drawn whole): its samples cut into
    _THIN_BINS bins, and of each bin the first and last point, the min and max of every
    y (and its first NaN, a gap). At a figure's width (~1,400 px, fewer than the bins)
    this draws the same envelope, every peak included, from at most ~8,000 points a line,
    so a long run's figures take the same memory as a short one's."""
    n = len(ys[0])
    if n <= 4 * _THIN_BINS:
        return None
    s = -(-n // _THIN_BINS)
    b = -(-n // s)
    base = np.arange(b) * s
    idx = [base, np.minimum(base + s - 1, n - 1)]
    for y in ys:
        a = np.empty(b * s)
        a[:n] = y
        a[n:] = y[-1]  # (the last bin's padding: never before the real last point)
        a = a.reshape(b, s)
        nan = np.isnan(a)
        idx += [base + np.argmin(np.where(nan, np.inf, a), axis=1), base + np.argmax(np.where(nan, -np.inf, a), axis=1)]
        has = nan.any(axis=1)
        idx.append((base + np.argmax(nan, axis=1))[has])
    return np.unique(np.minimum(np.concatenate(idx), n - 1))


def _thin(t: np.ndarray, *ys: np.ndarray):
    """(t, y, ...) of a time series, thinned by _keep over the ys."""
    k = _keep(*ys)
    return (t, *ys) if k is None else (t[k], *(y[k] for y in ys))


def _thin_path(*xs: np.ndarray):
    """The coordinates of a path (x, y[, z]), thinned by _keep over all of them."""
    k = _keep(*xs)
    return xs if k is None else tuple(x[k] for x in xs)


def _break_wraps(t: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Insert NaN where a wrapped angle jumps by more than pi, so the line is not drawn
    across the plot."""
    if len(a) < 2:
        return t, a
    jumps = np.nonzero(np.abs(np.diff(a)) > math.pi)[0]
    if not len(jumps):
        return t, a
    return np.insert(t, jumps + 1, np.nan), np.insert(a, jumps + 1, np.nan)


def _bands(rec: Record, scenario):
    """[(start, end, colour, label)] of arm-motion and vehicle-reference windows inside the
    record (whole-run windows dropped: they carry no information)."""
    t0, t1 = rec.t0, rec.t1
    out = []
    span = t1 - t0

    def keep(a, b):
        return span > 0 and (b - a) < 0.999 * span

    for w in arm_motion_windows(scenario, t0, t1):
        if keep(w["start"], w["end"]):
            out.append((w["start"], w["end"], _ARM_BAND, w["label"]))
    vc = scenario.vehicle_controller
    if vc.enabled:
        wins: dict[tuple[float, float], list[str]] = {}
        for d, on in zip(VEHICLE_DOFS, np.asarray(vc.dof_mask, bool)):
            if on:
                for w in active_windows(scenario.vehicle_reference[d], t0, t1):
                    wins.setdefault(w, []).append(d)
        for (a, b), dofs in sorted(wins.items()):
            if keep(a, b):
                out.append((a, b, _VEH_BAND, "vehicle: " + ", ".join(dofs)))
    from .payload_plot import payload_events

    out += [(te, te, "k", label) for te, label in payload_events(rec)]  # a pick-up, a release: a line
    return out


def _shade(ax, bands, annotate: bool = False) -> None:
    """Shade the windows; with ``annotate``, tag each band with its number (the legend
    says what moves in it). Tags of neighbouring bands are staggered over three heights,
    so that even narrow windows side by side do not overprint each other."""
    for i, (a, b, c, label) in enumerate(bands):
        ax.axvspan(a, b, color=c, alpha=0.25, linewidth=0, zorder=0)
        for edge in (a, b):  # windows side by side stay apart
            ax.axvline(edge, color=c, linewidth=0.8, alpha=0.9, zorder=0)
        if annotate:
            ax.text(0.5 * (a + b), 0.03 + 0.09 * (i % 3), str(i + 1), transform=ax.get_xaxis_transform(),
                    ha="center", va="bottom", fontsize=8, color="0.2", clip_on=True, fontweight="bold",
                    bbox=dict(boxstyle="round,pad=0.2", facecolor="white", edgecolor=c, alpha=0.9))


def _band_handles(bands) -> list:
    """One legend entry per window: its number, what moves, its time span."""
    return [Patch(facecolor=c, alpha=0.4, label=f"{i + 1}: {label} ({a:g}-{b:g} s)" if b > a
                  else f"{i + 1}: {label} (t = {a:g} s)")  # an event (a payload's pick-up, release): an instant
            for i, (a, b, c, label) in enumerate(bands)]


def _band_legend(fig: Figure, handles: list, bands) -> None:
    """The lines' and windows' legend below the panels, in as many columns as fit."""
    if handles:
        ncol = max(1, min(len(handles), 4 if len(bands) > 2 else len(handles)))
        fig.legend(handles=handles, loc="outside lower center", ncol=ncol, fontsize=8.5)


def _save(fig: Figure, path: Path) -> Path:
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=_DPI)
    return path


def _title(scenario, what: str) -> str:
    return f"{scenario.name}: {what}"


def _controlled(scenario) -> set[str]:
    vc = scenario.vehicle_controller
    return {d for d, on in zip(VEHICLE_DOFS, np.asarray(vc.dof_mask, bool)) if on} if vc.enabled else set()


# ------------------------------------------------------------------------ (a) vehicle pose
def _plot_vehicle_pose(rec: Record, scenario, bands, path: Path) -> Path | None:
    if not any(rec.has_vehicle(d) for d in VEHICLE_DOFS):
        return None
    fig = Figure(figsize=(12, 8.5), layout="constrained")
    axes = fig.subplots(3, 2, sharex=True)
    ctrl = _controlled(scenario)
    t = rec.t
    labels = {"x": "x (north)", "y": "y (east)", "z": "z (depth, down)"}
    for i, d in enumerate(VEHICLE_DOFS):
        ax = axes[i % 3, i // 3]
        _shade(ax, bands, annotate=(i % 3 == 0))
        ang = d in ANGLE_DOFS
        if not rec.has_vehicle(d):
            ax.text(0.5, 0.5, f"{d} not recorded", transform=ax.transAxes, ha="center", va="center")
            ax.set_title(d, fontsize=10)
            ax.set_yticks([])
            continue
        v = rec.vehicle(d)
        r = rec.vehicle_reference(d, scenario) if d in ctrl else None
        if ang:
            tv, vv = _break_wraps(*_thin(t, np.degrees(wrap(v))))
            ax.plot(tv, vv, color="tab:blue", linewidth=1.4, label="vehicle")
            if r is not None:
                tr, rr = _break_wraps(*_thin(t, np.degrees(wrap(r))))
                ax.plot(tr, rr, label="reference", **_REF_KW)
            ax.set_ylabel(f"{d} [deg]")
        else:
            big = max(float(np.max(np.abs(v))), float(np.max(np.abs(r))) if r is not None else 0.0)
            k, unit = (1.0, "m") if big >= 0.05 else (1e3, "mm")  # small motions in mm: no 1e-5 offsets
            ax.plot(*_thin(t, k * v), color="tab:blue", linewidth=1.4, label="vehicle")
            if r is not None:
                ax.plot(*_thin(t, k * r), label="reference", **_REF_KW)
            ax.set_ylabel(f"{labels[d]} [{unit}]")
        state = "controlled" if d in ctrl else "not controlled"
        ax.set_title(f"{d} ({state})", fontsize=10)
        ax.grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    handles = [Line2D([], [], color="tab:blue", linewidth=1.4, label="vehicle")]
    if ctrl:
        handles.append(Line2D([], [], label="reference (controlled DOF only)", **_REF_KW))
    handles += _band_handles(bands)
    _band_legend(fig, handles, bands)
    fig.suptitle(_title(scenario, "vehicle position (world NED) and attitude (ZYX Euler) vs reference (dashed)"))
    return _save(fig, path)


# ------------------------------------------------------------------------ (b) joints
def _arm_joint_count(rec: Record, arm: str) -> int:
    n = 0
    while rec.has(f"{arm}.q_{n + 1}"):
        n += 1
    return n


_JOINT_KIND = {"rad": ("revolute", "deg", np.degrees), "m": ("prismatic", "m", lambda x: x)}


def _joint_kind(unit: str):
    """(kind, unit shown, scale) of a joint coordinate by its unit: angles in deg."""
    return _JOINT_KIND.get(unit, (unit, unit, lambda x: x))


def _plot_joints(rec: Record, scenario, bands, path: Path) -> Path | None:
    arms = [a for a in scenario.arms if _arm_joint_count(rec, a.name)]
    if not arms:
        return None
    nj = max(_arm_joint_count(rec, a.name) for a in arms)
    fig = Figure(figsize=(12, 2.9 * nj + 0.8 + 0.25 * len(bands)), layout="constrained")
    axes = np.atleast_1d(fig.subplots(nj, 1, sharex=True))
    t = rec.t
    kinds_seen: dict[str, str] = {}
    for l in range(nj):
        ax = axes[l]
        _shade(ax, bands, annotate=(l == 0))
        names = [(k, a, f"{a.name}.q_{l + 1}") for k, a in enumerate(arms) if rec.has(f"{a.name}.q_{l + 1}")]
        units = list(dict.fromkeys(rec.unit(n) for _, _, n in names))
        # one axis per unit kind: the first on the left, a second (prismatic next to revolute) on the right
        axis_of = {units[0]: ax}
        if len(units) > 1:
            axis_of[units[1]] = ax.twinx()
        refs = []
        for k, a, name in names:
            unit = rec.unit(name)
            kind, shown, scale = _joint_kind(unit)
            kinds_seen[kind] = shown
            target = axis_of.get(unit, ax)
            c = _ARM_COLORS[k % len(_ARM_COLORS)]
            target.plot(*_thin(t, scale(rec[name])), color=c, linewidth=1.3, label=f"{a.name} ({a.mode}, {kind})")
            r = rec.joint_reference(a, l)
            if r is not None:
                refs.append((a.name, c, scale(r), target))
        # arms sharing a reference share one dashed line (black when several share it)
        groups: list[list] = []
        for n, c, r, target in refs:
            for g in groups:
                if g[3] is target and np.allclose(g[2], r, atol=1e-9):
                    g[0].append(n)
                    break
            else:
                groups.append([[n], c, r, target])
        for names_, c, r, target in groups:
            if len(names_) > 1:
                target.plot(*_thin(t, r), label=f"reference ({', '.join(names_)})", **_REF_KW)
            else:
                target.plot(*_thin(t, r), color=c, linestyle="--", linewidth=1.1, label=f"{names_[0]} reference")
        parts = []
        for u, axis in axis_of.items():
            kind, shown, _ = _joint_kind(u)
            axis.set_ylabel(f"q{l + 1} {kind} [{shown}]")
            parts.append(f"{kind} [{shown}]" + ("" if len(axis_of) == 1 else
                                                (" left" if axis is ax else " right")))
        ax.set_title(f"joint {l + 1} of every arm: " + ", ".join(parts)
                     + ("" if refs else " (no reference: passive)"), fontsize=10)
        ax.grid(True, alpha=0.3)
        lines = [h for axis in axis_of.values() for h in axis.get_legend_handles_labels()[0]]
        # legends beside the panels: the lines fill the whole width
        ax.legend(handles=lines, loc="upper left", bbox_to_anchor=(1.09 if len(axis_of) > 1 else 1.005, 1.0),
                  fontsize=8, borderaxespad=0.0)
    axes[-1].set_xlabel("time [s]")
    _band_legend(fig, _band_handles(bands), bands)
    if set(kinds_seen) == {"revolute"}:
        what = "joint angles of the arms [deg]"
    elif set(kinds_seen) == {"prismatic"}:
        what = "joint displacements of the arms [m]"
    else:
        what = "joint positions of the arms (" + ", ".join(f"{k} in {u}" for k, u in kinds_seen.items()) + ")"
    fig.suptitle(_title(scenario, what + (" vs reference (dashed)" if any(
        a.control.controlled for a in arms) else " (passive arms)")))
    return _save(fig, path)


# ------------------------------------------------------------------------ (c) reactions
def _robust_top(t: np.ndarray, values: list[np.ndarray]) -> tuple[float, float, float]:
    """(upper y limit, true peak, time of the peak). A start-up spike (in the first 2 % of
    the run) more than 3 times the later peak is clipped, so it does not flatten the rest."""
    allv = np.max(np.column_stack(values), axis=1) if values and len(t) else np.zeros(1)
    if not len(t):
        return 1.0, 0.0, 0.0
    i = int(np.argmax(allv))
    peak, t_peak = float(allv[i]), float(t[i])
    later = allv[t > t[0] + 0.02 * (t[-1] - t[0])]
    top = peak * 1.05
    if later.size and 0 < later.max() and peak > 3.0 * later.max():
        top = float(later.max()) * 1.1
    return (top if top > 0 else 1.0), peak, t_peak


def _plot_reactions(rec: Record, scenario, bands, path: Path) -> Path | None:
    arms = [a for a in scenario.arms if all(rec.has(f"{a.name}.w_{i}") for i in range(1, 7))]
    if not arms:
        return None
    fig = Figure(figsize=(12, 7), layout="constrained")
    ax_f, ax_n = fig.subplots(2, 1, sharex=True)
    t = rec.t
    fs, ns = [], []
    for k, a in enumerate(arms):
        c = _ARM_COLORS[k % len(_ARM_COLORS)]
        n = np.linalg.norm(np.column_stack([rec[f"{a.name}.w_{i}"] for i in (1, 2, 3)]), axis=1)
        f = np.linalg.norm(np.column_stack([rec[f"{a.name}.w_{i}"] for i in (4, 5, 6)]), axis=1)
        fs.append(f)
        ns.append(n)
        ax_f.plot(*_thin(t, f), color=c, linewidth=1.2, label=a.name)
        ax_n.plot(*_thin(t, n), color=c, linewidth=1.2, label=a.name)
    for ax, vals, what, unit in ((ax_f, fs, "force", "N"), (ax_n, ns, "moment", "N m")):
        _shade(ax, bands, annotate=(ax is ax_f))
        top, peak, tp = _robust_top(t, vals)
        ax.set_ylim(0, top)
        title = f"|{what}| of each arm on the vehicle, at its attachment point"
        if peak > top:
            title += f"  (axis clipped: start-up peak {peak:.3g} {unit} at t = {tp:.3g} s)"
        ax.set_title(title, fontsize=10)
        ax.set_ylabel(f"|{'f' if what == 'force' else 'n'}| [{unit}]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8, ncol=len(arms))
    ax_n.set_xlabel("time [s]")
    _band_legend(fig, _band_handles(bands), bands)
    fig.suptitle(_title(scenario, "reaction force and moment of the arms on the vehicle (norms)"))
    return _save(fig, path)


def _plot_reaction_components(rec: Record, scenario, bands, path: Path) -> Path | None:
    """Components of each arm's reaction on the vehicle, at its attachment point in the
    attachment axes: one row per arm, force (N) left, moment (N m) right."""
    arms = [a for a in scenario.arms if all(rec.has(f"{a.name}.w_{i}") for i in range(1, 7))]
    if not arms:
        return None
    fig = Figure(figsize=(13, 2.3 * len(arms) + 1.2 + 0.25 * len(bands)), layout="constrained")
    axes = np.atleast_2d(fig.subplots(len(arms), 2, sharex=True))
    t = rec.t
    comp_colors = ("tab:red", "tab:green", "tab:blue")
    for col, (what, idx, sym) in enumerate((("force", (4, 5, 6), "f"), ("moment", (1, 2, 3), "n"))):
        vals = [np.abs(rec[f"{a.name}.w_{i}"]) for a in arms for i in idx]
        top, peak, tp = _robust_top(t, vals)
        unit = rec.unit(f"{arms[0].name}.w_{idx[0]}")
        for r, a in enumerate(arms):
            ax = axes[r, col]
            _shade(ax, bands, annotate=(r == 0))
            for c, i, axis in zip(comp_colors, idx, "xyz"):
                ax.plot(*_thin(t, rec[f"{a.name}.w_{i}"]), color=c, linewidth=1.0, label=f"{sym}_{axis} (w_{i})")
            ax.set_ylim(-top, top)
            ax.set_ylabel(f"{a.name} {sym} [{unit}]")
            ax.grid(True, alpha=0.3)
            ax.legend(loc="upper right", fontsize=7.5, ncol=3)
        clip = f"  (axis clipped: start-up peak {peak:.3g} {unit} at t = {tp:.3g} s)" if peak > top else ""
        axes[0, col].set_title(f"{what} components [{unit}]{clip}", fontsize=10)
        axes[-1, col].set_xlabel("time [s]")
    _band_legend(fig, _band_handles(bands), bands)
    fig.suptitle(_title(scenario, "reaction of each arm on the vehicle: components at its attachment point "
                                  "(attachment axes)"))
    return _save(fig, path)


# ------------------------------------------------------------------------ (d) 3-D path
def _has_spiral(rec: Record, scenario) -> bool:
    """The vehicle's x and y references are non-constant at the same time (a curved path
    in the horizontal plane, as the spiral of 6.6; 6.4's separate surge and sway windows
    are not), and the position is recorded."""
    if not all(rec.has_vehicle(d) for d in ("x", "y", "z")):
        return False
    if len(rec.t) < 2:
        return False
    wx = active_windows(scenario.vehicle_reference["x"], rec.t0, rec.t1)
    wy = active_windows(scenario.vehicle_reference["y"], rec.t0, rec.t1)
    return any(min(b1, b2) - max(a1, a2) > 0 for a1, b1 in wx for a2, b2 in wy)


def _plot_path_3d(rec: Record, scenario, path: Path) -> Path:
    fig = Figure(figsize=(13, 6.2), layout="constrained")
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    top = fig.add_subplot(1, 2, 2)
    x, y, z = rec.vehicle("x"), rec.vehicle("y"), rec.vehicle("z")
    rx, ry, rz = (rec.vehicle_reference(d, scenario) for d in ("x", "y", "z"))
    ax.plot(*_thin_path(x, y, z), color="tab:blue", linewidth=1.8, label="vehicle")
    ax.plot(*_thin_path(rx, ry, rz), label="reference", **_REF_KW)
    ax.scatter([x[0]], [y[0]], [z[0]], color="tab:green", s=40, label=f"start (t = {rec.t0:g} s)")
    ax.scatter([x[-1]], [y[-1]], [z[-1]], color="tab:red", s=40, label=f"end (t = {rec.t1:g} s)")
    task = [a for a in scenario.arms if a.control.task_space and rec.has(f"{a.name}.p_ee_1")]
    for a in task:
        ax.plot(*_thin_path(rec[f"{a.name}.p_ee_1"], rec[f"{a.name}.p_ee_2"], rec[f"{a.name}.p_ee_3"]), color="tab:orange",
                linewidth=0.8, alpha=0.8, label=f"{a.name} end effector (task arm)")
    ax.invert_zaxis()  # NED: depth grows downward
    ax.set_xlabel("x (north) [m]")
    ax.set_ylabel("y (east) [m]")
    ax.set_zlabel("z (depth, down) [m]")
    ax.set_title("3-D path (z axis inverted: deeper is lower)", fontsize=10)
    ax.legend(loc="upper left", fontsize=8)
    top.plot(*_thin_path(y, x), color="tab:blue", linewidth=1.8, label="vehicle")
    top.plot(*_thin_path(ry, rx), label="reference", **_REF_KW)
    top.plot([y[0]], [x[0]], "o", color="tab:green", label="start")
    top.plot([y[-1]], [x[-1]], "o", color="tab:red", label="end")
    top.set_xlabel("y (east) [m]")
    top.set_ylabel("x (north) [m]")
    top.set_aspect("equal", adjustable="datalim")
    top.grid(True, alpha=0.3)
    top.set_title("top view (north up)", fontsize=10)
    top.legend(loc="upper right", fontsize=8)
    fig.suptitle(_title(scenario, "vehicle path vs spiral reference (dashed)"))
    return _save(fig, path)


# ------------------------------------------------------------------------ (e) thrusters
def _plot_thrusters(rec: Record, scenario, bands, path: Path) -> Path | None:
    n = 0
    while rec.has(f"vehicle.u_{n + 1}"):
        n += 1
    if not n:
        return None
    T = np.asarray(getattr(scenario.model, "thruster_matrix", np.zeros((6, 0))), float)
    if T.shape == (6, n):
        vertical = [j for j in range(n) if abs(T[2, j]) > np.hypot(T[0, j], T[1, j])]
    else:
        vertical = []
    groups = [("horizontal thrusters", [j for j in range(n) if j not in vertical]), ("vertical thrusters", vertical)]
    groups = [g for g in groups if g[1]] if vertical else [("thrusters", list(range(n)))]
    fig = Figure(figsize=(12, 3.3 * len(groups) + 0.8), layout="constrained")
    axes = np.atleast_1d(fig.subplots(len(groups), 1, sharex=True))
    t = rec.t
    unit = rec.unit("vehicle.u_1")
    peak = 0.0
    for ax, (what, js) in zip(axes, groups):
        _shade(ax, bands, annotate=(ax is axes[0]))
        vals = []
        for j in js:
            u = rec[f"vehicle.u_{j + 1}"]
            vals.append(np.abs(u))
            ax.plot(*_thin(t, u), linewidth=1.1, color=_ARM_COLORS[j % len(_ARM_COLORS)], label=f"u{j + 1}")
        top, pk, tp = _robust_top(t, vals)
        peak = max(peak, pk)
        ax.set_ylim(-top, top)
        title = what + (f"  (axis clipped: start-up peak {pk:.3g} {unit} at t = {tp:.3g} s)" if pk > top else "")
        ax.set_title(title, fontsize=10)
        ax.set_ylabel(f"thrust [{unit}]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8, ncol=len(js))
    axes[-1].set_xlabel("time [s]")
    _band_legend(fig, _band_handles(bands), bands)
    fig.suptitle(_title(scenario, f"thruster forces (peak |u| = {peak:.3g} {unit})"))
    return _save(fig, path)


# ------------------------------------------------------------------------ entry point
def make_plots(columns, units, data, scenario, out_dir) -> list[Path]:
    """Write the figures of one record into ``out_dir`` (created) and return their paths,
    in the order vehicle_pose, joints, reactions, reaction_components, path_3d, thrusters,
    payload_path (those that apply). ``data``: the (N, len(columns)) rows, or a
    ``summary.Record`` of them (e.g. ``column_store.StoredRecord``, which reads a column
    from a file when a figure needs it)."""
    rec = data if isinstance(data, Record) else Record(columns, units, data)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    bands = _bands(rec, scenario)
    figures = [
        lambda: _plot_vehicle_pose(rec, scenario, bands, out / "vehicle_pose.png"),
        lambda: _plot_joints(rec, scenario, bands, out / "joints.png"),
        lambda: _plot_reactions(rec, scenario, bands, out / "reactions.png"),
        lambda: _plot_reaction_components(rec, scenario, bands, out / "reaction_components.png"),
        lambda: _plot_path_3d(rec, scenario, out / "path_3d.png") if _has_spiral(rec, scenario) else None,
        lambda: _plot_thrusters(rec, scenario, bands, out / "thrusters.png"),
        lambda: plot_payload_path(rec, scenario, out / "payload_path.png"),
        lambda: plot_flow(rec, scenario, out / "flow.png"),
        lambda: plot_environment(rec, scenario, out / "tether_seabed.png"),
    ]
    paths = []
    for draw in figures:
        paths.append(draw())
        gc.collect()  # a figure is a cycle of references: freed now, before the next one is drawn
    return [p for p in paths if p is not None]
