"""Studies on a real Dask cluster: a `dask scheduler` and two `dask worker` processes on
127.0.0.1 (free ports, bounded in time, torn down). The cluster's table equals, bit for
bit in the metrics, the same runs done one after another in this process; killing a
worker mid-study loses no finished run and the study completes; a diverging run is a
failed row with its message while the others complete; a run past its timeout is a
failed row; a second call runs nothing that is done; Ctrl-C keeps the finished runs."""
import json
import threading
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from conftest import ROOT

pytestmark = pytest.mark.integration
DASK = str(Path(sys.executable).parent / "dask")
SC65 = str(ROOT / "scenarios" / "paper_6_5.yaml")
START_TIMEOUT = 90.0  # s for the scheduler and both workers to be up on a busy 2-core machine


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _study(path: Path, z0, r0, **over) -> Path:
    """Scenario 6.5 through the FMUs for 0.3 s (30 steps of 10 ms), varying the vehicle's
    initial depth and heave rate (FMU parameters: no FMU is built per run)."""
    doc = {"format": "uvmms-study/1", "name": path.stem, "scenario": SC65, "stop_time": 0.3,
           "parameters": [{"name": "z0", "path": "scenario.initial_state.vehicle.position[2]", "values": z0},
                          {"name": "w0", "path": "scenario.initial_state.vehicle.twist[5]", "values": r0}],
           "metrics": {"depth_max": {"summary": "depth_hold.max_error"},
                       "depth_rms": {"summary": "depth_hold.rms"},
                       "pitch_peak": {"expr": "max(abs(vehicle.pitch))", "window": [0.1, 0.3]},
                       "q2_rms": {"expr": "rms(arm1.q_2 - references.arm1_q_d_2)"}}}
    doc.update(over)
    path.write_text(yaml.safe_dump(doc))
    return path


Z0, W0 = [-0.1, -0.02, 0.04, 0.1], [0.0, 0.05]  # 8 runs


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """tcp address of a scheduler with two single-threaded worker processes (each under
    its nanny, as `dask worker` starts them: the worker processes are daemonic)."""
    log = tmp_path_factory.mktemp("dask")
    port = _free_port()
    addr = f"tcp://127.0.0.1:{port}"
    procs = []

    def start(args, name):
        fh = open(log / f"{name}.log", "w")
        procs.append(subprocess.Popen([DASK, *args], stdout=fh, stderr=subprocess.STDOUT, cwd=ROOT))
        return procs[-1]

    start(["scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"], "scheduler")
    for n in ("w1", "w2"):
        start(["worker", addr, "--nworkers", "1", "--nthreads", "1", "--no-dashboard",
                         "--name", n, "--host", "127.0.0.1"], n)
    try:
        from dask.distributed import Client

        deadline = time.monotonic() + START_TIMEOUT
        with Client(addr, timeout=f"{START_TIMEOUT}s") as c:
            c.wait_for_workers(2, timeout=max(1.0, deadline - time.monotonic()))
        yield addr
    finally:
        for p in reversed(procs):  # the workers first: then the scheduler has none to wait for
            if p.poll() is None:
                p.terminate()
            try:
                p.wait(timeout=15)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()


@pytest.fixture(scope="module")
def sequential(tmp_path_factory):
    """The 8 runs one after another in this process (no Dask, no child process)."""
    from uvmms.study import load_study, run_study

    d = tmp_path_factory.mktemp("seq")
    res = run_study(load_study(_study(d / "s65.yaml", Z0, W0)), d / "out", workers=0)
    assert [r["status"] for r in res.rows] == ["completed"] * 8, [r["message"] for r in res.rows]
    return {r["input_sha256"]: r for r in res.rows}


def _metric_columns(path: Path):
    from uvmms.study.table import read_csv

    cols, rows = read_csv(path)
    names = ["input_sha256", "status", "depth_max", "depth_rms", "pitch_peak", "q2_rms"]
    return [[r[cols.index(c)] for c in names] for r in rows]


