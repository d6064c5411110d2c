"""Count how often a host process that ran our FMUs fails to end cleanly.

Every run is a fresh Python process (with numba installed, our default install) that
does its work and exits; the script records its exit status: 0, an exit code, or the
signal that ended it (an abort at exit shows as SIGABRT / 134, with glibc's "corrupted
double-linked list" or similar on stderr). Hosts and runs:

* each FMU kind (vehicle, arm, references, vehicle controller, joint controller) in plain
  fmpy: ``fmpy.simulate_fmu``; the ``fmpy simulate`` command; a loop of ``--cycles``
  instantiate/step/free cycles in one process;
* the whole scenario 6.5 system as an SSP package (``uvmms export-ssp``) in libcosim
  (``uvmms run-ssp --engine libcosim``) and in Ecos (``ecospy`` 0.7.2).

    .venv/bin/python scripts/host_safety.py                      # 50 runs each, 10 per SSP host
    .venv/bin/python scripts/host_safety.py --runs 5 --host-runs 2
    .venv/bin/python scripts/host_safety.py --binary pythonfmu   # FMUs with pythonfmu's own
                                                                 # prebuilt library (the fault)

Ecos needs ``pip install ecospy==0.7.2``; its library needs Intel TBB (``libtbb.so.12``:
``pip install tbb`` puts it in the venv's lib folder, which this script adds to
LD_LIBRARY_PATH). A host that is not installed is reported as skipped. Exit status: 0 if
every run ended with exit 0, else 1.
"""
from __future__ import annotations

import argparse
import io
import os
import signal
import subprocess
import sys
import tempfile
import time
import zipfile
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

KINDS = {"vehicle": "vehicle", "arm": "arm1", "references": "references",
         "vehicle controller": "vehicle_controller", "joint controller": "arm1_controller"}

SIMULATE = "import sys, fmpy; fmpy.simulate_fmu(sys.argv[1], stop_time=float(sys.argv[2]))"
CYCLES = """
import sys
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
path, stop, cycles = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
md = read_model_description(path)
d = extract(path)
h = 1e-3  # the paper's step (our FMUs declare no DefaultExperiment: the step is a scenario's)
for k in range(cycles):
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName=f"u{k}")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    t = 0.0
    while t < stop - 1e-12:
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
    fmu.terminate()
    fmu.freeInstance()
"""
ECOS = """
import sys
from ecospy import EcosSimulation
with EcosSimulation(step_size=float(sys.argv[3]), ssp_path=sys.argv[1]) as sim:
    sim.init()
    sim.step_until(float(sys.argv[2]))
    sim.terminate()
"""


def build(work: Path, binary: str):
    """One FMU per kind and the scenario 6.5 SSP package (our build); with
    ``binary='pythonfmu'`` copies whose Linux binary is pythonfmu's prebuilt library."""
    from uvmms_cosim.scenario_run import export_scenario_ssp, scenario_system
    from uvmms_control import load_scenario

    sc = load_scenario(ROOT / "scenarios" / "paper_6_5.yaml")
    units = scenario_system(sc).units
    ssp = export_scenario_ssp(sc, work / "paper_6_5.ssp")
    fmus = {kind: Path(units[name]) for kind, name in KINDS.items()}
    if binary == "pythonfmu":
        import pythonfmu

        lib = (Path(pythonfmu.__file__).parent / "resources" / "binaries" / "linux64" / "libpythonfmu-export.so")
        lib = lib.read_bytes()
        for kind, path in fmus.items():
            fmus[kind] = work / f"{kind.replace(' ', '_')}.fmu"
            fmus[kind].write_bytes(_with_binary(path.read_bytes(), lib))
        ssp.write_bytes(_with_binary(ssp.read_bytes(), lib))
    return fmus, ssp, sc.step_size


def _with_binary(archive: bytes, lib: bytes) -> bytes:
    """An FMU (or an SSP package of FMUs) with every Linux FMU binary replaced by ``lib``."""
    out = io.BytesIO()
    with zipfile.ZipFile(io.BytesIO(archive)) as zin, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename.endswith(".fmu"):
                data = _with_binary(data, lib)
            elif item.filename.startswith("binaries/linux64/") and not item.filename.endswith("/"):
                data = lib
            zout.writestr(item, data)
    return out.getvalue()


def _env():
    env = dict(os.environ)
    lib = str(Path(sys.prefix) / "lib")  # where `pip install tbb` puts libtbb.so.12
    env["LD_LIBRARY_PATH"] = lib + (os.pathsep + env["LD_LIBRARY_PATH"] if env.get("LD_LIBRARY_PATH") else "")
    return env


