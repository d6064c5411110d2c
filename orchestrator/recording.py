"""Observers: record chosen signals at a chosen interval, written row by row as the run
goes (a failed or interrupted run keeps everything up to that moment)."""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np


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
        for tr in u.transfers(vs):
            transfers.append((u, tr))
            order += [f"{c}.{v}" for v in tr.names]
    return transfers, order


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
