"""Recording: an observer (``SignalRecorder``) that records chosen signals at a chosen
interval, written row by row as the run goes (a failed or interrupted run keeps
everything up to that moment), and the CSV files it writes."""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from .observer import Observer
from .unit import get_all
from .unit import transfers as unit_transfers


def by_component(signals: list[str]) -> dict[str, list[str]]:
    """"component.variable" names grouped by component (in order of first appearance),
    the order of a recording's columns."""
    groups: dict[str, list[str]] = {}
    for s in signals:
        comp, _, var = s.partition(".")
        groups.setdefault(comp, []).append(var)
    return groups


def transfers_of(ex, by_comp: dict[str, list[str]]) -> tuple[list, list[str]]:
    """([(unit, transfer)], their "component.variable" names in transfer order): the bulk
    reads an observer makes of ``by_comp`` (``by_component``'s grouping) on an Execution."""
    transfers, order = [], []
    for c, vs in by_comp.items():
        u = ex.units[ex.index[c]]
        for tr in unit_transfers(u, vs):
            transfers.append((u, tr))
            order += [f"{c}.{v}" for v in tr.names]
    return transfers, order


class SignalRecorder(Observer):
    """Observer: records variables ("component.variable", any type) every ``interval``
    seconds: one transfer per unit and type, columns in the order of ``signals`` grouped
    by component."""

    def __init__(self, signals: list[str], interval: float, path=None, rename: dict | None = None,
                 keep: bool = True):
        self.keep = keep  # False (with a path): the rows go only to the file (Recorder)
        self.rename = rename or {}  # signal -> column name (default: the signal)
        self.signals = list(signals)
        self.interval = interval
        self.path = path
        self.recorder = None

    def start(self, ex) -> None:
        self.every = max(1, int(round(self.interval / ex.H)))
        if abs(self.every * ex.H - self.interval) > 1e-9 * self.interval:
            raise ValueError(f"record interval {self.interval} is not a multiple of the step {ex.H}")
        for s in self.signals:
            comp, _, var = s.partition(".")
            if comp not in ex.index:
                raise ValueError(f"unknown signal {s!r}: no component {comp!r}")
            if var not in ex.units[ex.index[comp]].variables:
                raise ValueError(f"unknown signal {s!r}: {comp!r} has no variable {var!r}")
        by_comp = by_component(self.signals)
        cols = [f"{c}.{v}" for c, vs in by_comp.items() for v in vs]
        self.transfers, order = transfers_of(ex, by_comp)
        first = {col: j for j, col in reversed(list(enumerate(order)))}
        perm = [first[col] for col in cols]
        self.perm = None if perm == list(range(len(order))) else np.array(perm, dtype=int)
        var_of = [ex.units[ex.index[c]].variables[v] for c, vs in by_comp.items() for v in vs]
        self.recorder = Recorder([self.rename.get(c, c) for c in cols],
                                 [v.unit or "" for v in var_of], self.path, types=[v.type for v in var_of],
                                 keep=self.keep)

    def observe(self, ex) -> None:
        if ex.k % self.every:
            return
        vals = np.concatenate(get_all(self.transfers)) if self.transfers else np.zeros(0)
        self.recorder.record(ex.time, vals if self.perm is None else vals[self.perm])

    def close(self):
        if self.recorder:
            self.recorder.close()


class Recorder:
    """Keeps rows in memory and, with a path, appends them to a CSV file as they come
    (``keep=False``: only to the file; memory then does not grow with the run's length).

    columns: names like "unit.variable"; units: one SI unit per column (header row 2);
    types: the FMI type per column (default Real): Integer, Enumeration and Boolean columns
    are written as whole numbers (Boolean 0/1), String columns as text, and with a String
    column the rows are object arrays."""

    def __init__(self, columns: list[str], units: list[str] | None = None, path: str | Path | None = None,
                 types: list[str] | None = None, keep: bool = True):
        self.columns = ["time"] + list(columns)
        self.units = ["s"] + list(units or [""] * len(columns))
        kinds = ["Real"] + list(types or ["Real"] * len(columns))
        self._fmt = None if set(kinds) == {"Real"} else [_FORMAT.get(k, _real) for k in kinds]
        self.rows: list[np.ndarray] = []
        self.keep = keep or not path
        self.n = 0  # rows recorded (kept or not)
        self.path = Path(path) if path else None
        self._fh = None
        if self.path:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._fh = open(self.path, "w", newline="")
            self._w = csv.writer(self._fh)
            self._w.writerow(self.columns)
            self._w.writerow(self.units)
            self._fh.flush()

    def record(self, t: float, values: np.ndarray) -> None:
        row = np.concatenate([[t], values])
        self.n += 1
        if self.keep:
            self.rows.append(row)
        if self._fh:
            if self._fmt is None:
                self._w.writerow([repr(float(x)) for x in row])
            else:
                self._w.writerow([f(x) for f, x in zip(self._fmt, row)])
            if self.n % 50 == 0:
                self._fh.flush()

    def close(self) -> None:
        if self._fh:
            fh, self._fh = self._fh, None
            fh.close()  # flushes; closed even when that fails (a full disk): nothing is written later

    def array(self) -> np.ndarray:
        return np.array(self.rows).reshape(len(self.rows), len(self.columns))

    def column(self, name: str) -> np.ndarray:
        return self.array()[:, self.columns.index(name)]


def _real(x) -> str:
    return repr(float(x))


def _whole(x) -> str:
    return str(int(x))


_FORMAT = {"Real": _real, "Integer": _whole, "Enumeration": _whole, "Boolean": _whole, "String": str}


def read_csv(path: str | Path, *, text: bool = False):
    """(columns, units, data array) of a results CSV written by Recorder: floats; with
    ``text`` an object array where a column holds text (String variables), else such a
    column is a ValueError naming it."""
    with open(path, newline="") as fh:
        r = csv.reader(fh)
        cols = next(r)
        units = next(r)
        rows = [row for row in r if row]
    try:
        data = np.array([[float(x) for x in row] for row in rows])
    except ValueError:
        data = np.array([[_number_or_text(x) for x in row] for row in rows], dtype=object)
        if not text:
            bad = [c for j, c in enumerate(cols) if any(isinstance(x, str) for x in data[:, j])]
            raise ValueError(f"{path}: column {bad[0]!r} holds text (a String variable), not numbers") from None
    return cols, units, data.reshape(len(rows), len(cols))


def _number_or_text(x: str):
    try:
        return float(x)
    except ValueError:
        return x