def outcome(rc: int) -> str:
    if rc == 0:
        return "exit 0"
    if rc < 0 or rc == 134:
        sig = -rc if rc < 0 else signal.SIGABRT
        name = signal.Signals(sig).name
        return f"{name} ({'abort' if sig == signal.SIGABRT else 'signal'})"
    return f"exit {rc}"


def run_many(cmd, n, cwd, timeout, env):
    counts, notes = Counter(), []
    for _ in range(n):
        try:
            p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout, env=env)
            o = outcome(p.returncode)
            if o != "exit 0":
                tail = [ln for ln in p.stderr.strip().splitlines() if ln.strip()][-1:] or [""]
                notes.append(tail[0][:120])
        except subprocess.TimeoutExpired:
            o = "timeout"
        counts[o] += 1
    return counts, notes


def have(module: str, env) -> bool:
    return subprocess.run([sys.executable, "-c", f"import {module}"], capture_output=True, env=env).returncode == 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=50, help="runs per FMU kind and fmpy mode (default 50)")
    ap.add_argument("--cycles", type=int, default=20, help="instantiate/step/free cycles per loop process")
    ap.add_argument("--host-runs", type=int, default=10, help="runs per SSP host (libcosim, Ecos; default 10)")
    ap.add_argument("--stop", type=float, default=0.05, help="simulated time of an FMU run in s")
    ap.add_argument("--host-stop", type=float, default=0.2, help="simulated time of an SSP run in s")
    ap.add_argument("--binary", choices=["ours", "pythonfmu"], default="ours",
                    help="FMU Linux binary: ours, the registry binary with its exit destructor dropped "
                         "(default), or pythonfmu's prebuilt one unedited")
    ap.add_argument("--timeout", type=float, default=600, help="seconds before a run counts as hung")
    a = ap.parse_args(argv)
    env = _env()
    rows = []
    with tempfile.TemporaryDirectory(prefix="host_safety_") as tmp:
        work = Path(tmp)
        fmus, ssp, step = build(work, a.binary)
        py = sys.executable
        jobs = []
        for kind, path in fmus.items():
            jobs += [(kind, "fmpy simulate_fmu", [py, "-c", SIMULATE, str(path), str(a.stop)], a.runs),
                     (kind, "fmpy simulate (command)",
                      [str(Path(py).parent / "fmpy"), "simulate", str(path), "--stop-time", str(a.stop),
                       "--output-file", str(work / "out.csv")], a.runs),
                     (kind, f"fmpy {a.cycles} cycles, one process",
                      [py, "-c", CYCLES, str(path), str(a.stop), str(a.cycles)], a.runs)]
        jobs.append(("scenario 6.5 (SSP)", "libcosim",
                     [py, "-m", "uvmms", "run-ssp", str(ssp), "--engine", "libcosim", "--stop", str(a.host_stop),
                      "--out", str(work / "results"), "--quiet"], a.host_runs))
        jobs.append(("scenario 6.5 (SSP)", "Ecos (ecospy)",
                     [py, "-c", ECOS, str(ssp), str(a.host_stop), str(step)], a.host_runs))
        for what, host, cmd, n in jobs:
            need = {"libcosim": "libcosimpy", "Ecos (ecospy)": "ecospy"}.get(host)
            if need and not have(need, env):
                rows.append((what, host, 0, Counter(), [f"skipped: {need} not importable"], 0.0))
                continue
            t0 = time.perf_counter()
            counts, notes = run_many(cmd, n, ROOT, a.timeout, env)
            rows.append((what, host, n, counts, notes, time.perf_counter() - t0))
            print(f"  {what:20s} {host:30s} {dict(counts)}", file=sys.stderr, flush=True)
    print(table(rows, a))
    return 0 if all(r[3].get("exit 0", 0) == r[2] and r[2] > 0 for r in rows) else 1


def table(rows, a) -> str:
    lines = [f"host safety: numba {_numba()}, FMU binary: {a.binary}, each run a fresh process",
             f"{'unit':20s} {'host':30s} {'runs':>5s} {'exit 0':>7s} {'aborts':>7s} {'other':>6s} {'s/run':>6s}  notes"]
    for what, host, n, counts, notes, dt in rows:
        aborts = sum(v for k, v in counts.items() if "abort" in k)
        other = n - counts.get("exit 0", 0) - aborts
        kinds = ", ".join(f"{k}: {v}" for k, v in counts.items() if k != "exit 0")
        note = "; ".join(x for x in [kinds, *sorted(set(notes))[:2]] if x)
        lines.append(f"{what:20s} {host:30s} {n:5d} {counts.get('exit 0', 0):7d} {aborts:7d} {other:6d} "
                     f"{(dt / n if n else 0):6.2f}  {note}")
    return "\n".join(lines)


def _numba() -> str:
    try:
        import numba

        return numba.__version__
    except ImportError:
        return "not installed"


if __name__ == "__main__":
    sys.exit(main())
