"""Any recorded signals of one or more runs against time: ``uvmms plot``.

    path = plot_signals(["results/A", "results/B/signals.csv"], ["arm1.w_*", "vehicle.pitch"],
                        "out.svg")

Signals are chosen by glob patterns over the CSV's column names (``arm?.q_2``,
``*.w_[456]``). One panel per unit (from the CSV's unit row: the y axis says it), so
that N never shares an axis with rad/s; a colour per signal, a line style per run (runs
overlaid). PNG or SVG by the file name's suffix or ``fmt``.
"""
from __future__ import annotations

import fnmatch
import json
import re
from pathlib import Path

from .compare import ResultsFileError, read_results, run_csv

FORMATS = ("png", "svg")
_STYLES = ("-", "--", ":", "-.")
_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:gray",
           "tab:olive", "tab:cyan")


_STAMP = re.compile(r"-\d{8}-\d{6}(-\d+)?$")  # results.run_folder's time stamp (and its -N)


def _meta(path: Path) -> dict:
    try:
        m = json.loads((path.parent / "metadata.json").read_text()) if path.name == "signals.csv" else {}
    except (OSError, ValueError):
        return {}
    return m if isinstance(m, dict) else {}


def _labels(paths: list[Path], folder_names: bool = False) -> list[str]:
    """A short name per run: the scenario and the approach ("paper_6_5 (intermediate)"),
    with the algorithm and then the step where two runs would share a label; the folder's
    (or file's) name with ``folder_names`` or when nothing else tells them apart."""
    names = [p.parent.name if p.name == "signals.csv" else p.name for p in paths]
    if not folder_names:
        metas = [_meta(p) for p in paths]
        labels = []
        for n, m in zip(names, metas):
            base, approach = _STAMP.sub("", n), m.get("approach")
            if approach and base.endswith(f"-{approach}"):
                base = base[: -len(approach) - 1]
            labels.append(f"{base} ({approach})" if approach else base)
        for key in ("algorithm", "step_size"):
            if len(set(labels)) == len(labels):
                break
            labels = [f"{lab}, {m[key]}" if labels.count(lab) > 1 and key in m else lab for lab, m in zip(labels, metas)]
        if len(set(labels)) == len(labels):
            return labels
    return names if len(set(names)) == len(names) else [f"{i + 1}: {n}" for i, n in enumerate(names)]


def select(columns: list[str], patterns: list[str]) -> list[str]:
    """The columns (time excluded) matching any pattern, in the file's order."""
    return [c for c in columns[1:] if any(fnmatch.fnmatchcase(c, p) for p in patterns)]


def plot_signals(runs, patterns: list[str], out, fmt: str | None = None, *, t_from: float | None = None,
                 t_to: float | None = None, folder_names: bool = False) -> Path:
    """Draw the matching signals of every run into ``out`` (PNG or SVG) and return its path;
    ``t_from``/``t_to`` (s) the time window drawn (default: the whole run), ``folder_names``
    the run folders' names in the legend instead of scenario and approach. Raises
    ResultsFileError (a bad file) or ValueError (a pattern that matches nothing in any run,
    an unknown format, a window with no recorded row), each naming what was given."""
    out = Path(out)
    fmt = (fmt or out.suffix.lstrip(".") or "png").lower()
    if fmt not in FORMATS:
        raise ValueError(f"--format {fmt}: expected one of {', '.join(FORMATS)}")
    if out.suffix.lstrip(".").lower() != fmt:
        out = out.with_name(out.name + f".{fmt}")
    fig = signal_figure(runs, patterns, t_from=t_from, t_to=t_to, folder_names=folder_names)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, format=fmt, dpi=110)
    return out


def window_rows(data, t_from: float | None, t_to: float | None, what: str):
    """The rows of ``data`` (time in column 0) with t_from <= t <= t_to; ValueError naming
    the window and ``what`` when none is left or the window is empty."""
    import numpy as np
    lo = -np.inf if t_from is None else t_from
    hi = np.inf if t_to is None else t_to
    if lo > hi:
        raise ValueError(f"--from {t_from:g} is after --to {t_to:g}")
    sel = (data[:, 0] >= lo - 1e-9) & (data[:, 0] <= hi + 1e-9)
    if not sel.any():
        span = f"{data[0, 0]:g}..{data[-1, 0]:g} s" if len(data) else "no rows"
        raise ValueError(f"--from/--to {'' if t_from is None else f'{t_from:g}'}..{'' if t_to is None else f'{t_to:g}'} s: "
                         f"no recorded row of {what} in that window (it covers {span})")
    return data[sel]


def signal_figure(runs, patterns: list[str], *, t_from: float | None = None, t_to: float | None = None,
                  folder_names: bool = False):
    """The figure of plot_signals (a matplotlib Figure on an Agg canvas)."""
    import dataclasses

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    paths = [run_csv(r) for r in runs]
    results = [read_results(p) for p in paths]
    if t_from is not None or t_to is not None:
        results = [dataclasses.replace(r, data=window_rows(r.data, t_from, t_to, p)) for r, p in zip(results, paths)]
    chosen = [select(r.columns, patterns) for r in results]
    for pat in patterns:
        if not any(fnmatch.fnmatchcase(c, pat) for r in results for c in r.columns[1:]):
            some = ", ".join(results[0].columns[1:9])
            raise ValueError(f"--signal {pat!r}: matches no recorded signal of {', '.join(map(str, paths))} "
                             f"(signals are component.variable, e.g. {some} ...)")
    panels: dict[str, list[str]] = {}  # unit -> signals, in order of first appearance
    for r, cols in zip(results, chosen):
        unit = dict(zip(r.columns, r.units))
        for c in cols:
            names = panels.setdefault(unit[c] or "-", [])
            if c not in names:
                names.append(c)
    labels = _labels(paths, folder_names)
    fig = Figure(figsize=(12, 3.0 * len(panels) + 1.0), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(len(panels), 1, sharex=True, squeeze=False)[:, 0]
    for ax, (unit, names) in zip(axes, panels.items()):
        color = {n: _COLORS[i % len(_COLORS)] for i, n in enumerate(names)}
        for k, (r, lab) in enumerate(zip(results, labels)):
            units = dict(zip(r.columns, r.units))
            for n in names:
                if n in units and (units[n] or "-") == unit:
                    ax.plot(r.data[:, 0], r.data[:, r.columns.index(n)], color=color[n],
                            linestyle=_STYLES[k % len(_STYLES)], linewidth=1.2,
                            label=n if len(results) == 1 else f"{n} ({lab})")
        ax.set_ylabel(f"[{unit}]")
        ax.set_title(", ".join(names) if len(names) <= 6 else f"{len(names)} signals in {unit}", fontsize=10)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), fontsize=8, borderaxespad=0.0)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(" vs ".join(labels) if len(labels) <= 3 else f"{len(labels)} runs overlaid (line style per run)")
    return fig


__all__ = ["plot_signals", "signal_figure", "select", "window_rows", "FORMATS", "ResultsFileError"]
