"""Fault injection: no run is lost or misleading.

Generated bad system files, scenario files, SSP packages and command-line arguments: each
gives exactly one message line naming the file (or argument) and the field, exit code 1
or 2, no traceback, and leaves the results written earlier as they were. Then the faults
of the host: a full disk, a read-only --out, SIGTERM and SIGINT during runs and during
FMU initialisation, runs and FMU builds racing on one folder or cache, damaged caches,
a compare of a partial run, and a task reference out of reach.

Commands that load no FMU run in this process (``uvmms.cli.main``); runs through the FMUs
run in subprocesses with a short stop time, on the FMUs of the user's cache.
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import signal
import subprocess
import sys
import threading
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest
import yaml

from orchestrator.recording import read_csv
from tests.conftest import PAPER_SYSTEM, ROOT
from uvmms.cli import main
from uvmms.results import write_csv, write_metadata

PAPER = yaml.safe_load(PAPER_SYSTEM.read_text())
SC65 = yaml.safe_load((ROOT / "scenarios" / "paper_6_5.yaml").read_text())
SC66 = ROOT / "scenarios" / "paper_6_6.yaml"


# ------------------------------------------------------------------------------ helpers
@pytest.fixture(scope="module")
def earlier(tmp_path_factory):
    """An --out folder holding an earlier run; every failing command must leave it as it was."""
    base = tmp_path_factory.mktemp("earlier")
    folder = base / "paper_6_5-coarse-20250101-000000"
    folder.mkdir()
    write_csv(folder / "signals.csv", ["time", "vehicle.p_3"], ["s", "m"], np.array([[0.0, 0.0], [0.01, 1e-4]]))
    write_metadata(folder / "metadata.json", {"status": "completed", "last_time": 0.01})
    return base


def _snapshot(base: Path) -> dict:
    return {str(p.relative_to(base)): (p.read_bytes() if p.is_file() else None) for p in sorted(base.rglob("*"))}


def assert_one_line(code, lines, *needles):
    """Exit code 1 or 2, exactly one message line, no traceback, every needle in it."""
    assert code in (1, 2), (code, lines)
    assert len(lines) == 1, lines
    assert "Traceback" not in lines[0]
    for n in needles:
        assert str(n) in lines[0], (n, lines[0])


def _write_yaml(path: Path, data) -> Path:
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _mutated(data, mutate):
    d = json.loads(json.dumps(data))  # a deep copy of plain YAML data
    mutate(d)
    return d


def _arm(d, k):
    return d["manipulators"][k]


def _body(d):
    return d["vehicle"]["body"]


def _set(path_keys, value):
    def mutate(d):
        obj = d
        for k in path_keys[:-1]:
            obj = obj[k]
        obj[path_keys[-1]] = value
    return mutate


# ------------------------------------------------------------------ bad system files
SYSTEM_CASES = [
    # huge finite numbers: 1e308 overflowed in eigvalsh (old: a LinAlgError traceback)
    (_set(["vehicle", "body", "mass"], 1e308), "vehicle.body.mass"),
    (_set(["vehicle", "body", "inertia"], [1e308, 1.0, 1.0]), "vehicle.body.inertia[0]"),
    (_set(["vehicle", "body", "inertia"], [[1e308, 0, 0], [0, 1, 0], [0, 0, 1]]), "vehicle.body.inertia[0][0]"),
    (_set(["vehicle", "body", "volume"], 1e300), "vehicle.body.volume"),
    (_set(["vehicle", "body", "mass"], "abc"), "vehicle.body.mass"),
    (_set(["vehicle", "body", "mass"], -1.0), "vehicle.body.mass"),
    (_set(["vehicle", "body", "mass"], float("nan")), "vehicle.body.mass"),
    (_set(["vehicle", "body", "mass"], float("inf")), "vehicle.body.mass"),
    (_set(["vehicle", "body", "mass"], [1.0, 2.0]), "vehicle.body.mass"),
    (_set(["vehicle", "body", "inertia"], [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]), "vehicle.body.inertia"),
    (_set(["vehicle", "body", "inertia"], [1.0, 1.0, 3.0]), "vehicle.body.inertia"),  # triangle inequality
    (_set(["vehicle", "body", "center_of_gravity"], [0, 0]), "vehicle.body.center_of_gravity"),
    (lambda d: d["vehicle"]["thrusters"]["configuration"].pop(), "vehicle.thrusters.configuration"),
    (lambda d: d["vehicle"]["thrusters"].update(min_force=10.0, max_force=-10.0), "vehicle.thrusters"),
    (lambda d: _arm(d, 0)["joints"][0].update(type="spherical"), "manipulators[0].joints[0].type"),
    (lambda d: _arm(d, 0)["joints"][0].update(effort_limit=0), "manipulators[0].joints[0].effort_limit"),
    (lambda d: _arm(d, 0)["joints"][0].setdefault("dh", {}).update(alpha="pi/0"),
     "manipulators[0].joints[0].dh.alpha"),
    (lambda d: _arm(d, 0)["joints"][0].setdefault("dh", {}).update(a="2**1000"), "manipulators[0].joints[0].dh.a"),
    (lambda d: _arm(d, 0).update(joints=[]), "manipulators[0].joints"),
    (lambda d: _arm(d, 0).update(name="1arm"), "manipulators[0].name"),
    # arm names that collide with unit names passed validation and crashed the run
    (lambda d: _arm(d, 0).update(name="vehicle"), "manipulators[0].name"),
    (lambda d: _arm(d, 0).update(name="references"), "manipulators[0].name"),
    (lambda d: _arm(d, 0).update(name="vehicle_controller"), "manipulators[0].name"),
    (lambda d: _arm(d, 1).update(name="arm1_controller"), "manipulators[1].name"),
    (lambda d: (_arm(d, 0).update(name="a"), _arm(d, 1).update(name="a_controller")), "manipulators[1].name"),
    (lambda d: (_arm(d, 0).update(name="a_controller"), _arm(d, 1).update(name="a")), "manipulators[1].name"),
    (lambda d: _arm(d, 1).update(name="ARM1"), "manipulators[1].name"),  # the same file name ignoring case
    (lambda d: d.update(bogus=1), "bogus"),
    (lambda d: d.update(format="uvmms-system/9"), "format"),
    (lambda d: d.update(manipulators={"arm1": 1}), "manipulators"),
    (_set(["environment", "gravity"], -9.81), "environment.gravity"),
    (_set(["environment", "fluid_velocity"], [0, 0]), "environment.fluid_velocity"),
]


@pytest.mark.parametrize("mutate,field", SYSTEM_CASES)
def test_bad_system_file(cli, tmp_path, earlier, mutate, field):
    path = _write_yaml(tmp_path / "bad_system.yaml", _mutated(PAPER, mutate))
    before = _snapshot(earlier)
    assert_one_line(*cli("validate", path)[:2], path, field + ":")
    assert _snapshot(earlier) == before


def _bomb(levels=9, width=9):
    lines = [f"a0: &a0 [{', '.join(['x'] * width)}]"]
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * width)}]" for i in range(1, levels)]
    return "\n".join(lines) + f"\nformat: uvmms-system/1\nvehicle: {{body: {{mass: *a{levels - 1}}}}}\n"


RAW_CASES = [  # (file content, what the message names)
    (b"name: caf\xe9\n", "UTF-8"),
    (bytes(range(256)) * 4, "UTF-8"),
    (b"format: uvmms-system/1\x00\x01\n", "not valid YAML"),
    (b"", "expected a mapping"),
    (b"- 1\n- 2\n", "expected a mapping"),
    (b"a: [1, 2\n", "line 2"),
    (b"a: " + b"[" * 200 + b"]" * 200 + b"\n", "nested more than 64 levels"),
    (b"a: " + b"[" * 1500 + b"]" * 1500 + b"\n", "nested too deeply"),  # PyYAML's composer recursed
    (b"a: " + b"{b: " * 100 + b"1" + b"}" * 100 + b"\n", "nested more than 64 levels"),
    (_bomb().encode(), "alias bomb"),  # 9^9 = 387 million values: old code took GBs and minutes
    (b"a: &a [*a]\n", "recursive alias"),
    (b"format: uvmms-system/1\nvehicle:\n  body:\n    mass: 10\n    mass: 1000\n", "line 5: duplicate key 'mass'"),
    (b"format: uvmms-system/1\nvehicle: {body: {mass: " + b"9" * 5000 + b"}}\n", "not valid YAML"),
]


@pytest.mark.parametrize("content,needle", RAW_CASES, ids=[f"raw{i}" for i in range(len(RAW_CASES))])
def test_bad_yaml_text(cli, tmp_path, earlier, content, needle):
    path = tmp_path / "raw.yaml"
    path.write_bytes(content)
    before = _snapshot(earlier)
    t0 = time.perf_counter()
    code, lines, _ = cli("validate", path)
    # bounded work: every case here, the alias bomb included, takes < 0.5 s (measured
    # 0.01-0.2 s); the old code ran the bomb for minutes
    assert time.perf_counter() - t0 < 5.0
    assert_one_line(code, lines, path, needle)
    assert _snapshot(earlier) == before


def test_a_file_too_large_is_refused_unread(cli, tmp_path):
    path = tmp_path / "huge.yaml"
    with open(path, "wb") as fh:  # sparse: 17 MB that take no disk space
        fh.truncate(17 * 1024 * 1024)
    assert_one_line(*cli("validate", path)[:2], path, "larger than 16 MB")


def test_not_a_file(cli, tmp_path):
    d = tmp_path / "folder.yaml"
    d.mkdir()
    assert_one_line(*cli("validate", d)[:2], d, "folder")
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)  # opening it would block for ever
    assert_one_line(*cli("validate", fifo)[:2], fifo, "not a regular file")
    assert_one_line(*cli("validate", tmp_path / "missing.yaml")[:2], "missing.yaml", "no such file")


@pytest.mark.skipif(not Path("/proc/self/mem").exists(), reason="needs Linux /proc")
def test_unreadable_file(cli):
    # root reads past chmod; /proc/self/mem is a file whose first read fails (EIO)
    assert_one_line(*cli("validate", "/proc/self/mem")[:2], "/proc/self/mem", "cannot read file")


# ---------------------------------------------------------------- bad scenario files
def _scenario(tmp_path, mutate, name="bad_scenario.yaml"):
    d = _mutated(SC65, lambda d: d.update(system=str(PAPER_SYSTEM)))
    mutate(d)
    return _write_yaml(tmp_path / name, d)


def _colliding_system(tmp_path):
    return str(_write_yaml(tmp_path / "colliding.yaml", _mutated(PAPER, lambda d: _arm(d, 0).update(name="vehicle"))))


SCENARIO_CASES = [
    (lambda d, tmp: d.update(bogus=1), "bogus"),
    (lambda d, tmp: d.update(step_size=-0.01), "step_size"),
    (lambda d, tmp: d.update(stop_time="abc"), "stop_time"),
    (lambda d, tmp: d.update(stop_time=1e300), "stop_time"),
    (lambda d, tmp: d.update(stop_time=55.005), "stop_time"),  # not on the step grid
    (lambda d, tmp: d["record"].update(interval=0.015), "record.interval"),
    (lambda d, tmp: d["record"].update(signals=["vehicle.position", "no.such_signal"]), "record.signals[1]"),
    (lambda d, tmp: d["arms"]["arm1"].pop("reference"), "arms.arm1.reference"),
    (lambda d, tmp: d["arms"].update(arm9=d["arms"]["arm1"]), "arms.arm9"),
    (lambda d, tmp: d.update(system=str(tmp / "no_such_system.yaml")), "no_such_system.yaml"),
    (lambda d, tmp: d.update(system=_colliding_system(tmp)), "manipulators[0].name"),  # names the system file
    (lambda d, tmp: d["vehicle_controller"].update(kp=[1e308] + [300] * 5), "vehicle_controller.kp[0]"),
]


@pytest.mark.parametrize("mutate,field", SCENARIO_CASES)
def test_bad_scenario_file(cli, tmp_path, earlier, mutate, field):
    path = _scenario(tmp_path, lambda d: mutate(d, tmp_path))
    before = _snapshot(earlier)
    assert_one_line(*cli("validate", path)[:2], field)
    # the run stops before anything is built or written
    assert_one_line(*cli("run", path, "--approach", "coarse", "--out", earlier)[:2], field)
    assert _snapshot(earlier) == before


@pytest.mark.parametrize("content,needle", [(b"format: uvmms-scenario/1\nname: caf\xe9\n", "UTF-8"),
                                            (_bomb().replace("system/1", "scenario/1").encode(), "alias bomb")])
def test_bad_scenario_text(cli, tmp_path, earlier, content, needle):
    path = tmp_path / "raw_scenario.yaml"
    path.write_bytes(content)
    for cmd in (["validate", path], ["run", path, "--out", earlier], ["signals", path]):
        assert_one_line(*cli(*cmd)[:2], path, needle)


# ------------------------------------------------------------- bad command-line arguments
ARG_CASES = [  # (arguments, what the message names); SC66 = scenario 6.6
    (["run", SC66, "--stop", "nan"], "--stop"),
    (["run", SC66, "--stop", "inf"], "--stop"),
    (["run", SC66, "--stop", "-inf"], "--stop"),
    (["run", SC66, "--stop", "abc"], "--stop"),
    (["run", SC66, "--stop", "0"], "--stop"),  # not after start_time
    (["run", SC66, "--stop", "0.0015", "--approach", "coarse"], "stop_time"),  # not on the 2 ms grid
    (["run", SC66, "--step", "inf"], "--step"),
    (["run", SC66, "--step", "nan"], "--step"),
    (["run", SC66, "--step", "0"], "--step"),
    (["run", SC66, "--step", "-0.002"], "--step"),
    (["run", SC66, "--step", "0.0015", "--approach", "coarse"], "integration_step"),
    (["run", SC66, "--corrections", "-1"], "--corrections"),
    (["run", SC66, "--approach", "fine"], "--approach"),
    (["run", SC66, "--unit", "arm1_controller"], "--unit"),
    (["run", SC66, "--algorithm", "euler"], "--algorithm"),
    # a user's unit that is not an FMU, is missing, or replaces no unit (needs the built units)
    (["run", SC66, "--unit", "arm1_controller=JUNK.fmu"], "not a readable FMU"),
    (["run", SC66, "--unit", "arm1_controller=MISSING.fmu"], "does not exist"),
    (["run", SC66, "--unit", "bogus=JUNK.fmu"], "cannot replace 'bogus'"),
    (["build-fmus", PAPER_SYSTEM, "OUT", "--substeps", "0"], "--substeps"),  # wrote an FMU that could not initialise
    (["build-fmus", PAPER_SYSTEM, "OUT", "--substeps", "-1"], "--substeps"),
    (["build-fmus", PAPER_SYSTEM, "OUT", "--substeps", "1.5"], "--substeps"),
    (["compare", "A.csv", "B.csv", "--top", "0"], "--top"),
    (["run-ssp", "x.ssp", "--step", "inf"], "--step"),
    (["run-ssp", "x.ssp", "--stop", "nan"], "--stop"),
    (["export-ssp", SC66, "OUT.ssp", "--step", "0"], "--step"),
    (["frobnicate"], "frobnicate"),
    (["run"], "scenario"),
]


@pytest.mark.parametrize("argv,needle", ARG_CASES, ids=[" ".join(map(str, a[:1] + a[2:])) for a, _ in ARG_CASES])
def test_bad_arguments(cli, tmp_path, earlier, argv, needle):
    (tmp_path / "JUNK.fmu").write_bytes(b"not a zip")
    argv = [str(a).replace("JUNK.fmu", str(tmp_path / "JUNK.fmu")).replace("MISSING.fmu", str(tmp_path / "M.fmu"))
            for a in argv]
    argv = [str(tmp_path / a) if a in ("OUT", "OUT.ssp") else a for a in argv]
    before = _snapshot(earlier)
    code, lines, _ = cli(*argv, *(["--out", earlier] if argv[0] == "run" else []))
    assert_one_line(code, lines, needle)
    assert _snapshot(earlier) == before
    assert not (tmp_path / "OUT").exists() and not (tmp_path / "OUT.ssp").exists()


def test_out_that_is_a_file(cli, tmp_path):
    f = tmp_path / "results.txt"
    f.write_text("keep me\n")
    for out in (f, f / "sub"):
        assert_one_line(*cli("run", SC66, "--approach", "coarse", "--stop", "0.1", "--out", out)[:2], "--out", f)
    assert_one_line(*cli("build-fmus", PAPER_SYSTEM, f)[:2], "OUT_DIR", f)
    assert f.read_text() == "keep me\n"


# --------------------------------------------------------------- bad SSP packages
def _ssd(components="", connections=""):
    return ('<?xml version="1.0" encoding="UTF-8"?>\n'
            '<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" '
            'xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" version="1.0" name="bad">'
            f'<ssd:System name="bad"><ssd:Elements>{components}</ssd:Elements>'
            f'<ssd:Connections>{connections}</ssd:Connections></ssd:System></ssd:SystemStructureDescription>')


def _component(name, source):
    return f'<ssd:Component name="{name}" source="{source}" type="application/x-fmu-sharedlibrary"/>'


def _zip(path, files: dict):
    with zipfile.ZipFile(path, "w") as z:
        for name, data in files.items():
            z.writestr(name, data)
    return path


SSP_CASES = {  # name -> (make(tmp_path) -> package path, what the message names)
    "not a zip": (lambda t: (t / "p.ssp").write_bytes(b"garbage") and t / "p.ssp", "not an SSP package"),
    "random bytes": (lambda t: (t / "p.ssp").write_bytes(os.urandom(3000)) and t / "p.ssp", "not an SSP package"),
    "empty zip": (lambda t: _zip(t / "p.ssp", {}), "SystemStructure.ssd does not exist"),
    "bad XML": (lambda t: _zip(t / "p.ssp", {"SystemStructure.ssd": "<ssd:System"}), "not well-formed XML"),
    "wrong root": (lambda t: _zip(t / "p.ssp", {"SystemStructure.ssd": "<?xml version='1.0'?><foo/>"}),
                   "root element is foo"),
    "missing FMU": (lambda t: _zip(t / "p.ssp", {"SystemStructure.ssd": _ssd(_component("a", "resources/a.fmu"))}),
                    "resources/a.fmu does not exist"),
    "garbage FMU": (lambda t: _zip(t / "p.ssp", {"SystemStructure.ssd": _ssd(_component("a", "resources/a.fmu")),
                                                 "resources/a.fmu": b"not a zip"}), "'a'"),
    "truncated": (lambda t: (t / "p.ssp").write_bytes(
        _zip(t / "full.ssp", {"SystemStructure.ssd": _ssd(), "resources/x.bin": os.urandom(5000)}).read_bytes()[:3000])
        and t / "p.ssp", "not an SSP package"),
}


@pytest.mark.parametrize("case", list(SSP_CASES))
def test_bad_ssp_package(cli, tmp_path, earlier, case):
    make, needle = SSP_CASES[case]
    pkg = make(tmp_path)
    before = _snapshot(earlier)
    assert_one_line(*cli("validate", pkg)[:2], pkg, needle)
    assert_one_line(*cli("run-ssp", pkg, "--out", earlier)[:2], pkg, needle)
    assert _snapshot(earlier) == before


def test_bad_result_files_to_compare(cli, tmp_path, earlier):
    good = next(earlier.glob("*/signals.csv"))
    binary = tmp_path / "binary.csv"
    binary.write_bytes(os.urandom(2000))
    empty = tmp_path / "empty.csv"
    empty.write_text("")
    headers = tmp_path / "headers.csv"
    headers.write_text("time,vehicle.p_3\ns,m\n")
    wrong = tmp_path / "wrong.csv"
    wrong.write_text("time,vehicle.p_3\ns,m\n0.0,1.0\n0.01,abc\n0.02,1.0\n")
    for bad, needle in ((tmp_path / "missing.csv", "cannot read"), (binary, "not a results CSV"),
                        (empty, "not a results CSV"), (headers, "no rows"), (wrong, "row 4")):
        assert_one_line(*cli("compare", good, bad)[:2], bad, needle)


# --------------------------------------------------------------- partial compares
def test_compare_of_a_partial_run_says_it_compared_only_the_overlap(cli, tmp_path):
    t = np.arange(0, 1.001, 0.01)
    full = tmp_path / "full.csv"
    part = tmp_path / "partial.csv"
    write_csv(full, ["time", "vehicle.p_3"], ["s", "m"], np.column_stack([t, 0 * t]))
    write_csv(part, ["time", "vehicle.p_3"], ["s", "m"], np.column_stack([t[:31], 0 * t[:31]]))
    code, _, out = cli("compare", part, full)
    assert code == 0
    note = out.splitlines()[0]
    assert "only the overlap t = 0..0.3 s" in note and "partial.csv ends there" in note and "1 s" in note


def test_compare_leaves_out_a_torn_last_row_and_other_units_and_says_so(cli, tmp_path):
    t = np.arange(0, 0.101, 0.01)
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    write_csv(a, ["time", "vehicle.roll", "vehicle.p_3"], ["s", "rad", "m"], np.column_stack([t, t, t]))
    write_csv(b, ["time", "vehicle.roll", "vehicle.p_3"], ["s", "deg", "m"], np.column_stack([t, 57.3 * t, t]))
    with open(b, "a") as fh:
        fh.write("0.11,6.3")  # a run killed while writing its row
    code, lines, out = cli("compare", a, b)
    assert code == 0 and not lines
    assert "b.csv: its last row (row 14) is cut short and was left out" in out
    assert "not compared, other units: vehicle.roll (rad vs deg)" in out
    assert "vehicle.roll " not in out.split("max |a-b|")[1]  # not in the table


# --------------------------------------------------------------- full and read-only disks
def _mount_tmpfs(path: Path, size: str):
    path.mkdir()
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(path)], capture_output=True)
    if r.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here ({r.stderr.decode().strip() or r.returncode})")


@pytest.fixture
def small_disk(tmp_path):
    """A 64 kB file system (tmpfs; needs root)."""
    d = tmp_path / "small"
    _mount_tmpfs(d, "64k")
    yield d
    subprocess.run(["umount", "-l", str(d)], check=False)


def test_disk_full_mid_run_keeps_whole_rows_and_metadata(cli, small_disk):
    # scenario 6.6 records 60 signals every 10 ms: ~1.3 kB a row; 61 rows do not fit in 64 kB
    code, lines, _ = cli("run", SC66, "--approach", "coarse", "--stop", "0.6", "--out", small_disk, "--quiet")
    assert code == 1 and not any("Traceback" in line for line in lines)
    (folder,) = small_disk.iterdir()
    meta = json.loads((folder / "metadata.json").read_text())
    assert meta["status"] == "failed: cannot write signals.csv: No space left on device"
    cols, _, data = read_csv(folder / "signals.csv")  # no torn last row
    assert 0 < len(data) < 61 and data.shape[1] == len(cols) and np.all(np.isfinite(data))
    assert meta["last_time"] == data[-1, 0]  # exactly: both are the CSV's repr of one float
    assert (folder / "signals.csv").read_bytes().endswith(b"\n")
    assert not list(folder.glob("*.png")) and "plots or summary not written" in meta["results_incomplete"]


def test_metadata_grown_past_its_reserve_still_lands_on_a_full_disk(small_disk):
    """A run's final metadata that outgrew the space reserved at the start (the kernel lists
    after a first compile in a long-lived process are kilobytes) still says how the run ended
    when the disk is full: first with the kernel lists as counts, else the essential keys."""
    from uvmms.results import RunFolder

    folder = small_disk / "run"
    folder.mkdir()
    rf = RunFolder(folder, {"scenario": "s.yaml", "approach": "coarse", "stop_time": 1.0})
    with open(small_disk / "filler", "wb", buffering=0) as fh:  # the rows took the rest of the disk
        try:
            while True:
                fh.write(b"\0" * 512)
        except OSError:
            pass
    rf.meta.update(status="failed: cannot write signals.csv: No space left on device", last_time=0.42,
                   notes="x" * 20000)  # far more than the space the first metadata holds
    assert rf.save_metadata(1) == 1
    meta = json.loads((folder / "metadata.json").read_text())
    assert meta["status"] == "failed: cannot write signals.csv: No space left on device"
    assert meta["last_time"] == 0.42 and meta["scenario"] == "s.yaml" and "notes" not in meta
    assert "disk was full" in meta["metadata_truncated"]


def test_recorder_on_a_full_disk_leaves_whole_rows(small_disk):
    from orchestrator.recording import Recorder
    from uvmms.results import keep_whole_rows

    path = small_disk / "signals.csv"
    rec = Recorder([f"s{i}" for i in range(40)], ["m"] * 40, path)
    with pytest.raises(OSError):
        for k in range(10_000):
            rec.record(k * 0.01, np.full(40, 1 / 3))
    with pytest.raises(OSError):
        rec.close()  # the last buffer cannot be written either; the file is closed all the same
    assert keep_whole_rows(path) > 0  # a torn row was cut off
    cols, _, data = read_csv(path)
    assert data.shape[1] == 41 and np.all(data[:, 1] == 1 / 3)
    size = path.stat().st_size
    rec.close()
    assert path.stat().st_size == size  # nothing written after the repair


def test_read_only_out(cli, tmp_path):
    ro = tmp_path / "ro"
    _mount_tmpfs(ro, "1m")
    try:
        subprocess.run(["mount", "-o", "remount,ro", str(ro)], check=True)
        code, lines, _ = cli("run", SC66, "--approach", "coarse", "--stop", "0.1", "--out", ro / "results")
        assert_one_line(code, lines, "--out", ro, "not writable")
        code, lines, _ = cli("build-fmus", PAPER_SYSTEM, ro / "fmus")
        assert_one_line(code, lines, "OUT_DIR", ro)
    finally:
        subprocess.run(["umount", "-l", str(ro)], check=False)


# ------------------------------------------------------------- concurrent runs and builds
_RACE = """
import sys, time
sys.path.insert(0, {root!r})
from uvmms.results import run_folder
t0 = float(sys.argv[1])
while time.time() < t0:
    pass
