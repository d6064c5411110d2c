"""One run of a study: in this process (``execute``), or in a child process of its own
(``execute_in_child``, what the Dask workers call), so that an FMU that crashes its
process, or a run that hangs, is a failed row and the worker goes on.

A row is a plain dict: ``index``, ``status`` (``completed`` | ``failed``; ``interrupted``
and ``lost`` are done again next time), ``message``,
``metrics`` (name -> float, NaN where one could not be computed), ``metric_problems``,
``wall_time_s`` and ``cpu_time_s`` (the run itself, without starting the process; its
CPU time, which load from other processes does not inflate), ``host``, ``worker``, the
hashes."""
from __future__ import annotations

import json
import math
import os
import signal
import socket
import sys
import tempfile
import time
from pathlib import Path

from uvmms_physics.approach import Approach

from . import metrics as mt
from .resolve import scenario_of


def _row(payload, status, message="", values=None, problems=None, wall=None, last_time=None, cpu=None) -> dict:
    return {"index": payload["index"], **payload["hashes"], "status": status, "message": message,
            "metrics": values or {m["name"]: math.nan for m in payload["metrics"]},
            "metric_problems": problems or {}, "wall_time_s": wall, "cpu_time_s": cpu, "last_time": last_time,
            "host": socket.gethostname(), "worker": None}


def lost_row(payload, message: str) -> dict:
    """The row of a run that no worker could finish (the scheduler gave up on it)."""
    return {**_row(payload, "lost", message), "host": None}


def _simulate(sc, payload, csv_path):
    """(columns, units, data) of the run, or raises (SimulationError, FloatingPointError)."""
    if not Approach(payload["approach"]).cosim:
        from uvmms_cosim.scenario_run import monolithic_record
        from uvmms_control import run_monolithic

        return monolithic_record(sc, run_monolithic(sc))
    from uvmms_cosim.scenario_run import run_scenario_cosim

    res = run_scenario_cosim(sc, algorithm=payload["algorithm"], corrections=payload["corrections"],
                             csv_path=csv_path)
    return res.columns, res.units, res.data


def execute(payload: dict) -> dict:
    """Do one run in this process: resolve its inputs, run it, compute its metrics. Never
    raises for a problem of the run (invalid inputs, a diverging or failing simulation):
    that is a row with status ``failed`` and the message. KeyboardInterrupt passes."""
    from orchestrator.master import SimulationError
    from uvmms_control import ScenarioFileError
    from uvmms_physics import SystemFileError

    t0, cpu0 = time.perf_counter(), time.process_time()
    keep = Path(payload["keep_dir"]) / payload["hashes"]["input_sha256"][:16] if payload.get("keep_dir") else None
    if keep is not None:
        keep.mkdir(parents=True, exist_ok=True)
    try:
        with scenario_of(payload["system"], payload["scenario"], Path(payload["scenario_path"]),
                         payload["system_name"]) as sc:
            try:
                columns, units, data = _simulate(sc, payload, keep / "signals.csv" if keep else None)
            except (SimulationError, FloatingPointError) as exc:
                part = getattr(exc, "partial", None)
                last = float(part.data[-1, 0]) if getattr(part, "data", None) is not None and len(part.data) else None
                return _row(payload, "failed", str(exc), wall=time.perf_counter() - t0, last_time=last)
            wall = time.perf_counter() - t0
            if keep is not None:
                from uvmms.results import write_csv

                write_csv(keep / "signals.csv", columns, units, data)
            values, problems = mt.record_values([mt.Metric(**m) for m in payload["metrics"]], columns, units, data, sc)
    except (ScenarioFileError, SystemFileError) as exc:
        return _row(payload, "failed", "invalid inputs: " + "; ".join(str(exc).splitlines()),
                    wall=time.perf_counter() - t0)
    except (KeyboardInterrupt, SystemExit):
        raise
    except Exception as exc:  # a unit's own error that is not a SimulationError: still one row
        return _row(payload, "failed", f"{type(exc).__name__}: {exc}", wall=time.perf_counter() - t0)
    row = _row(payload, "completed", "", values, problems, wall, float(data[-1, 0]), time.process_time() - cpu0)
    if keep is not None:
        from uvmms.results import write_metadata

        write_metadata(keep / "metadata.json", {**row, "params_system": payload["system"],
                                                "params_scenario": payload["scenario"]})
    return row


