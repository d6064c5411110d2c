"""A run's results folder: signals.csv (names, SI units, rows written as the run goes),
metadata.json (what ran, with which files, settings and versions, how it ended), the
plots and summary.txt."""
from __future__ import annotations

import hashlib
import json
import os
import platform
import sys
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


class ResultsError(OSError):
    """The results cannot be written where asked (the message names the folder)."""


def check_out(base: Path) -> None:
    """Raise ResultsError unless run folders can be made under ``base`` (checked before
    anything is built or run)."""
    base = Path(base)
    if base.exists() and not base.is_dir():
        raise ResultsError(f"--out {base}: exists and is not a folder; expected a folder for the run folders")
    probe = base
    while not probe.exists():
        probe = probe.parent
    if not probe.is_dir():
        raise ResultsError(f"--out {base}: {probe} is not a folder")
    if not os.access(probe, os.W_OK | os.X_OK):  # EROFS also for root
        raise ResultsError(f"--out {base}: {probe} is not writable (read-only file system or no permission)")


def run_folder(base: Path, scenario_name: str, approach: str) -> Path:
    """A new, empty folder ``<base>/<scenario>-<approach>-<stamp>[-n]``. Safe for runs
    started at the same moment into one base: each takes the first name it creates."""
    base = Path(base)
    check_out(base)
    stamp = time.strftime("%Y%m%d-%H%M%S")
    name = f"{scenario_name}-{approach}-{stamp}"
    try:
        base.mkdir(parents=True, exist_ok=True)
        for n in range(1, 100_000):
            d = base / (name if n == 1 else f"{name}-{n}")
            try:
                d.mkdir()  # atomic: exactly one process creates a given name
                return d
            except FileExistsError:
                continue
    except OSError as exc:
        raise ResultsError(f"--out {base}: cannot create a run folder there: {exc.strerror or exc}") from None
    raise ResultsError(f"--out {base}: no free run folder name for {name}")


def write_csv(path: Path, columns, units, data: np.ndarray) -> None:
    import csv

    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(columns)
        w.writerow(units)
        for row in data:
            w.writerow([repr(float(x)) for x in row])


def csv_chunks(path: Path, rows: int = 2000):
    """(columns, units, iterator of (n <= rows, len(columns)) float arrays) of a results CSV
    (names, units, then rows): its rows read a chunk at a time, so that memory does not
    grow with the file's length. A row that is not numbers is a ValueError naming the file
    and the line."""
    import csv

    fh = open(path, newline="")
    r = csv.reader(fh)
    try:
        columns, units = next(r), next(r)
    except StopIteration:
        fh.close()
        raise ValueError(f"{path}: no header rows (names, units)") from None

    def chunks():
        with fh:
            buf = []
            for row in r:
                if not row:
                    continue
                try:
                    buf.append([float(x) for x in row])
                except ValueError:
                    raise ValueError(f"{path}: line {r.line_num}: expected numbers") from None
                if len(buf) >= rows:
                    yield np.array(buf).reshape(len(buf), len(columns))
                    buf = []
            if buf:
                yield np.array(buf).reshape(len(buf), len(columns))

    return columns, units, chunks()


class CsvRows:
    """A results CSV written as the rows come: the header (names, SI units) when the first
    rows arrive, each chunk flushed after it is written, so an interrupted run keeps them."""

    def __init__(self, path: Path):
        self.path, self.fh, self.rows = Path(path), None, 0

    def write(self, columns, units, data: np.ndarray) -> None:
        import csv

        if self.fh is None:
            self.fh = open(self.path, "w", newline="")
            self._w = csv.writer(self.fh)
            self._w.writerow(columns)
            self._w.writerow(units)
        for row in data:
            self._w.writerow([repr(float(x)) for x in row])
        self.fh.flush()
        self.rows += len(data)

    def close(self) -> None:
        if self.fh is not None:
            fh, self.fh = self.fh, None
            fh.close()


def keep_whole_rows(path: Path) -> int:
    """Cut a CSV written row by row back to the end of its last complete row (a write that
    failed part-way, e.g. on a full disk, leaves a torn row). Returns the bytes removed."""
    with open(path, "rb+") as fh:
        size = fh.seek(0, 2)
        pos = size
        while pos > 0:
            start = max(0, pos - 65536)
            fh.seek(start)
            chunk = fh.read(pos - start)
            i = chunk.rfind(b"\n")
            if i >= 0:
                end = start + i + 1
                break
            pos = start
        else:
            end = 0
        if end < size:
            fh.truncate(end)
    return size - end