for _ in range(100):
    print(run_folder(sys.argv[2], "race", "coarse"))
"""


def test_concurrent_runs_into_one_out_get_their_own_folders(tmp_path):
    # 4 processes x 100 run folders, started together early in one second, so that all
    # take the same time stamp: the old code (exists, then mkdir) failed with
    # FileExistsError in 2 of the 4 (measured)
    t0 = time.time() + 0.6  # after the imports (~0.2 s), early in a second (400 folders take ~0.1 s)
    if t0 % 1.0 > 0.5:
        t0 = math.ceil(t0) + 0.05
    procs = [subprocess.Popen([sys.executable, "-c", _RACE.format(root=str(ROOT)), str(t0), str(tmp_path)],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for _ in range(4)]
    outs = [p.communicate(timeout=60) for p in procs]
    assert all(p.returncode == 0 for p in procs), [e for _, e in outs]
    folders = [f for o, _ in outs for f in o.split()]
    assert len(folders) == len(set(folders)) == 400 and len(list(tmp_path.iterdir())) == 400


RACE_UNIT = ("joint_controller", "race_controller",  # the smallest of our FMUs (a 1-joint PID)
             {"joint_types": ["revolute"], "kp": [1.0], "ki": [0.0], "kd": [0.1], "effort_limit": [1.0]})
_BUILD = """
import json, sys, time
sys.path.insert(0, {root!r})
from fmus.build import UnitSpec, cached_fmu
from orchestrator.fmu_files import unpack_once
u = UnitSpec(*json.loads(sys.argv[2]))
t0 = float(sys.argv[1])
while time.time() < t0:
    pass
