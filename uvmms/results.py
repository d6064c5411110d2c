"""A run's results folder: signals.csv (names, SI units, rows written as the run goes),
metadata.json (what ran, with which files, settings and versions, how it ended), the
plots and summary.txt."""
from __future__ import annotations

import hashlib
import json
import platform
import time
from pathlib import Path

import numpy as np


def sha256(path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def versions() -> dict:
    out = {"python": platform.python_version()}
    for mod in ("numpy", "numba", "scipy", "fmpy", "pythonfmu", "matplotlib"):
        try:
            out[mod] = __import__(mod).__version__
        except Exception:
            out[mod] = None
    try:
        from importlib.metadata import version

        out["uvmms"] = version("uvmms")
    except Exception:
        out["uvmms"] = "0.1.0 (source tree)"
    return out


def run_folder(base: Path, scenario_name: str, approach: str) -> Path:
    stamp = time.strftime("%Y%m%d-%H%M%S")
    d = Path(base) / f"{scenario_name}-{approach}-{stamp}"
    n = 1
    while d.exists():
        n += 1
        d = Path(base) / f"{scenario_name}-{approach}-{stamp}-{n}"
    d.mkdir(parents=True)
    return d


def write_csv(path: Path, columns, units, data: np.ndarray) -> None:
    import csv

    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(columns)
        w.writerow(units)
        for row in data:
            w.writerow([repr(float(x)) for x in row])


def write_metadata(path: Path, meta: dict) -> None:
    def clean(o):
        if isinstance(o, dict):
            return {str(k): clean(v) for k, v in o.items()}
        if isinstance(o, (list, tuple)):
            return [clean(v) for v in o]
        if isinstance(o, np.ndarray):
            return clean(o.tolist())
        if isinstance(o, (np.floating, np.integer, np.bool_)):
            return o.item()
        if isinstance(o, Path):
            return str(o)
        return o

    Path(path).write_text(json.dumps(clean(meta), indent=2, sort_keys=True) + "\n")
