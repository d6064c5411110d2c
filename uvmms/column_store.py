"""A run's rows kept column by column in an anonymous temporary file, for the plots: a
column is read back when a figure needs it, so drawing a long run holds the columns of one
figure, not the whole record.

    store = ColumnStore(n_columns)
    for rows in chunks:           # (n, n_columns) float arrays, in time order
        store.add(rows)
    rec = StoredRecord(columns, units, store)     # a summary.Record: rec["vehicle.p_1"], rec.t
    store.close()                 # (the file is deleted when closed)

Each chunk is written as its columns one after the other (column-major), so a column is
read with one read per chunk, by plain reads (no memory map: its pages would count in the
process's resident memory).
"""
from __future__ import annotations

import tempfile

import numpy as np

from .summary import Record

__all__ = ["ColumnStore", "StoredRecord"]


class ColumnStore:
    def __init__(self, n_columns: int, dir=None):
        self.n_columns = int(n_columns)
        self.fh = tempfile.TemporaryFile(dir=dir)
        self.blocks: list[tuple[int, int]] = []  # (byte offset, rows) per chunk
        self.rows = 0
        self._end = 0

    def add(self, rows) -> None:
        a = np.asarray(rows, dtype=np.float64).reshape(-1, self.n_columns)
        if not len(a):
            return
        self.fh.seek(self._end)
        self.fh.write(np.ascontiguousarray(a.T).tobytes())
        self.blocks.append((self._end, len(a)))
        self._end += a.size * 8
        self.rows += len(a)

    def column(self, j: int) -> np.ndarray:
        out = np.empty(self.rows)
        pos = 0
        for off, n in self.blocks:
            self.fh.seek(off + j * n * 8)
            view = memoryview(out[pos:pos + n]).cast("B")
            if self.fh.readinto(view) != n * 8:
                raise OSError(f"column store: short read of column {j}")
            pos += n
        return out

    def close(self) -> None:
        self.fh.close()


class StoredRecord(Record):
    """A ``summary.Record`` whose columns are read from a ColumnStore when asked for (the
    time column is kept; the last few others are cached)."""

    _CACHE = 8

    def __init__(self, columns, units, store: ColumnStore):
        self.columns = [str(c) for c in columns]
        self.units = [str(u) for u in units]
        if not self.columns or self.columns[0] != "time":
            raise ValueError("column 0 of a record must be 'time'")
        if len(self.columns) != store.n_columns:
            raise ValueError(f"record has {len(self.columns)} columns but the store {store.n_columns}")
        self.store = store
        self._index = {c: i for i, c in enumerate(self.columns)}
        self._cache: dict[str, np.ndarray] = {}
        self.t = store.column(0)
        self.data = None  # (never the whole record)

    def __getitem__(self, name: str) -> np.ndarray:
        if name == "time":
            return self.t
        if name not in self._cache:
            j = self._index[name]
            if len(self._cache) >= self._CACHE:
                self._cache.pop(next(iter(self._cache)))
            self._cache[name] = self.store.column(j)
        return self._cache[name]