def test_cluster_equals_sequential(cluster, sequential, tmp_path):
    """8 co-simulation runs through the FMUs on the scheduler's two worker processes: the
    table's metrics are those of the sequential runs bit for bit (CSV text and Parquet
    float64 equal; no tolerance), and the runs ran on both workers."""
    import pyarrow.parquet as pq

    from uvmms.study import load_study, run_study

    addr = cluster
    study = load_study(_study(tmp_path / "s65.yaml", Z0, W0))
    res = run_study(study, tmp_path / "out", scheduler=addr)
    assert res.ran == 8 and [r["status"] for r in res.rows] == ["completed"] * 8
    ref = [sequential[r.hashes["input_sha256"]] for r in study.runs]
    got = _metric_columns(tmp_path / "out" / "results.csv")
    for row, r in zip(got, ref):
        assert row == [r["input_sha256"], "completed"] + [repr(r["metrics"][k]) for k in
                                                            ("depth_max", "depth_rms", "pitch_peak", "q2_rms")]
    t = pq.read_table(tmp_path / "out" / "results.parquet").to_pydict()
    for k in ("depth_max", "pitch_peak"):
        assert t[k] == [r["metrics"][k] for r in ref]
    assert t["z0"] == [z for z in Z0 for _ in W0] and t["run"] == list(range(8))
    assert len({r["metrics"]["pitch_peak"] for r in ref}) == 8  # the parameters matter: no two runs alike
    assert set(t["worker"]) == {"w1", "w2"}
    again = run_study(study, tmp_path / "out", scheduler=addr)  # done: nothing runs again
    assert again.ran == 0 and _metric_columns(tmp_path / "out" / "results.csv") == got


def test_failed_run_is_a_row(tmp_path, capsys):
    """A diverging parameter set (an initial surge of 1e4 m/s: the vehicle FMU reports a
    non-finite state in its first step) is a failed row with the FMU's message; the other
    run completes; `uvmms study` exits 1 and names the failed run."""
    from uvmms.cli import main
    from uvmms.study.table import read_csv

    p = _study(tmp_path / "div.yaml", [0.0], [0.0], parameters=[
        {"name": "u0", "path": "scenario.initial_state.vehicle.twist[3]", "values": [0.0, 1.0e4]}])
    assert main(["study", str(p), "--out", str(tmp_path / "out"), "--workers", "0", "--quiet"]) == 1
    cols, rows = read_csv(tmp_path / "out" / "results.csv")
    st = {r[cols.index("u0")]: (r[cols.index("status")], r[cols.index("message")]) for r in rows}
    assert st["0.0"] == ("completed", "")
    assert st["10000.0"][0] == "failed" and "not finite (diverged)" in st["10000.0"][1], st
    err = capsys.readouterr().err
    assert "run 1 failed: unit 'vehicle' failed in doStep" in err


def test_coarse_approach_and_kept_runs(tmp_path):
    """approach: coarse runs the monolithic reference; keep_runs writes each run's signals
    and metadata. The peak depth error of a vehicle released 5 cm off its depth reference
    at rest is the initial 5 cm exactly (the PD only brings it back over 0.2 s)."""
    from uvmms.study import load_study, run_study

    s = load_study(_study(tmp_path / "m.yaml", [0.05], [0.0], approach="coarse", keep_runs=True, stop_time=0.2))
    res = run_study(s, tmp_path / "out", workers=0)
    (row,) = res.rows
    assert row["status"] == "completed" and row["metrics"]["depth_max"] == 0.05
    kept = tmp_path / "out" / "runs" / s.runs[0].hashes["input_sha256"][:16]
    assert (kept / "signals.csv").read_text().splitlines()[0].startswith("time,")
    assert json.loads((kept / "metadata.json").read_text())["status"] == "completed"


def test_run_past_its_timeout_is_a_failed_row(cluster, tmp_path):
    """The process of a run that passes the study's timeout is ended; its row says so and
    the worker goes on (the next test runs on it)."""
    from uvmms.study import load_study, run_study

    res = run_study(load_study(_study(tmp_path / "t.yaml", [0.0], [0.0], timeout=0.2)), tmp_path / "out",
                    scheduler=cluster)
    assert [r["status"] for r in res.rows] == ["failed"] and "timed out after 0.2 s" in res.rows[0]["message"]


