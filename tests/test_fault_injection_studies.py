"""Fault injection, second pass (issue 22): studies, validation and result readers.

Each bad case of the pass that found them is one test here: a study's local cluster that
another process tried to use, names that reached outside the output folder, designs
that ended in MemoryError, a metric that failed every run, two studies into one folder,
a study on a full disk, a payload, a seed, joint stops and a pick-up that passed
validation and failed mid-run, and the readers of `animate` and `compare`. Every refusal
is one line naming the file (or argument) and the field, no traceback. (The cases of
archives, FMU state and code caches, and of memory per simulated time, are tested with
their fixes: tests/test_archives*.py, tests/test_fmu_state.py, the memory tests.)

Commands that load no FMU run in this process; the coarse approach (no FMU) serves the
study runs; what needs a process of its own (a file-size limit, a memory measurement, a
Dask cluster) runs in a subprocess.
"""
from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from tests.conftest import PAPER_SYSTEM, ROOT
from tests.test_fault_injection import PAPER, _arm, _mutated, _write_yaml, assert_one_line
from uvmms.results import write_csv, write_metadata

SC66 = ROOT / "scenarios" / "paper_6_6.yaml"
PICKUP = yaml.safe_load((ROOT / "scenarios" / "payload_pickup.yaml").read_text())


def _study_doc(name="s", **over) -> dict:
    """Scenario 6.6 through the monolithic reference for 0.1 s (50 steps of 2 ms), three
    initial depths: about 0.2 s a run once the kernels are compiled."""
    doc = {"format": "uvmms-study/1", "name": name, "scenario": str(SC66), "stop_time": 0.1, "approach": "coarse",
           "parameters": [{"name": "z0", "path": "scenario.initial_state.vehicle.position[2]",
                           "values": [0.0, 0.01, 0.02]}],
           "metrics": {"depth_peak": {"expr": "max(abs(vehicle.p_3))"},
                       "pitch_peak": {"expr": "max(abs(vehicle.pitch))"}}}
    doc.update(over)
    return doc


def _study(tmp_path, name="s", **over) -> Path:
    return _write_yaml(tmp_path / f"{name if '/' not in name else 'study'}.yaml", _study_doc(name, **over))


def _files(base: Path) -> set:
    return {p for p in base.rglob("*")}


# ------------------------------------------------------------------ names that become paths
NAME_CASES = [  # (what the study file changes, the field named)
    (dict(name="../escaped"), "name"),
    (dict(name="/tmp/abs"), "name"),
    (dict(name="a\nb"), "name"),
    (dict(name=".hidden"), "name"),
    (dict(name="x" * 65), "name"),
    (dict(metrics={"../../evil": {"expr": "max(vehicle.p_3)"}}), "metrics['../../evil']"),
    (dict(metrics={"sub/plot": {"expr": "max(vehicle.p_3)"}}), "metrics['sub/plot']"),
    (dict(metrics={"run": {"expr": "max(vehicle.p_3)"}}), "metrics.run"),  # a column of the table already
    (dict(metrics={"z0": {"expr": "max(vehicle.p_3)"}}), "metrics.z0"),  # a parameter's name
    (dict(parameters=[{"name": "../p", "path": "scenario.initial_state.vehicle.position[2]", "values": [0.0]}]),
     "parameters[0].name"),
]


@pytest.mark.parametrize("over,field", NAME_CASES, ids=[f for _, f in NAME_CASES])
def test_names_are_checked_before_they_become_paths(cli, tmp_path, monkeypatch, over, field):
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)  # the default --out is results/<name>, relative to here
    path = _write_yaml(tmp_path / "study.yaml", _study_doc(**over))
    before = _files(tmp_path)
    code, lines, _ = cli("study", path, "--workers", "0")
    assert code == 2
    assert_one_line(code, lines, path, field + ":")
    assert _files(tmp_path) == before  # nothing written, inside or outside results/