def _die_with_parent():
    """Linux: this process is killed when its parent dies (a killed worker leaves no run behind)."""
    try:
        import ctypes

        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def _child(inp: str, out: str, err: str) -> None:
    """A run's process: its row to ``out`` (written whole, then renamed), stderr to ``err``."""
    _die_with_parent()
    fd = os.open(err, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
    os.dup2(fd, 2)
    try:
        row = execute(json.loads(Path(inp).read_text()))
    except KeyboardInterrupt:  # Ctrl-C reaches the whole process group: no row, "interrupted"
        sys.exit(INTERRUPTED)
    tmp = Path(out).with_suffix(".tmp")
    tmp.write_text(json.dumps(row))
    os.replace(tmp, out)


_CONTEXT: list = []
INTERRUPTED = 130  # exit code of a run's process that Ctrl-C or SIGTERM stopped


def _context():
    """Processes forked from a fork server that imported uvmms.study.warm (Linux, macOS);
    elsewhere fresh interpreters."""
    import multiprocessing as mp

    if not _CONTEXT:
        if "forkserver" in mp.get_all_start_methods():
            ctx = mp.get_context("forkserver")
            ctx.set_forkserver_preload(["uvmms.study.warm"])
        else:
            ctx = mp.get_context("spawn")
        _CONTEXT.append(ctx)
    return _CONTEXT[0]


def _worker_name() -> str | None:
    """The Dask worker running this task (its name, else its address), None outside one."""
    try:
        from distributed import get_worker

        w = get_worker()
        return str(w.name if w.name is not None else w.address)
    except (ImportError, ValueError):
        return None


def _start(p) -> None:
    """Start ``p`` also from a daemonic process (a Dask worker under a nanny, as LocalCluster
    and ``dask worker`` start them, is one; multiprocessing refuses children there because
    it cannot clean them up when the daemon ends: ours die with their parent by
    PR_SET_PDEATHSIG, and every run is joined before its task returns)."""
    import multiprocessing as mp

    cfg = mp.current_process()._config
    daemon = cfg.get("daemon")
    cfg["daemon"] = False
    try:
        p.start()
    finally:
        if daemon is not None:
            cfg["daemon"] = daemon


def execute_in_child(payload: dict) -> dict:
    """``execute`` in a process of its own. A process that dies (a crashing FMU, the OOM
    killer), ends without a row or passes the run's ``timeout`` gives a failed row saying
    so, with the last line it wrote to stderr."""
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="uvmms-run-") as tmp:
        inp, out, err = (str(Path(tmp) / n) for n in ("in.json", "out.json", "stderr.txt"))
        Path(inp).write_text(json.dumps(payload))
        p = _context().Process(target=_child, args=(inp, out, err), name=f"uvmms-run-{payload['index']}")
        _start(p)
        p.join(payload.get("timeout"))
        if p.exitcode is None:
            p.kill()
            p.join()
            return _row(payload, "failed", f"timed out after {payload['timeout']:g} s (the study's timeout)",
                        wall=time.perf_counter() - t0)
        if os.path.isfile(out):
            return {**json.loads(Path(out).read_text()), "worker": _worker_name()}
        if p.exitcode in (INTERRUPTED, -signal.SIGINT, -signal.SIGTERM):
            return _row(payload, "interrupted", "interrupted (SIGINT or SIGTERM)", wall=time.perf_counter() - t0)
        try:
            tail = Path(err).read_text().strip().splitlines()[-1:] or ["no message"]
        except OSError:
            tail = ["no message"]
        how = (f"ended by signal {signal.Signals(-p.exitcode).name}" if p.exitcode < 0
               else f"exited with code {p.exitcode}")
        return _row(payload, "failed", f"the run's process {how}: {tail[0]}", wall=time.perf_counter() - t0)