def test_killed_worker_loses_nothing(cluster, sequential, tmp_path):
    """Killing one worker's process (SIGKILL) while it runs a study's run, after another
    run has finished: the scheduler reruns the lost run (on the other worker or the one its
    nanny restarts), the study completes, the finished run is kept, and every row equals
    the sequential run (bit for bit)."""
    from dask.distributed import Client

    from uvmms.study import load_study, run_study

    addr = cluster
    out = tmp_path / "out"
    study = load_study(_study(tmp_path / "k.yaml", Z0[:3], [0.05]))  # 3 of the 8 runs above
    killed = {}

    def killer():
        deadline = time.monotonic() + 120
        with Client(addr, timeout="30s") as c:
            pids = c.run(os.getpid)
            while time.monotonic() < deadline and not killed:
                if (out / "runs.jsonl").is_file() and (out / "runs.jsonl").read_text().strip():
                    busy = [w for w, keys in c.processing().items() if keys]
                    if busy:
                        killed["finished_before"] = (out / "runs.jsonl").read_text().splitlines()
                        os.kill(pids[busy[0]], signal.SIGKILL)
                        killed["worker"] = busy[0]
                        return
                time.sleep(0.05)

    th = threading.Thread(target=killer)
    th.start()
    res = run_study(study, out, scheduler=addr)
    th.join()
    assert killed, "no worker was busy once a run had finished: nothing was killed"
    assert [r["status"] for r in res.rows] == ["completed"] * 3, [r["message"] for r in res.rows]
    for r in res.rows:
        assert r["metrics"] == sequential[r["input_sha256"]]["metrics"]
    kept = {json.loads(line)["input_sha256"] for line in killed["finished_before"]}
    assert kept <= {r["input_sha256"] for r in res.rows}
    assert len((out / "runs.jsonl").read_text().splitlines()) == 3  # each run recorded once


def test_ctrl_c_keeps_finished_runs(tmp_path):
    """`uvmms study` interrupted (SIGINT) once a run has finished: exit code 130, the
    finished run in the table (a second call skipping it is checked on the cluster above)."""
    from uvmms.study.table import read_csv

    p = _study(tmp_path / "c.yaml", [0.0, 0.05, 0.1], [0.0], stop_time=0.2)
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "uvmms", "study", str(p), "--out", str(out), "--workers", "0", "--quiet"]
    # SIGINT at its default (a test run started in the background of a shell has it ignored)
    proc = subprocess.Popen(cmd, cwd=ROOT, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if (out / "runs.jsonl").is_file() and (out / "runs.jsonl").read_text().strip():
            proc.send_signal(signal.SIGINT)
            break
        time.sleep(0.05)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "interrupted (SIGINT)" in err
    cols, rows = read_csv(out / "results.csv")
    assert 1 <= len(rows) < 3 and all(r[cols.index("status")] == "completed" for r in rows)
    stored = [json.loads(line) for line in (out / "runs.jsonl").read_text().splitlines()]
    assert {r["input_sha256"] for r in stored} == {r[cols.index("input_sha256")] for r in rows}


def test_sobol_study_writes_indices_of_its_table(tmp_path):
    """A study sampled for Sobol indices (2 parameters, 2 base points: 8 monolithic runs of
    0.1 s) writes sobol.csv with S1 and ST of each (metric, parameter), the estimator's on
    the table's metric column in run order, and its plots."""
    import csv

    from uvmms.study import load_study, run_study
    from uvmms.study.sobol import sobol_indices

    s = load_study(_study(tmp_path / "s.yaml", [0.0], [0.0], approach="coarse", stop_time=0.1, parameters=[
        {"name": "z0", "path": "scenario.initial_state.vehicle.position[2]",
         "distribution": {"type": "uniform", "low": -0.1, "high": 0.1}},
        {"name": "w0", "path": "scenario.initial_state.vehicle.twist[5]",
         "distribution": {"type": "normal", "mean": 0.0, "std": 0.05}}],
        sampling={"method": "sobol", "samples": 2, "seed": 5, "sobol_indices": True},
        metrics={"depth_max": {"summary": "depth_hold.max_error"}, "pitch_peak": {"expr": "max(abs(vehicle.pitch))"}}))
    res = run_study(s, tmp_path / "out", workers=0)
    assert len(res.rows) == 8 and all(r["status"] == "completed" for r in res.rows)
    with open(tmp_path / "out" / "sobol.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert {(r["metric"], r["parameter"]) for r in rows} == {(m, p) for m in ("depth_max", "pitch_peak")
                                                              for p in ("z0", "w0")}
    want = sobol_indices([r["metrics"]["depth_max"] for r in res.rows], 2, seed=5)
    got = {r["parameter"]: r for r in rows if r["metric"] == "depth_max"}
    assert [float(got[p]["S1"]) for p in ("z0", "w0")] == list(want["S1"])
    assert [float(got[p]["ST"]) for p in ("z0", "w0")] == list(want["ST"])
    assert (tmp_path / "out" / "sobol_depth_max.png").is_file()
    assert (tmp_path / "out" / "depth_max_histogram.png").is_file()