def test_a_file_stem_that_is_no_name_needs_a_name(cli, tmp_path):
    doc = _study_doc()
    del doc["name"]
    path = _write_yaml(tmp_path / "my study.yaml", doc)
    assert_one_line(*cli("study", path, "--workers", "0")[:2], path, "name:", "default: the file's stem")


# ------------------------------------------------------------------ a study's size
_SIZE = """
import sys
sys.path.insert(0, {root!r})
from uvmms.cli import main


def peak_kb():
    # VmHWM: this process image's peak RSS (getrusage's ru_maxrss would carry over the
    # peak of the forked pytest process across exec)
    with open("/proc/self/status") as fh:
        return next(int(line.split()[1]) for line in fh if line.startswith("VmHWM:"))


for path in sys.argv[1:]:
    code = main(["study", path, "--workers", "0", "--out", path + ".out"])
    print(code, peak_kb(), flush=True)  # the peak so far
"""
_GRID = {"name": "z0", "path": "scenario.initial_state.vehicle.position[2]"}
_AXES = ["scenario.initial_state.vehicle.position[0]", "scenario.initial_state.vehicle.position[1]",
         "scenario.initial_state.vehicle.position[2]", "scenario.initial_state.vehicle.twist[0]"]
SIZE_CASES = {  # name -> (study file changes, the field named)
    "grid of 1e9": (dict(parameters=[{**_GRID, "grid": {"low": 0, "high": 1, "num": 1_000_000_000}}]),
                    "parameters[0].grid.num"),
    "four grids of 1000": (dict(parameters=[{"name": f"x{i}", "path": p, "grid": {"low": 0, "high": 0.01,
                                                                               "num": 1000}}
                                            for i, p in enumerate(_AXES)]), "parameters"),
    "samples 1e9": (dict(parameters=[{**_GRID, "distribution": {"type": "uniform", "low": 0, "high": 0.1}}],
                         sampling={"samples": 1_000_000_000}), "sampling.samples"),
    "samples 1e9 as a float": (dict(parameters=[{**_GRID, "distribution": {"type": "normal", "mean": 0,
                                                                          "std": 0.01}}],
                                    sampling={"samples": 1e9}), "sampling.samples"),
    "Saltelli's design": (dict(parameters=[{"name": f"x{i}", "path": p,
                                            "distribution": {"type": "uniform", "low": 0, "high": 0.01}}
                                           for i, p in enumerate(_AXES)],
                               sampling={"samples": 2000, "sobol_indices": True}), "sampling.samples"),
}


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="needs Linux /proc (VmHWM)")
def test_oversized_studies_are_refused_in_one_line_under_200_mb(tmp_path):
    paths = [_write_yaml(tmp_path / f"size{i}.yaml", _study_doc(f"size{i}", **over))
             for i, (over, _) in enumerate(SIZE_CASES.values())]
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-c", _SIZE.format(root=str(ROOT)), *map(str, paths)], cwd=tmp_path,
                       capture_output=True, text=True, timeout=300)
    took = time.perf_counter() - t0
    assert r.returncode == 0, r.stderr
    out = [line.split() for line in r.stdout.splitlines()]
    err = [line for line in r.stderr.splitlines() if line.strip()]
    assert "Traceback" not in r.stderr and len(err) == len(paths), r.stderr  # one line each
    for (code, maxrss_kb), line, path, (name, (_, field)) in zip(out, err, paths, SIZE_CASES.items()):
        assert code == "2", (name, line)
        assert line.startswith(f"{path}: {field}: ") and "at most 10000" in line, (name, line)
        # the peak RSS of the whole process (Python, numpy, scipy, the readers) while refusing;
        # the old code reached 3.4 GB before its MemoryError
        assert int(maxrss_kb) < 200 * 1024, (name, maxrss_kb)
        assert not Path(str(path) + ".out").exists()
    assert took < 120  # (measured ~5 s: nothing of the design is made)