fmu = cached_fmu(u)
print(fmu, unpack_once(fmu, fmu.parents[2] / "fmu"))
"""


@pytest.fixture(scope="module")
def race_cache(tmp_path_factory):
    """A cold cache (UVMMS_CACHE_DIR) that three processes filled with one FMU at once."""
    cache = tmp_path_factory.mktemp("cache")
    env = dict(os.environ, UVMMS_CACHE_DIR=str(cache))
    t0 = time.time() + 1.0  # after the imports (~0.5 s)
    procs = [subprocess.Popen([sys.executable, "-c", _BUILD.format(root=str(ROOT)), str(t0), json.dumps(RACE_UNIT)],
                              env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for _ in range(3)]
    outs = [p.communicate(timeout=300) for p in procs]
    return cache, env, procs, outs


def test_concurrent_builds_and_unpacks_from_a_cold_cache(race_cache):
    from fmpy import read_model_description

    cache, _, procs, outs = race_cache
    assert all(p.returncode == 0 for p in procs), [e for _, e in outs]
    assert len({o for o, _ in outs}) == 1  # one entry, the same for all
    fmu, unpacked = map(Path, outs[0][0].split())
    assert fmu.is_relative_to(cache / "fmu-build") and unpacked.is_relative_to(cache / "fmu")
    assert hashlib.sha256(fmu.read_bytes()).hexdigest() == (fmu.parent / "sha256").read_text().strip()
    assert read_model_description(str(fmu)).coSimulation.modelIdentifier
    leftovers = [p for p in cache.rglob("*") if ".tmp" in p.name or ".old-" in p.name]
    assert not leftovers
    assert len(list((cache / "fmu-build").iterdir())) == 1 and len(list((cache / "fmu").iterdir())) == 1


def _damage(path: Path, how: str):
    data = bytearray(path.read_bytes())
    if how == "truncated":
        path.write_bytes(data[: len(data) // 2])
    else:  # one bit flipped in the middle
        data[len(data) // 2] ^= 0x10
        path.write_bytes(bytes(data))


@pytest.mark.parametrize("how", ["truncated", "bit-flipped"])
def test_damaged_cached_fmu_is_rebuilt_with_a_message(race_cache, monkeypatch, caplog, how):
    from fmus.build import UnitSpec, cached_fmu

    cache, _, _, outs = race_cache
    monkeypatch.setenv("UVMMS_CACHE_DIR", str(cache))
    fmu = Path(outs[0][0].split()[0])
    _damage(fmu, how)
    u = UnitSpec(*RACE_UNIT)
    with caplog.at_level("WARNING", logger="uvmms.cache"):
        assert cached_fmu(u) == fmu
    (rec,) = caplog.records
    assert str(fmu) in rec.getMessage() and "damaged" in rec.getMessage() and "building it again" in rec.getMessage()
    assert hashlib.sha256(fmu.read_bytes()).hexdigest() == (fmu.parent / "sha256").read_text().strip()
    with zipfile.ZipFile(fmu) as z:
        assert z.testzip() is None  # every member's CRC-32 holds


@pytest.mark.parametrize("how", ["truncated", "bit-flipped", "deleted"])
def test_damaged_unpacked_file_is_extracted_again_with_a_message(race_cache, caplog, how):
    from orchestrator.fmu_files import unpack_once

    cache, _, _, outs = race_cache
    fmu = Path(outs[0][0].split()[0])  # (rebuilt by the test above: unpack its present content)
    unpacked = unpack_once(fmu, cache / "fmu")
    victim = unpacked / "modelDescription.xml"
    good = victim.read_bytes()
    if how == "deleted":
        victim.unlink()
    else:
        _damage(victim, how)
    with caplog.at_level("WARNING", logger="uvmms.cache"):
        assert unpack_once(fmu, unpacked.parent) == unpacked
    (rec,) = caplog.records
    assert str(unpacked) in rec.getMessage() and "modelDescription.xml" in rec.getMessage()
    assert victim.read_bytes() == good


def test_damaged_code_cache_is_copied_again_with_a_message(race_cache, tmp_path):
    """The FMUs import their bundled packages from a copy in the cache (code/<hash>); a copy
    with a truncated file is copied again (a run of one small FMU, twice: ~1 s each)."""
    cache, env, _, outs = race_cache
    pkg = _tiny_ssp(tmp_path / "tiny.ssp", Path(outs[0][0].split()[0]))
    run = [sys.executable, "-m", "uvmms", "run-ssp", str(pkg), "--step", "0.01", "--stop", "0.05", "--quiet"]
    first = subprocess.run(run + ["--out", str(tmp_path / "a")], cwd=ROOT, env=env, capture_output=True, text=True,
                           timeout=300)
    assert first.returncode == 0, first.stderr
    (victim,) = list((cache / "code").glob("*/uvmms_physics/spatial.py"))
    good = victim.read_bytes()
    victim.write_bytes(good[:100])
    again = subprocess.run(run + ["--out", str(tmp_path / "b")], cwd=ROOT, env=env, capture_output=True, text=True,
                           timeout=300)
    assert again.returncode == 0 and "Traceback" not in again.stderr, again.stderr
    assert "is damaged (uvmms_physics/spatial.py differs from the FMU's own copy); copying it again" in again.stderr
    assert victim.read_bytes() == good


# ------------------------------------------------------------------ a reference out of reach
def test_unreachable_task_reference_is_reported(cli, tmp_path):
    sc = yaml.safe_load(SC66.read_text())
    sc["system"] = str(PAPER_SYSTEM)
    sc["arms"]["arm1"]["reference"]["x"]["offset"] = 0.6  # the arm reaches 0.13-0.37 m
    path = _write_yaml(tmp_path / "far.yaml", sc)
    code, lines, _ = cli("run", path, "--approach", "coarse", "--stop", "0.1", "--out", tmp_path, "--quiet", "--no-plots")
    assert code == 0
    (line,) = [x for x in lines if "out of reach" in x]  # (reaching, the arm also saturates its joints)
    assert "arm 'arm1'" in line
    (meta,) = tmp_path.glob("*/metadata.json")
    assert line.split("warning: ", 1)[1] in json.loads(meta.read_text())["warnings"]


# ------------------------------------------------------------------ signals
def _start(*args):
    # SIGINT at its default in the child, so that Python turns it into KeyboardInterrupt even
    # when this test process was started in the background (which inherits SIGINT ignored)
    return subprocess.Popen([sys.executable, "-m", "uvmms", *map(str, args)], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


# The signal tests wait for the state each needs (rows in the CSV, an FMU library mapped,
# the step loop running), never for a fixed time: with a cold numba cache every kernel
# compiles first, in each FMU's process too, which takes minutes on a loaded machine.
# STATE_TIMEOUT only stops a run that never gets there (a hang), and then says so.
STATE_TIMEOUT = 1800.0  # s
END_TIMEOUT = 300.0  # s from the signal to the end of the process (results written)


def _wait_for(pred, timeout=STATE_TIMEOUT):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if pred():
            return True
        time.sleep(0.05)
    return False


def _rows(out: Path) -> int:
    found = list(out.glob("*/signals.csv"))
    return max(0, len(found[0].read_bytes().splitlines()) - 2) if found else 0


def _ended(proc, out: Path, sent: threading.Event):
    """(exit code, stderr, metadata, csv data) of a run, once it was signalled and ended;
    its rows must be whole."""
    assert sent.wait(STATE_TIMEOUT), f"the run never reached the state to be signalled in ({STATE_TIMEOUT:g} s)"
    _, err = proc.communicate(timeout=END_TIMEOUT)
    (folder,) = out.iterdir()
    meta = json.loads((folder / "metadata.json").read_text())
    cols, _, data = read_csv(folder / "signals.csv")
    assert data.shape[1] == len(cols) and np.all(np.isfinite(data[:, 0]))
    return proc.returncode, err, meta, data


def _tiny_ssp(path: Path, fmu: Path) -> Path:
    """An SSP package of one small FMU (a joint controller): an SSP run that starts in ~1 s."""
    ssd = _ssd(_component("c", "resources/c.fmu")).replace(
        "</ssd:System>", '</ssd:System><ssd:DefaultExperiment startTime="0" stopTime="10000"/>')
    return _zip(path, {"SystemStructure.ssd": ssd, "resources/c.fmu": fmu.read_bytes()})


def _after(proc, ready, sig) -> threading.Event:
    """A thread that sends ``sig`` to ``proc`` once ``ready()`` holds; the event is set
    when it has (or when the process ended before that: the test then fails on its
    status, which says why)."""
    sent = threading.Event()

    def drive():
        if _wait_for(lambda: proc.poll() is not None or ready()) and proc.poll() is None:
            proc.send_signal(sig)
        sent.set()
    threading.Thread(target=drive, daemon=True).start()
    return sent


def _loading_fmus(pid: int) -> bool:
    """The process has mapped a pythonfmu binary: it is instantiating and initialising the
    FMUs (scenario 6.6: 11 of them, ~1 s on an idle machine)."""
    try:
        return "/binaries/linux64/" in Path(f"/proc/{pid}/maps").read_text()
    except OSError:
        return False


@pytest.fixture(scope="module")
def signalled(tmp_path_factory, race_cache):
    """The subprocess runs of the signal tests, started together and signalled by threads
    (they overlap on the cores). "init" gets SIGINT once it has loaded its first FMU
    library, while it instantiates and initialises the 11 FMUs of scenario 6.6 (the old
    code then died of "fmi2GetReal failed with status 4 (fatal)" or of a corrupted heap,
    measured); "fmu" gets
    SIGTERM once rows are in its CSV; "ssp" (one small FMU) SIGINT likewise."""
    if not Path("/proc/self/maps").exists():
        pytest.skip("needs Linux /proc to see when a process loads its FMUs")
    base = tmp_path_factory.mktemp("signalled")
    pkg = _tiny_ssp(base / "tiny.ssp", Path(race_cache[3][0][0].split()[0]))
    outs = {k: base / k for k in ("init", "fmu", "ssp")}
    procs = {
        "init": _start("run", SC66, "--out", outs["init"], "--stop", "1", "--quiet", "--no-plots"),
        "fmu": _start("run", SC66, "--out", outs["fmu"], "--quiet", "--no-plots"),
        "ssp": _start("run-ssp", pkg, "--step", "0.001", "--out", outs["ssp"], "--quiet"),
    }
    sent = {"init": _after(procs["init"], lambda: _loading_fmus(procs["init"].pid), signal.SIGINT),
            "fmu": _after(procs["fmu"], lambda: _rows(outs["fmu"]) >= 50, signal.SIGTERM),  # flushed every 50
            "ssp": _after(procs["ssp"], lambda: _rows(outs["ssp"]) >= 60, signal.SIGINT)}
    yield procs, outs, sent
    for p in procs.values():
        if p.poll() is None:
            p.kill()
            p.communicate()


def test_sigterm_on_an_fmu_run_writes_metadata(signalled):
    procs, outs, sent = signalled
    code, err, meta, data = _ended(procs["fmu"], outs["fmu"], sent["fmu"])
    assert code == 130 and "Traceback" not in err, err
    assert meta["status"] == "interrupted" and meta["signal"] == "SIGTERM"
    assert meta["last_time"] == data[-1, 0]  # exactly: both are the CSV's repr of one float
    assert 0.49 <= meta["last_time"] < 20.0  # signalled after >= 50 rows of 10 ms, before the end


def test_ctrl_c_during_fmu_initialisation(signalled):
    procs, outs, sent = signalled
    assert sent["init"].wait(STATE_TIMEOUT), "the run never loaded an FMU"
    _, err = procs["init"].communicate(timeout=END_TIMEOUT)
    assert procs["init"].returncode == 130 and "Traceback" not in err and "FATAL" not in err, err
    (folder,) = outs["init"].iterdir()
    meta = json.loads((folder / "metadata.json").read_text())
    assert meta["status"] == "interrupted" and meta["signal"] == "SIGINT", err
    assert meta["last_time"] == 0.0  # no step was taken


def test_interrupted_run_ssp_records_how_far_it_got(signalled):
    procs, outs, sent = signalled
    code, err, meta, data = _ended(procs["ssp"], outs["ssp"], sent["ssp"])
    assert code == 130 and "Traceback" not in err, err
    assert meta["status"] == "interrupted" and meta["last_time"] == data[-1, 0]  # (the CSV's own float)
    assert meta["last_time"] >= 0.049  # at least the 50 flushed rows of 1 ms


def _step_loop_records(thread_id: int) -> int:
    """How many rows the coarse simulator's step loop (uvmms_physics.coarse._run) running
    in that thread has recorded so far; -1 while the thread is not inside it."""
    frame = sys._current_frames().get(thread_id)
    while frame is not None:
        if frame.f_code.co_name == "_run" and frame.f_code.co_filename.endswith("coarse.py"):
            return len(frame.f_locals["records"][0])
        frame = frame.f_back
    return -1


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_signal_on_a_coarse_run_keeps_the_rows(cli, tmp_path, sig):
    # in this process: the signal comes from a thread once the run's step loop has recorded
    # two rows (the main thread's stack shows coarse._run and its records), into a coarse
    # run of 100 s simulated: it lands inside the step loop, which the rows' last time
    # before the stop time shows. No fixed delay: with a cold numba cache the kernels
    # compile first (minutes on a loaded machine), and the signal waits for them.
    # a process started in the background (nohup, `cmd &`) inherits SIGINT ignored, and
    # Python then installs no KeyboardInterrupt for it: the test needs Python's own
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    out = tmp_path / "run"
    done = threading.Event()
    main_id = threading.main_thread().ident

    def send_during_the_step_loop():
        if _wait_for(lambda: done.is_set() or _step_loop_records(main_id) >= 2):
            if not done.is_set():
                os.kill(os.getpid(), sig)

    sender = threading.Thread(target=send_during_the_step_loop, daemon=True)
    sender.start()
    try:
        code, lines, _ = cli("run", SC66, "--approach", "coarse", "--stop", "100", "--out", out, "--quiet",
                             "--no-plots")
    finally:
        done.set()
        sender.join()
        signal.signal(signal.SIGINT, previous)
    assert code == 130 and not any("Traceback" in line for line in lines)
    (folder,) = out.iterdir()
    meta = json.loads((folder / "metadata.json").read_text())
    cols, _, data = read_csv(folder / "signals.csv")
    assert meta["status"] == "interrupted" and meta["signal"] == sig.name
    assert len(data) > 1 and data.shape[1] == len(cols) and meta["last_time"] == data[-1, 0]  # (the CSV's float)
    assert data[-1, 0] < 99.0  # stopped inside the step loop, not after it
