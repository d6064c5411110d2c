"""Running a study: its runs on a Dask cluster (by default a LocalCluster of one
single-threaded worker process per core, on 127.0.0.1 over TLS with a certificate of
this study's own; ``scheduler="tcp://HOST:PORT"`` an existing one, as its configuration
secures it), each run in a child process of its own; or one after another in this
process (``workers=0``, no Dask: for debugging, and the reference the cluster must
reproduce). One study at a time writes into an output folder (output.OutputLock).

Finished runs go to ``runs.jsonl`` as they come (see store.py); runs already there from
an earlier call (same input hash, same metrics) are not run again. At the end, and on
Ctrl-C, the table is written from what finished. A worker that dies mid-run has its run
retried elsewhere by the scheduler (up to its ``allowed-failures``, 3 by default); past
that the run is a ``lost`` row with the scheduler's message, done again next time."""
from __future__ import annotations

import hashlib
import logging
import json
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from .output import OutputLock, writing
from .store import DONE, Store
from .table import write_tables


class StudyInterrupted(KeyboardInterrupt):
    """Ctrl-C or SIGTERM during a study; the finished runs are in the table."""


@dataclass
class StudyResult:
    out: Path
    rows: list[dict]  # one per run, in run order (those finished)
    ran: int  # runs done by this call (the others were found done)
    wall_time_s: float
    files: list[Path]

    @property
    def failed(self) -> list[dict]:
        return [r for r in self.rows if r["status"] != "completed"]


class ProgressBar:
    """Runs done out of all, failures, time elapsed and the estimated time left, on one
    terminal line (only on a terminal)."""

    def __init__(self, total: int, done: int, stream):
        self.total, self.done0, self.done, self.failed = total, done, done, 0
        self.stream = stream
        self.show = bool(stream) and hasattr(stream, "isatty") and stream.isatty()
        self.t0 = time.perf_counter()
        self.draw()

    def update(self, row: dict) -> None:
        self.done += 1
        self.failed += row["status"] != "completed"
        self.draw()

    def draw(self) -> None:
        if not self.show:
            return
        el = time.perf_counter() - self.t0
        new = self.done - self.done0
        left = (self.total - self.done) * el / new if new else None
        frac = self.done / max(self.total, 1)
        self.stream.write(f"\r  [{'#' * int(30 * frac):<30s}] {self.done}/{self.total} runs"
                          f"{f', {self.failed} failed' if self.failed else ''}   elapsed {_hms(el)}"
                          f"   left {'?' if left is None else '~' + _hms(left)} ")
        self.stream.flush()

    def close(self) -> None:
        if self.show:
            self.stream.write("\n")
            self.stream.flush()
            self.show = False


def _hms(s: float) -> str:
    s = int(round(s))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60}:{s % 60:02d}"


def metrics_digest(study) -> str:
    return hashlib.sha256(json.dumps([m.__dict__ for m in study.metrics], sort_keys=True).encode()).hexdigest()[:16]


def _client(scheduler: str | None, workers: int | None):
    """A client of the scheduler at ``scheduler`` (its own security: Dask's configuration),
    or of a new local cluster that only this study can use: its scheduler and workers
    listen on 127.0.0.1 and speak TLS with a certificate made for this study alone
    (``Security.temporary()``: in memory; on disk only while ``ssl`` loads it, in a 0700
temporary folder), so another process on the
    machine, another user's included, cannot connect to it and run code as this user."""
    from dask.distributed import Client, LocalCluster
    from distributed.security import Security

    if scheduler:
        return Client(scheduler, timeout="30s"), None
    import dask

    n = workers or os.cpu_count() or 1
    security = Security.temporary()
    # No HTTP routes: the scheduler and workers open an HTTP server whatever the dashboard
    # setting (health, Prometheus metrics, the cluster's state as JSON), unauthenticated;
    # with no routes it answers 404 to all. One process per worker, one thread each: a
    # co-simulation run is GIL-bound.
    with dask.config.set({"distributed.scheduler.http.routes": [], "distributed.worker.http.routes": []}):
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                               host="127.0.0.1", protocol="tls://", security=security, silence_logs=logging.ERROR)
    return Client(cluster, security=security), cluster


def run_study(study, out: str | Path, *, scheduler: str | None = None, workers: int | None = None,
              progress=None) -> StudyResult:
    """Run the study's runs not yet in ``out`` and write the table. ``workers=0``: one
    after another in this process. ``progress``: the stream of the progress line (default
    stderr, shown on a terminal only); False: none. Raises StudyInterrupted (table
    written) on Ctrl-C, StudyOutputError (naming the file) when ``out`` cannot be written
    or another study holds it."""
    out = Path(out)
    with writing(out):
        out.mkdir(parents=True, exist_ok=True)
    with OutputLock(out):
        return _run(study, out, scheduler, workers, progress)


def _run(study, out: Path, scheduler, workers, progress) -> StudyResult:
    from . import runner

    store = Store(out)
    mdig = metrics_digest(study)
    have = {h: r for h, r in store.rows().items() if r["status"] in DONE and r.get("metrics_sha") == mdig}
    keep = out / "runs" if study.keep_runs else None
    todo: dict[str, list] = {}  # input hash -> the runs with those inputs (a repeated point runs once)
    for run in study.runs:
        if run.hashes["input_sha256"] not in have:
            todo.setdefault(run.hashes["input_sha256"], []).append(run)
    bar = ProgressBar(len(study.runs), len(study.runs) - sum(map(len, todo.values())),
                      sys.stderr if progress is None else progress)
    t0 = time.perf_counter()

    def record(h: str, result: dict) -> None:
        have[h] = {**result, "metrics_sha": mdig}
        store.append(have[h])
        for _ in todo[h]:
            bar.update(result)

    client = cluster = None
    try:
        if workers == 0 and not scheduler:
            for h, runs in todo.items():
                record(h, runner.execute(study.payload(runs[0], keep)))
        elif todo:
            from dask.distributed import as_completed

            client, cluster = _client(scheduler, workers)
            futures = {client.submit(runner.execute_in_child, study.payload(runs[0], keep),
                                     key=f"uvmms-run-{h[:40]}", pure=False): h for h, runs in todo.items()}
            for fut in as_completed(futures):
                h = futures[fut]
                try:
                    result = fut.result()
                except Exception as exc:  # KilledWorker: its workers died each time it ran
                    result = runner.lost_row(study.payload(todo[h][0]), f"{type(exc).__name__}: {exc}")
                record(h, result)
    except KeyboardInterrupt as exc:
        bar.close()
        _close(client, cluster)
        write_tables(study, _rows(study, have), out)
        raise StudyInterrupted(getattr(exc, "signal_name", "SIGINT")) from None
    finally:  # also when a file cannot be written: the cluster does not outlive the study
        bar.close()
        _close(client, cluster)
    rows = _rows(study, have)
    files = write_tables(study, rows, out)
    from .report import write_report

    files += write_report(study, rows, out)
    return StudyResult(out, rows, len(todo), time.perf_counter() - t0, files)


def _close(client, cluster) -> None:
    for c in (client, cluster):
        if c is not None:
            try:
                c.close()
            except Exception:  # a scheduler already gone: nothing left to close
                pass


def _rows(study, have: dict) -> list[dict]:
    rows = []
    for run in study.runs:
        r = have.get(run.hashes["input_sha256"])
        if r is not None:
            rows.append({**r, "run": run.index, "params": run.params, "seed": run.seed})
    return rows