def _clean(o):
    if isinstance(o, dict):
        return {str(k): _clean(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_clean(v) for v in o]
    if isinstance(o, np.ndarray):
        return _clean(o.tolist())
    if isinstance(o, (np.floating, np.integer, np.bool_)):
        return o.item()
    if isinstance(o, Path):
        return str(o)
    return o


METADATA_RESERVE = 4096  # bytes of trailing blanks kept in the first metadata.json (see write_metadata)


def write_metadata(path: Path, meta: dict, *, reserve: int = 0) -> None:
    """Write metadata.json atomically (a unique temporary file renamed over it): a reader,
    or a run killed meanwhile, sees the old or the new file, never a torn one.

    ``reserve``: trailing blanks (valid JSON) that keep disk space for a later write. When
    the temporary file cannot be written (a full disk), the file is overwritten in place if
    the new text fits in the space the old one holds; else the OSError is raised."""
    text = json.dumps(_clean(meta), indent=2, sort_keys=True) + "\n"
    path = Path(path)
    from fmus.cache import temp_name

    tmp = temp_name(path)
    try:
        with open(tmp, "x") as fh:
            fh.write(text + " " * reserve)
        os.replace(tmp, path)
        return
    except OSError:
        Path(tmp).unlink(missing_ok=True)
        held = path.stat().st_size
        if len(text.encode()) > held:
            raise
    with open(path, "r+") as fh:  # reuses the blocks the file has: no new space needed
        fh.write(text + " " * (held - len(text.encode())))  # blanks keep the space for the next write


ESSENTIAL_KEYS = ("status", "last_time", "results_incomplete", "scenario", "scenario_sha256", "system", "approach",
                  "start_time", "stop_time", "step_size", "signal")


def _kernel_counts(meta: dict) -> dict:
    """``meta`` with the kernel lists (long after a first compile) given as counts."""
    rep = meta.get("kernels") or {}
    counts = {k: (len(v) if isinstance(v, list) else v) for k, v in rep.items()}
    return {**meta, "kernels": {**counts, "lists": "left out: the disk was full"}}


def _essentials(meta: dict) -> dict:
    """The keys that say what ran and how it ended, for a disk too full for the rest."""
    out = {k: meta[k] for k in ESSENTIAL_KEYS if k in meta}
    out["metadata_truncated"] = "the disk was full: only the essential keys were written"
    return out


class RunFolder:
    """A run folder's metadata.json, written when the folder is made (status "running",
    with disk space reserved) and again when the run ends, so that even a full disk or a
    killed process leaves a metadata.json that tells what ran and how far."""

    def __init__(self, folder: Path, meta: dict):
        self.folder, self.meta = folder, meta
        self.path = folder / "metadata.json"
        try:
            write_metadata(self.path, {**meta, "status": "running"}, reserve=METADATA_RESERVE)
        except OSError as exc:
            folder.rmdir()  # (still empty) no folder without metadata
            raise ResultsError(f"--out {folder.parent}: cannot write {self.path}: {exc.strerror or exc}") from None

    def rows_kept(self, csv_path: Path):
        """(columns, units, data) of the complete rows of csv_path (a torn last row cut
        off), or (None, None, None)."""
        from orchestrator.recording import read_csv

        try:
            keep_whole_rows(csv_path)
            return read_csv(csv_path)
        except (OSError, ValueError, StopIteration):
            return None, None, None

    def save_metadata(self, code: int) -> int:
        """Write the metadata; on failure say so and return a failing exit code."""
        from uvmms_physics._jit import kernel_report

        self.meta["kernels"] = kernel_report()  # which numba kernels this run compiled, which it loaded
        try:
            write_metadata(self.path, self.meta, reserve=METADATA_RESERVE)
            return code
        except OSError:
            pass
        err = None
        for shorter in (_kernel_counts(self.meta), _essentials(self.meta)):  # a full disk: what fits the space held
            try:
                write_metadata(self.path, shorter)
                return code
            except OSError as exc:
                err = exc
        print(f"uvmms: cannot write {self.path}: {err.strerror or err}; it still says how far the run got "
              "when it was last written", file=sys.stderr)
        return max(code, 1)