def test_a_study_at_the_limit_is_sized_and_one_more_run_is_refused(tmp_path):
    from uvmms.study import spec

    grids = [spec.Parameter("a", ("p",), False, tuple(range(100))),
             spec.Parameter("b", ("p",), False, tuple(range(spec.MAX_RUNS // 100)))]
    rd = spec._Reader("x")
    assert spec._size(rd, grids, 1, 1) == spec.MAX_RUNS and not rd.problems  # at the limit: not refused
    doc = _study_doc(parameters=[{**_GRID, "grid": {"low": 0, "high": 0.01, "num": 100}},
                                 {"name": "x0", "path": _AXES[0],
                                  "grid": {"low": 0, "high": 0.01, "num": spec.MAX_RUNS // 100 + 1}}])
    with pytest.raises(spec.StudyFileError, match=r"parameters: the grids and lists make 100 x 101 = 1.01e\+04 runs"):
        spec.load_study(_write_yaml(tmp_path / "one_more.yaml", doc))


# ------------------------------------------------------------------ metrics that fail
def test_a_failing_metric_is_nan_in_its_own_column_only(cli, tmp_path):
    metrics = {"depth_peak": {"expr": "max(abs(vehicle.p_3))"},
               "overflow": {"expr": "9**9**9**9"},  # old: OverflowError failed every run, all metrics NaN
               "domain": {"expr": "log(min(abs(vehicle.p_3)) - 1)"},
               "by_zero": {"expr": "max(vehicle.p_3) / 0"},
               "pitch_peak": {"expr": "max(abs(vehicle.pitch))"}}
    path = _study(tmp_path, "metrics", metrics=metrics)
    t0 = time.perf_counter()
    code, lines, _ = cli("study", path, "--workers", "0", "--out", tmp_path / "out", "--quiet")
    assert code == 0 and not lines, lines
    rows = [json.loads(s) for s in (tmp_path / "out" / "runs.jsonl").read_text().splitlines()]
    assert len(rows) == 3 and all(r["status"] == "completed" for r in rows)
    for r in rows:
        m = r["metrics"]
        assert math.isfinite(m["depth_peak"]) and math.isfinite(m["pitch_peak"])
        assert all(math.isnan(m[k]) for k in ("overflow", "domain", "by_zero"))
        assert set(r["metric_problems"]) == {"overflow", "domain", "by_zero"}
        assert "overflow" in r["metric_problems"]["overflow"]
        assert "divide by zero" in r["metric_problems"]["by_zero"]
    z = sorted(r["metrics"]["depth_peak"] for r in rows)
    assert z[2] == pytest.approx(0.02, abs=1e-3)  # the depth parameter reached the run
    header, *table = (tmp_path / "out" / "results.csv").read_text().splitlines()
    assert "overflow: metric 'overflow': cannot be computed: overflow" in table[0]
    assert time.perf_counter() - t0 < 120


@pytest.mark.parametrize("expr,words", [("9**9**9**9", "overflow"), ("-" * 500 + "1", "nested more than"),
                                        ("((((((((((" * 30 + "1" + "))))))))))" * 30, "nested"),
                                        ("exp(exp(exp(exp(1e3))))", "overflow")])
def test_metric_evaluation_is_bounded(expr, words):
    from uvmms.study import metrics as mt

    x = {"a": np.linspace(0.0, 1.0, 100_001)}
    t0 = time.perf_counter()
    with pytest.raises(mt.MetricError, match=words):
        mt.evaluate(mt.parse_expression(expr), x)
    assert time.perf_counter() - t0 < 1.0  # (measured < 1 ms)


# ------------------------------------------------------------------ the output folder
_HOLD = """
import sys, time
sys.path.insert(0, {root!r})
from uvmms.study.output import OutputLock
with OutputLock(sys.argv[1]):
    print("held", flush=True)
    time.sleep(120)
"""


def test_two_studies_into_one_out_the_second_is_refused(cli, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    holder = subprocess.Popen([sys.executable, "-c", _HOLD.format(root=str(ROOT)), str(out)],
                              stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        code, lines, _ = cli("study", _study(tmp_path), "--workers", "0", "--out", out)
        assert_one_line(code, lines, f"--out {out}", "another study is writing there", f"pid {holder.pid}")
        assert sorted(p.name for p in out.iterdir()) == ["study.lock"]  # nothing of the second study
    finally:
        holder.kill()
        holder.wait()
    from uvmms.study.output import OutputLock

    with OutputLock(out):  # the lock ended with its process: no stale lock
        pass


_FULL = """
import resource, signal, sys
sys.path.insert(0, {root!r})
from uvmms.cli import main
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a write past the limit fails with EFBIG instead
resource.setrlimit(resource.RLIMIT_FSIZE, (int(sys.argv[1]), resource.RLIM_INFINITY))
sys.exit(main(["study", sys.argv[2], "--workers", "0", "--out", sys.argv[3], "--quiet"]))
"""


def test_a_full_temporary_folder_names_the_file(tmp_path):
    """A file-size limit (RLIMIT_FSIZE, in a process of its own) stands for a full disk:
    the first file the study writes that is larger than 900 bytes is the resolved system
    file of its nominal run, in a temporary folder (old: a traceback ending in OSError)."""
    study = _study(tmp_path, "full")
    r = subprocess.run([sys.executable, "-c", _FULL.format(root=str(ROOT)), "900", str(study),
                        str(tmp_path / "out")], capture_output=True, text=True, timeout=600)
    lines = [x for x in r.stderr.splitlines() if x.strip()]
    assert_one_line(r.returncode, lines, "uvmms-study-", "paper_uvmms.yaml: cannot write it: File too large")
    assert r.returncode == 2


@pytest.mark.parametrize("victim", ["runs.jsonl", "results.csv", "report.txt", "depth_peak_vs_parameters.png"])
def test_a_study_on_a_full_disk_names_the_file(cli, tmp_path, monkeypatch, victim):
    """ENOSPC injected at the write of one file of --out, where the real code writes it
    (old: "[Errno 28] No space left on device", no file named). The runs written before
    stay whole and no half-written table is left behind."""
    import builtins
    import errno
    import io

    real_open = builtins.open

    class Full:
        def __init__(self, fh):
            self.fh = fh

        def __getattr__(self, name):
            return getattr(self.fh, name)

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.fh.close()

        def write(self, data):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    def full_open(file, mode="r", *args, **kwargs):
        fh = real_open(file, mode, *args, **kwargs)
        name = Path(str(file)).name if isinstance(file, (str, os.PathLike)) else ""
        return Full(fh) if victim in name and any(m in mode for m in "wa") else fh

    out = tmp_path / "out"
    study = _study(tmp_path, "full")
    assert cli("validate", SC66)[0] == 0  # (the kernels compiled before the disk is full)
    monkeypatch.setattr(builtins, "open", full_open)
    monkeypatch.setattr(io, "open", full_open)  # (Path.write_text's)
    code, lines, _ = cli("study", study, "--workers", "0", "--out", out, "--quiet")
    monkeypatch.undo()
    assert_one_line(code, lines, f"{out / victim}: cannot write it: No space left on device [Errno 28]")
    assert code == 2
    text = (out / "runs.jsonl").read_text() if (out / "runs.jsonl").exists() else ""
    assert all(json.loads(s)["status"] == "completed" for s in text.splitlines())
    assert len(text.splitlines()) == (0 if victim == "runs.jsonl" else 3)
    assert not [p for p in out.iterdir() if p.name.endswith(".tmp")]


# ------------------------------------------------------------------ the local cluster is the user's
_FOREIGN = """
import sys
from pathlib import Path
from distributed import Client
from distributed.security import Security
victim, ports = sys.argv[1], sys.argv[2:]
ran = []
for port in ports:
    addr = f"tls://127.0.0.1:{port}"
    for how, address, sec in (("plain tcp", addr.replace("tls://", "tcp://"), None),
                              ("TLS without the study's certificate", addr, Security.temporary())):
        try:  # as a client of a scheduler: code run on its workers as the study's user
            with Client(address, security=sec, timeout="5s") as c:
                c.submit(Path(victim).touch).result(timeout=10)
            ran.append((port, how))
        except Exception as exc:
            print(port, how, "refused:", type(exc).__name__, flush=True)
print("ran:", ran, flush=True)
"""


def _listening(pid: int) -> list[int]:
    """The ports that process ``pid`` and its children listen on."""
    import psutil

    ports = []
    try:
        procs = [psutil.Process(pid), *psutil.Process(pid).children(recursive=True)]
    except psutil.Error:
        return []
    for p in procs:
        try:
            ports += [c.laddr.port for c in p.net_connections("inet") if c.status == psutil.CONN_LISTEN]
        except psutil.Error:
            pass
    return sorted(set(ports))


def _http(port: int, path: str = "/health") -> str | None:
    """The status line of an HTTP GET to ``port`` on 127.0.0.1, None if it is no HTTP server."""
    import socket

    with socket.create_connection(("127.0.0.1", port), timeout=5) as s:
        s.sendall(f"GET {path} HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n".encode())
        try:
            first = s.recv(200).decode(errors="replace")
        except (TimeoutError, OSError):
            return None
    return first.splitlines()[0] if first.startswith("HTTP/") else None


@pytest.mark.integration
def test_a_foreign_process_cannot_use_a_running_studys_cluster(tmp_path):
    """While `uvmms study` runs its local cluster, another process connects to its
    scheduler's port, once as a plain Dask client and once over TLS with a certificate of
    its own, and tries to make the workers write a file: both are refused, nothing runs
    (the old cluster ran it: plain TCP, no authentication). The scheduler's HTTP server
    serves nothing (old: health, metrics, the cluster's state as JSON). The study completes."""
    doc = _study_doc("tls", stop_time=2.0)  # ~1000 steps a run: the cluster stays up a while
    path = _write_yaml(tmp_path / "tls.yaml", doc)
    out, victim = tmp_path / "out", tmp_path / "foreign-code-ran"
    study = subprocess.Popen([sys.executable, "-m", "uvmms", "study", str(path), "--workers", "1", "--out", str(out),
                              "--quiet"], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 240
        ports = []
        # the scheduler, its HTTP server and the nanny in the study's process; the worker
        # and its HTTP server in the nanny's child
        while time.monotonic() < deadline and study.poll() is None and len(ports) < 5:
            time.sleep(0.2)
            ports = _listening(study.pid)
        assert len(ports) >= 5, study.communicate(timeout=60) if study.poll() is not None else ports
        http = {p: _http(p) for p in ports}
        dask_ports = [p for p in ports if http[p] is None]
        assert len(dask_ports) >= 3, http  # scheduler, nanny, worker
        assert all(http[p].split()[1] == "404" for p in ports if p not in dask_ports), http
        f = subprocess.run([sys.executable, "-c", _FOREIGN, str(victim), *map(str, dask_ports)],
                           capture_output=True, text=True, timeout=300)
        assert "ran: []" in f.stdout and f.stdout.count("refused") == 2 * len(dask_ports), (f.stdout, f.stderr)
        assert not victim.exists()
        _, err = study.communicate(timeout=300)
    finally:
        if study.poll() is None:
            study.kill()
            study.communicate()
    assert study.returncode == 0, err
    rows = [json.loads(s) for s in (out / "runs.jsonl").read_text().splitlines()]
    assert len(rows) == 3 and all(r["status"] == "completed" for r in rows)


def test_the_local_cluster_speaks_tls_on_loopback_only():
    pytest.importorskip("distributed")
    from uvmms.study.execute import _client

    client, cluster = _client(None, 1)
    try:
        addr = cluster.scheduler_address
        assert addr.startswith("tls://127.0.0.1:")
        assert all(w.startswith("tls://127.0.0.1:") for w in client.scheduler_info()["workers"])
        assert client.submit(sum, [1, 2]).result(timeout=60) == 3  # the study's own client works
    finally:
        client.close()
        cluster.close()


# ------------------------------------------------------------------ validation
def _pickup(tmp_path, mutate, name="payload.yaml") -> Path:
    d = json.loads(json.dumps(PICKUP))
    d["system"] = str(PAPER_SYSTEM)
    mutate(d)
    return _write_yaml(tmp_path / name, d)


def _with_stops(tmp_path, lower, upper) -> str:
    sysd = _mutated(PAPER, lambda d: _arm(d, 0)["joints"][0].update(
        limits={"lower": lower, "upper": upper, "stiffness": 100.0}))
    return str(_write_yaml(tmp_path / "stops.yaml", sysd))


def _body(mass, radius):
    return {"mass": mass, "inertia": [[1e-3, 0, 0], [0, 1e-3, 0], [0, 0, 1e-3]], "center_of_gravity": [0, 0, 0],
            "shape": {"type": "sphere", "radius": radius, "drag_coefficient": 0.0}}


VALIDATION_CASES = {  # name -> (make(tmp_path) -> the file to validate, the field, words of the message)
    # 1e6 kg passed and failed mid-run with "input QA_* is not a unit quaternion"
    "payload of 1e6 kg": (lambda t: _pickup(t, lambda d: d["payload"]["body"].update(mass=1e6)),
                          "payload.body.mass", "denser than any metal"),
    "payload 35 times the vehicle": (lambda t: _pickup(t, lambda d: d["payload"].update(body=_body(400.0, 0.4))),
                                     "payload.body.mass", "times the vehicle's mass"),
    "payload past the arm's efforts": (lambda t: _pickup(t, lambda d: d["payload"].update(body=_body(15.0, 0.1))),
                                       "payload.body.mass", "times its effort limit"),
    "pick-up after the stop time": (lambda t: _pickup(t, lambda d: d["payload"].update(pickup_time=5.0,
                                                                                      release_time=6.0)),
                                    "payload.pickup_time", "not before stop_time"),
    # 2**80 passed and gave an FMU-run traceback, leaving metadata "running"
    "seed of 2**80": (lambda t: _pickup(t, lambda d: d.update(current={
        "type": "gauss_markov", "std": [0.01, 0, 0], "mu": [0.1, 0.1, 0.1], "seed": 2 ** 80})),
        "current.seed", "non-negative integer up to 2147483647"),
    "seed of -1": (lambda t: _pickup(t, lambda d: d.update(current={
        "type": "gauss_markov", "std": [0.01, 0, 0], "mu": [0.1, 0.1, 0.1], "seed": -1})), "current.seed", "non-negative integer"),
    "stops in degrees": (lambda t: Path(_with_stops(t, -170.0, 170.0)), "manipulators[0].joints[0].limits.lower",
                         "degrees?"),
    "start outside the stops": (lambda t: _pickup(t, lambda d: (
        d.update(system=_with_stops(t, -1.0, 1.0)),
        d.setdefault("initial_state", {}).update(arms={"arm1": {"q": [1.5, 0, 0]}}))),
        "initial_state.arms.arm1.q[0]", "outside joint 1's stops [-1, 1]"),
}


@pytest.mark.parametrize("case", list(VALIDATION_CASES))
def test_validation_catches(cli, tmp_path, case):
    make, field, words = VALIDATION_CASES[case]
    path = make(tmp_path)
    code, lines, _ = cli("validate", path)
    assert_one_line(code, lines, field + ":", words)
    if "scenario" in path.read_text()[:200] or "payload" in path.read_text() or "current" in path.read_text():
        # the run stops before anything is built or written
        code, lines, _ = cli("run", path, "--approach", "coarse", "--out", tmp_path / "out", "--quiet")
        assert_one_line(code, lines, field + ":")
        assert not (tmp_path / "out").exists()


def test_plausible_payloads_still_pass(cli, tmp_path):
    for i, (mass, radius) in enumerate([(0.5235987756, 0.05), (2.0, 0.05), (5.0, 0.1)]):
        path = _pickup(tmp_path, lambda d: d["payload"].update(body=_body(mass, radius)), f"ok{i}.yaml")
        code, lines, _ = cli("validate", path)
        assert code == 0, lines


# ------------------------------------------------------------------ result readers
def _run_folder(tmp_path, meta) -> Path:
    folder = tmp_path / "run"
    folder.mkdir()
    cols = ["time", "vehicle.p_1", "vehicle.p_2", "vehicle.p_3", "vehicle.roll", "vehicle.pitch", "vehicle.yaw",
            *[f"arm{k}.q_{j}" for k in range(1, 5) for j in range(1, 4)]]
    t = np.arange(0, 0.1001, 0.01)
    data = np.zeros((len(t), len(cols)))
    data[:, 0] = t
    write_csv(folder / "signals.csv", cols, ["s"] + ["m"] * 3 + ["rad"] * (len(cols) - 4), data)
    if isinstance(meta, (str, bytes)):
        (folder / "metadata.json").write_text(meta)
    else:
        write_metadata(folder / "metadata.json", meta)
    return folder


def test_animate_a_run_with_a_torn_last_row(cli, tmp_path):
    folder = _run_folder(tmp_path, {"status": "interrupted", "system": str(PAPER_SYSTEM)})
    with open(folder / "signals.csv", "a") as fh:
        fh.write("0.11,0.0,0.0")  # a run killed while writing its row (old: IndexError traceback)
    code, lines, out = cli("animate", folder, "--html", "--out", tmp_path / "anim")
    assert code == 0, lines
    assert lines == [f"note: {folder / 'signals.csv'}: its last row (row 14) is cut short and was left out"]
    assert (tmp_path / "anim" / "animation.html").is_file()


@pytest.mark.parametrize("meta,words", [("[1, 2, 3]", "expected a JSON object (the run's metadata), got a JSON list"),
                                        ('"text"', "got a JSON str"),
                                        ('{"system": 5}', "field 'system': 5 is not a path"),
                                        ('{"system": ["a"]}', "is not a path")])
def test_animate_a_run_whose_metadata_is_not_an_object(cli, tmp_path, meta, words):
    folder = _run_folder(tmp_path, meta)
    code, lines, _ = cli("animate", folder, "--html", "--out", tmp_path / "anim")
    assert_one_line(code, lines, folder / "metadata.json", words)
    assert not (tmp_path / "anim").exists()


def test_compare_with_no_common_signal_is_an_error(cli, tmp_path):
    t = np.arange(0, 0.101, 0.01)
    a, b, c = tmp_path / "a.csv", tmp_path / "b.csv", tmp_path / "c.csv"
    write_csv(a, ["time", "vehicle.p_3"], ["s", "m"], np.column_stack([t, t]))
    write_csv(b, ["time", "arm1.q_1"], ["s", "rad"], np.column_stack([t, t]))
    write_csv(c, ["time", "vehicle.p_3"], ["s", "mm"], np.column_stack([t, 1e3 * t]))
    code, lines, out = cli("compare", a, b)  # old: exit 0 and an empty table
    assert_one_line(code, lines, a, b, "nothing to compare", "no signal besides time is in both")
    assert "max |a-b|" not in out
    code, lines, _ = cli("compare", a, c)
    assert_one_line(code, lines, "nothing to compare", "other units (vehicle.p_3)")
    code, lines, _ = cli("compare", a, a)
    assert code == 0 and not lines
