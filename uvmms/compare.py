"""Comparing two results files (signals.csv of two runs): the largest difference of every
signal both have, on the rows both have, and every reason the comparison is narrower than
the files (a partial run, a torn last row, signals in one file only, other units)."""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

TIME_ATOL = 1e-9  # s: two rows are at the same time if they differ by less (CSV repr is exact)


class ResultsFileError(ValueError):
    """A file that is not a results CSV; the message names the file and the row."""


@dataclass
class Results:
    path: Path
    columns: list[str]
    units: list[str]
    data: np.ndarray
    notes: list[str] = field(default_factory=list)


def run_csv(run) -> Path:
    """A run folder stands for its signals.csv."""
    p = Path(run)
    return p / "signals.csv" if p.is_dir() else p


def read_results(path) -> Results:
    """A results CSV (row 1 names, row 2 units, then numbers, column 1 time). A last row
    cut short (a run killed while writing) is left out, with a note."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise ResultsFileError(f"{path}: cannot read results: {exc.strerror or exc}") from None
    try:
        lines = raw.decode("utf-8").splitlines(keepends=True)
    except UnicodeDecodeError as exc:
        raise ResultsFileError(f"{path}: not a results CSV: not UTF-8 text (byte {exc.start})") from None
    rows = list(csv.reader(lines))
    if len(rows) < 2:
        raise ResultsFileError(f"{path}: not a results CSV: expected row 1 names and row 2 units")
    cols, units = rows[0], rows[1]
    if not cols or cols[0] != "time" or len(units) != len(cols):
        raise ResultsFileError(f"{path}: not a results CSV: expected row 1 to start with 'time' and row 2 to "
                               f"give one unit per column")
    notes, data = [], []
    body = rows[2:]
    torn_tail = bool(lines) and not lines[-1].endswith("\n")
    for k, r in enumerate(body):
        last = k == len(body) - 1
        try:
            if len(r) != len(cols):
                raise ValueError(f"{len(r)} fields, expected {len(cols)}")
            data.append([float(x) for x in r])
        except ValueError as exc:
            if last and torn_tail:
                notes.append(f"{path}: its last row (row {k + 3}) is cut short and was left out")
                break
            raise ResultsFileError(f"{path}: row {k + 3}: not a row of numbers ({exc})") from None
    return Results(path, cols, units, np.array(data).reshape(len(data), len(cols)), notes)


# Signal groups, from the column names (first match wins); a group holding several units
# is split by unit ("joints [rad]", "joints [m]"): errors are never ranked across units.
GROUPS = (
    ("position", ("vehicle.p_*",)),
    ("attitude", ("vehicle.roll", "vehicle.pitch", "vehicle.yaw")),
    ("rates", ("vehicle.nu_*",)),
    ("joints", ("*.q_*",)),
    ("joint rates", ("*.qd_*",)),
    ("joint torques", ("*.tau_*",)),
    ("reactions", ("*.w_[1-6]",)),
    ("thrust", ("vehicle.u_*", "vehicle.w_thr_*")),
    ("end effector", ("*.p_ee_*",)),
    ("references", ("references.*",)),
    ("current", ("current.*",)),
    ("allocation", ("vehicle_controller.alloc_residual_*",)),
)
WRAPPED = ("vehicle.roll", "vehicle.pitch", "vehicle.yaw")  # reported in (-pi, pi]: differences wrapped


def group_of(column: str, unit: str) -> str:
    """The group of a column: 'joints [rad]', 'reactions [N]', 'other [m/s]' ..."""
    import fnmatch

    for g, pats in GROUPS:
        if any(fnmatch.fnmatchcase(column, p) for p in pats):
            return f"{g} [{unit}]"
    return f"other [{unit}]"


@dataclass
class SignalError:
    signal: str
    unit: str
    group: str
    abs: float  # max |a - b| over the compared rows
    time: float  # where it is largest
    scale: float  # max(|a|, |b|) over the compared rows
    rel: float  # abs / scale (0 when both are 0 everywhere, inf when only the scale is 0)


@dataclass
class Comparison:
    rows: list[tuple[float, str, str, float]]  # (max |a - b|, signal, unit, at t), largest first
    notes: list[str]
    span: tuple[float, float] = (0.0, 0.0)  # the compared time span (s)
    n_rows: int = 0
    spans_differ: bool = False
    signals: list[SignalError] = field(default_factory=list)
    groups: dict[str, SignalError] = field(default_factory=dict)  # per group: its largest error


def _rel(d: float, scale: float) -> float:
    return 0.0 if d == 0.0 else (d / scale if scale > 0 else math.inf)


def compare_results(a: Results, b: Results) -> Comparison:
    """max |a - b| and the relative error (max |a - b| / max(|a|, |b|)) of every signal both
    files have in the same unit, over the rows both have (which must be at the same times),
    and per group (its largest error; relative to the group's largest value). Raises
    ResultsFileError when the files cannot be compared at all."""
    for r in (a, b):
        if len(r.data) == 0:
            raise ResultsFileError(f"{r.path}: no rows to compare")
    lo, hi = max(a.data[0, 0], b.data[0, 0]), min(a.data[-1, 0], b.data[-1, 0])
    sa = (a.data[:, 0] >= lo - TIME_ATOL) & (a.data[:, 0] <= hi + TIME_ATOL)
    sb = (b.data[:, 0] >= lo - TIME_ATOL) & (b.data[:, 0] <= hi + TIME_ATOL)
    A, B = a.data[sa], b.data[sb]
    if hi < lo or len(A) != len(B) or not np.allclose(A[:, 0], B[:, 0], rtol=0, atol=TIME_ATOL):
        raise ResultsFileError(f"{a.path} and {b.path} are not on the same time grid")
    n = len(A)
    notes = a.notes + b.notes
    differ = len(A) != len(a.data) or len(B) != len(b.data)
    if differ:
        short, other = (a, b) if a.data[-1, 0] < b.data[-1, 0] else (b, a)
        if abs(a.data[-1, 0] - b.data[-1, 0]) > TIME_ATOL:
            notes.insert(0, f"note: compared only the overlap t = {lo:g}..{hi:g} s ({n} rows): "
                            f"{short.path} ends there, {other.path} runs to {other.data[-1, 0]:g} s")
        if abs(a.data[0, 0] - b.data[0, 0]) > TIME_ATOL:
            late, early = (a, b) if a.data[0, 0] > b.data[0, 0] else (b, a)
            notes.insert(0, f"note: compared only the overlap t = {lo:g}..{hi:g} s ({n} rows): "
                            f"{late.path} starts there, {early.path} at {early.data[0, 0]:g} s")
    ua, ub = dict(zip(a.columns, a.units)), dict(zip(b.columns, b.units))
    common = [c for c in a.columns if c in ub and c != "time"]
    other_units = [c for c in common if ua[c] != ub[c]]
    if other_units:
        notes.append("not compared, other units: " + ", ".join(f"{c} ({ua[c]} vs {ub[c]})" for c in other_units[:10])
                     + (" ..." if len(other_units) > 10 else ""))
    errs: list[SignalError] = []
    for c in common:
        if c in other_units:
            continue
        va, vb = A[:, a.columns.index(c)], B[:, b.columns.index(c)]
        d = va - vb
        if c in WRAPPED:
            d = np.mod(d + math.pi, 2 * math.pi) - math.pi
        d = np.abs(d)
        i = int(np.argmax(d))
        scale = float(max(np.max(np.abs(va)), np.max(np.abs(vb))))
        errs.append(SignalError(c, ua[c], group_of(c, ua[c]), float(d[i]), float(A[i, 0]), scale,
                                _rel(float(d[i]), scale)))
    if not errs:
        why = (f"every signal both have is in other units ({', '.join(other_units[:5])})" if other_units else
               f"no signal besides time is in both ({len(a.columns) - 1} and {len(b.columns) - 1} signals)")
        raise ResultsFileError(f"{a.path} and {b.path}: nothing to compare: {why}")
    groups: dict[str, SignalError] = {}
    for e in errs:
        g = groups.get(e.group)
        scale = max(e.scale, g.scale if g else 0.0)
        worst = e if g is None or e.abs > g.abs else g
        groups[e.group] = SignalError(worst.signal, worst.unit, worst.group, worst.abs, worst.time, scale,
                                      _rel(worst.abs, scale))
    only = sorted(set(a.columns) ^ set(b.columns))
    if only:
        notes.append(f"in one file only: {', '.join(only[:10])}" + (" ..." if len(only) > 10 else ""))
    rows = sorted(((e.abs, e.signal, e.unit, e.time) for e in errs), reverse=True)
    return Comparison(rows, notes, (float(lo), float(hi)), n, differ, errs, dict(sorted(groups.items())))


def parse_tolerances(items, what: str) -> dict[str, float]:
    """``--tol GROUP=VALUE`` items -> {group: value}; GROUP is a group name ('joints') or a
    group with its unit ('joints [m]'). Raises ValueError naming the item."""
    out = {}
    for it in items or []:
        g, sep, v = it.rpartition("=")
        try:
            val = float(v)
        except ValueError:
            val = math.nan
        if not sep or not g.strip() or not math.isfinite(val) or val < 0:
            raise ValueError(f"{what} {it!r}: expected GROUP=VALUE with a number >= 0, e.g. joints=1e-3")
        out[g.strip()] = val
    return out


def check_tolerances(cmp: Comparison, tol: dict[str, float], rtol: dict[str, float]):
    """[(group, kind, error, tolerance, ok)] for every tolerance given; a tolerance naming a
    group the comparison does not have raises ValueError listing the groups it has."""
    names = {g.split(" [")[0] for g in cmp.groups}
    out = []
    for kind, tols in (("abs", tol), ("rel", rtol)):
        for key, bound in tols.items():
            hits = [g for g in cmp.groups if g == key or g.split(" [")[0] == key]
            if not hits:
                raise ValueError(f"--{'tol' if kind == 'abs' else 'rtol'} {key}={bound:g}: no such group in these "
                                 f"files; the groups are: {', '.join(sorted(names))}")
            for g in hits:
                e = cmp.groups[g]
                err = e.abs if kind == "abs" else e.rel
                out.append((g, kind, err, bound, err <= bound))
    return out
