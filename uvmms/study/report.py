"""What a study shows besides its table: per metric, its statistics (percentiles over the
completed runs) in ``report.txt``; plots (metric against each parameter, a heatmap for a
2-D grid, histograms with percentiles for sampled studies); and, when the study was
sampled for it, first-order and total Sobol indices (``sobol.csv``, ``sobol_<metric>.png``)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .output import writing

PERCENTILES = (5, 50, 95)


def _values(rows, name):
    return np.array([r["metrics"].get(name, math.nan) if r["status"] == "completed" else math.nan for r in rows], float)


def _numeric(rows, name):
    try:
        return np.array([float(r["params"][name]) for r in rows])
    except (TypeError, ValueError):
        return None


def statistics(rows, name) -> dict:
    v = _values(rows, name)
    v = v[np.isfinite(v)]
    if not v.size:
        return {"n": 0}
    return {"n": int(v.size), "mean": float(v.mean()), "std": float(v.std(ddof=1)) if v.size > 1 else 0.0,
            "min": float(v.min()), "max": float(v.max()),
            **{f"p{q}": float(np.percentile(v, q)) for q in PERCENTILES}}


def sobol_table(study, rows) -> list[dict]:
    """One row per (metric, parameter): S1, ST and their confidence half-widths."""
    from .sobol import sobol_indices

    d = len(study.parameters)
    out = []
    by_run = {r["run"]: r for r in rows}
    for m in study.metrics:
        y = [by_run[i]["metrics"][m.name] if i in by_run and by_run[i]["status"] == "completed" else math.nan
             for i in range(len(study.runs))]
        res = sobol_indices(y, d, seed=study.seed)
        for i, p in enumerate(study.parameters):
            out.append({"metric": m.name, "parameter": p.name, "S1": float(res["S1"][i]), "ST": float(res["ST"][i]),
                        "S1_conf": float(res["S1_conf"][i]), "ST_conf": float(res["ST_conf"][i]),
                        "base_points": res["n"]})
    return out


def write_report(study, rows, out: Path, *, plots: bool = True) -> list[Path]:
    out = Path(out)
    files = []
    done = sum(r["status"] == "completed" for r in rows)
    lines = [f"study {study.name}: {len(study.runs)} runs, {done} completed, "
             f"{sum(r['status'] == 'failed' for r in rows)} failed, {len(study.runs) - len(rows)} not run",
             f"{'metric':24s} {'n':>5s} {'mean':>12s} {'std':>12s} {'min':>12s} "
             + " ".join(f"{f'p{q}':>12s}" for q in PERCENTILES) + f" {'max':>12s}"]
    for m in study.metrics:
        s = statistics(rows, m.name)
        if s["n"]:
            lines.append(f"{(m.name + (f' [{m.unit}]' if m.unit else '')):24s} {s['n']:5d} {s['mean']:12.5g} {s['std']:12.5g} {s['min']:12.5g} "
                         + " ".join(f"{s[f'p{q}']:12.5g}" for q in PERCENTILES) + f" {s['max']:12.5g}")
        else:
            lines.append(f"{m.name:24s}     0   (no completed run)")
    sob = sobol_table(study, rows) if study.sobol_indices else []
    if sob:
        import csv

        lines += ["", f"Sobol indices ({sob[0]['base_points']} base points; +- 95 % bootstrap):"]
        lines += [f"  {r['metric']:22s} {r['parameter']:18s} S1 {r['S1']:7.3f} +- {r['S1_conf']:.3f}   "
                  f"ST {r['ST']:7.3f} +- {r['ST_conf']:.3f}" for r in sob]
        p = out / "sobol.csv"
        with writing(p), open(p, "w", newline="") as fh:
            w = csv.DictWriter(fh, list(sob[0]))
            w.writeheader()
            w.writerows(sob)
        files.append(p)
    p = out / "report.txt"
    with writing(p):
        p.write_text("\n".join(lines) + "\n")
    files.append(p)
    if plots and done:
        try:
            files += _plots(study, rows, out, sob)
        except ImportError:  # plots need matplotlib
            pass
    return files


def _plots(study, rows, out: Path, sob) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = []
    grid, sampled = study.grid_parameters, study.sampled_parameters

    def label(x) -> str:
        return f"{x.name} [{x.unit}]" if getattr(x, "unit", "") else x.name

    def save(fig, name):
        p = out / name
        if p.parent != out or name.startswith("."):  # names are checked when the study is read: a bug
            raise ValueError(f"plot name {name!r} is not a file name in {out}")
        fig.tight_layout()
        try:
            with writing(p):
                fig.savefig(p, dpi=120)
        finally:
            plt.close(fig)
        files.append(p)

    for m in study.metrics:
        y = _values(rows, m.name)
        ok = np.isfinite(y)
        if not ok.any():
            continue
        params = [p for p in study.parameters if _numeric(rows, p.name) is not None]
        if params:
            fig, axes = plt.subplots(1, len(params), figsize=(5.0 * len(params), 4.2), squeeze=False)
            for ax, p in zip(axes[0], params):
                x = _numeric(rows, p.name)
                if len(study.parameters) == 1 and p.values is not None:
                    order = np.argsort(x)
                    ax.plot(x[order], y[order], "o-")
                else:
                    ax.scatter(x[ok], y[ok], s=12)
                ax.set_xlabel(label(p))
                ax.set_ylabel(label(m))
                ax.grid(alpha=0.3)
            save(fig, f"{m.name}_vs_parameters.png")
        if len(grid) == 2 and not sampled:
            xs, ys = list(grid[0].values), list(grid[1].values)
            z = np.full((len(ys), len(xs)), np.nan)
            for r, v in zip(rows, y):
                z[ys.index(r["params"][grid[1].name]), xs.index(r["params"][grid[0].name])] = v
            fig, ax = plt.subplots(figsize=(6.5, 5))
            im = ax.imshow(z, origin="lower", aspect="auto", cmap="viridis")
            ax.set_xticks(range(len(xs)), [f"{v:.6g}" if isinstance(v, float) else str(v) for v in xs])
            ax.set_yticks(range(len(ys)), [f"{v:.6g}" if isinstance(v, float) else str(v) for v in ys])
            ax.set_xlabel(label(grid[0]))
            ax.set_ylabel(label(grid[1]))
            fig.colorbar(im, label=label(m))
            save(fig, f"{m.name}_heatmap.png")
        if sampled:
            fig, ax = plt.subplots(figsize=(6.5, 4.2))
            ax.hist(y[ok], bins=max(5, min(40, int(np.sqrt(ok.sum())) * 2)), color="0.6")
            for q in PERCENTILES:
                v = np.percentile(y[ok], q)
                ax.axvline(v, color="C3", ls="--" if q != 50 else "-")
                ax.text(v, ax.get_ylim()[1] * 0.95, f" p{q}", color="C3", va="top", fontsize=8)
            ax.set_xlabel(label(m))
            ax.set_ylabel("runs")
            save(fig, f"{m.name}_histogram.png")
    for m in study.metrics:
        rs = [r for r in sob if r["metric"] == m.name]
        if not rs or not all(np.isfinite([r["S1"] for r in rs])):
            continue
        fig, ax = plt.subplots(figsize=(1.5 * len(rs) + 3, 4.2))
        x = np.arange(len(rs))
        ax.bar(x - 0.2, [r["S1"] for r in rs], 0.4, yerr=[r["S1_conf"] for r in rs], label="first order")
        ax.bar(x + 0.2, [r["ST"] for r in rs], 0.4, yerr=[r["ST_conf"] for r in rs], label="total")
        ax.set_xticks(x, [r["parameter"] for r in rs])
        ax.set_ylabel(f"Sobol index of {m.name}")
        ax.legend()
        save(fig, f"sobol_{m.name}.png")
    return files
