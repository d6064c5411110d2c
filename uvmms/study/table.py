"""The results table of a study: one row per run (parameters, metrics, status, message,
wall time, seed, input hashes), as ``results.csv`` (numbers written with repr: read back
bit for bit) and ``results.parquet`` (pyarrow)."""
from __future__ import annotations

import contextlib
import csv
import math
import os
from pathlib import Path

from .output import writing

HASHES = ("input_sha256", "system_sha256", "scenario_sha256")
FIXED_COLUMNS = ("run", "status", "wall_time_s", "cpu_time_s", "last_time", "seed", *HASHES, "host", "worker",
                 "message")


def columns(study) -> list[str]:
    return (["run", "status"] + [p.name for p in study.parameters] + [m.name for m in study.metrics]
            + ["wall_time_s", "cpu_time_s", "last_time", "seed", *HASHES, "host", "worker", "message"])


def flatten(study, row: dict) -> dict:
    """A stored row as one line of the table."""
    out = {"run": row["run"], "status": row["status"], **row["params"], **row["metrics"],
           "wall_time_s": row.get("wall_time_s"), "cpu_time_s": row.get("cpu_time_s"), "last_time": row.get("last_time"), "seed": row["seed"],
           **{h: row[h] for h in HASHES}, "host": row.get("host", ""),
           "worker": row.get("worker")}
    msg = row.get("message", "")
    probs = row.get("metric_problems") or {}
    if probs:
        msg = "; ".join([msg] * bool(msg) + [f"{k}: {v}" for k, v in probs.items()])
    out["message"] = msg
    return out


def _cell(v) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v)
    return str(v)


@contextlib.contextmanager
def _removed_on_error(tmp: Path):
    """A temporary file that is not renamed into place is removed (a full disk keeps no half table)."""
    try:
        yield
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def write_tables(study, rows: list[dict], out: Path) -> list[Path]:
    """results.csv and results.parquet (when pyarrow is there), each written whole under a
    temporary name and renamed. Returns the files written."""
    from fmus.cache import temp_name

    cols = columns(study)
    flat = [flatten(study, r) for r in sorted(rows, key=lambda r: r["run"])]
    written = []
    path = Path(out) / "results.csv"
    tmp = temp_name(path)
    with writing(path), _removed_on_error(tmp), open(tmp, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        for r in flat:
            w.writerow([_cell(r.get(c)) for c in cols])
    with writing(path):
        os.replace(tmp, path)
    written.append(path)
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return written
    data = {}
    for c in cols:
        vals = [r.get(c) for r in flat]
        if c in ("run", "seed"):
            data[c] = pa.array(vals, pa.int64())
        elif all(v is None or isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals):
            data[c] = pa.array([math.nan if v is None else float(v) for v in vals], pa.float64())
        else:
            data[c] = pa.array(["" if v is None else str(v) for v in vals], pa.string())
    path = Path(out) / "results.parquet"
    tmp = temp_name(path)
    with writing(path), _removed_on_error(tmp):
        pq.write_table(pa.table(data), tmp)
        os.replace(tmp, path)
    written.append(path)
    return written


def read_csv(path) -> tuple[list[str], list[list[str]]]:
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    return rows[0], rows[1:]
