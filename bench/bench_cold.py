"""Cold start beside warm runs, and study throughput (issue 28, item 4): two sections of
docs/performance.md, which ``bench/bench_speed.py`` writes in one run together with its own
(``python bench/bench_speed.py --seconds 4 --write-docs``); alone this prints them.

    python bench/bench_cold.py                     # about 8-10 min on 2 quiet cores
    python bench/bench_cold.py --samples 20 --no-install   # quicker: no fresh venv

1. **Install to first result**, as a new user does it: a ``git clone`` of this repository's
   committed state, a new virtual environment (``python3 -m venv``), the README's user
   install ``pip install ".[cosim,plots]"`` (pip's cache of downloaded wheels is used, as on
   a user's second install; the uvmms wheel is built, its kernels compiled and the quick
   start's FMUs built into an empty user cache, anew), then the quick start: ``uvmms
   validate`` of the paper system and scenario 6.5 for 2 s through the FMUs, then the same
   run in a second and a third process. Each: wall time, the run's start-up (metadata
   ``startup_s``: loading and initialising the units) and the kernels it compiled.
2. **First run on a new Dask worker**: a local cluster of one fresh worker process, a
   study of one run (6.5 through the FMUs, 1 s), then another study of one run on the
   same, now warm, worker; the ratio of their wall times (submission to table).
3. **Study throughput**: a Monte Carlo of ``--samples`` runs (default 100) over the
   vehicle's mass (uniform, +-10 % about 11.5 kg), scenario 6.5 over ``--stop`` s, through
   the FMUs and monolithic (``approach: coarse``), on clusters of 1 and of 2
   single-threaded workers, warmed first (fork server, FMUs built); runs per minute and
   the ratio 2 / 1. The 1- and 2-worker runs alternate so that load from other processes
   spoils both alike; "cores used" is the runs' CPU time over the wall time.

Every line carries the 1-minute load average when it was taken: on a shared machine the
absolute times mean little, the ratios (taken side by side) more.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))


def load() -> float:
    return os.getloadavg()[0]


def _timed(cmd, **kw) -> tuple[float, subprocess.CompletedProcess]:
    t0 = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    dt = time.perf_counter() - t0
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed ({r.returncode}): {r.stderr[-2000:]}")
    return dt, r


def _meta(out: Path) -> dict:
    (run,) = [p for p in out.iterdir() if p.is_dir()]
    return json.loads((run / "metadata.json").read_text())


def install_to_first_result(python: str = "python3") -> dict:
    """Part 1 in a temporary folder (deleted afterwards): times (s) and what the runs say."""
    tmp = Path(tempfile.mkdtemp(prefix="uvmms-bench-cold-"))
    try:
        clone, venv = tmp / "uvmms", tmp / "venv"
        subprocess.run(["git", "clone", "--quiet", str(ROOT), str(clone)], check=True, timeout=300)
        env = {k: v for k, v in os.environ.items() if k not in ("VIRTUAL_ENV", "PYTHONPATH", "PYTHONHOME")}
        env.update(UVMMS_CACHE_DIR=str(tmp / "user-cache"), MPLBACKEND="Agg")
        out = {"load_start": load()}
        t_venv, _ = _timed([python, "-m", "venv", str(venv)], env=env, cwd=clone)
        t_pip, r = _timed([str(venv / "bin" / "pip"), "install", "-v", ".[cosim,plots]"], env=env, cwd=clone)
        out["install_s"] = t_venv + t_pip
        out["install_log"] = [ln.strip() for ln in r.stdout.splitlines() + r.stderr.splitlines()
                              if ln.strip().startswith("uvmms:")]
        out["load_install"] = load()
        uvmms = str(venv / "bin" / "uvmms")
        out["validate_s"], r = _timed([uvmms, "validate", "systems/paper_uvmms.yaml"], env=env, cwd=clone)
        out["validate_compiled"] = [ln for ln in r.stderr.splitlines() if "compil" in ln]
        for k in (1, 2, 3):
            dt, r = _timed([uvmms, "run", "scenarios/paper_6_5.yaml", "--stop", "2", "--out", str(tmp / f"res{k}"),
                            "--quiet"], env=env, cwd=clone)
            m = _meta(tmp / f"res{k}")
            out[f"run{k}"] = {"wall_s": dt, "startup_s": m.get("startup_s"), "load": load(),
                              "compiled": (m.get("kernels") or {}).get("compiled", []),
                              "loaded": len((m.get("kernels") or {}).get("loaded", []))}
        out["quick_start_s"] = out["validate_s"] + out["run1"]["wall_s"]
        return out
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def study_file(folder: Path, name: str, *, samples: int, stop: float, approach: str, seed: int) -> Path:
    """Scenario 6.5, the vehicle's mass uniform in 11.5 kg +-10 % (an FMU parameter: no
    FMU build per run)."""
    doc = {"format": "uvmms-study/1", "name": name, "scenario": str(ROOT / "scenarios" / "paper_6_5.yaml"),
           "stop_time": stop, "approach": approach,
           "parameters": [{"name": "mass", "path": "system.vehicle.body.mass",
                           "distribution": {"type": "uniform", "low": 10.35, "high": 12.65}}],
           "sampling": {"method": "random", "samples": samples, "seed": seed},
           "metrics": {"depth_max": {"summary": "depth_hold.max_error"}}}
    p = folder / f"{name}.yaml"
    p.write_text(yaml.safe_dump(doc))
    return p


def _study(path: Path, out: Path, scheduler: str) -> tuple[float, float, int]:
    """(wall s, CPU s of the runs, failed runs) of one study on the cluster ``scheduler``."""
    from uvmms.study import load_study, run_study

    study = load_study(path)
    t0 = time.perf_counter()
    res = run_study(study, out, scheduler=scheduler, progress=False)
    wall = time.perf_counter() - t0
    bad = [r for r in res.rows if r["status"] != "completed"]
    if bad:
        raise RuntimeError(f"{path.name}: {len(bad)} runs failed: {bad[0]['message']}")
    return wall, sum(r.get("cpu_time_s") or 0.0 for r in res.rows), len(bad)


def _warm():
    from multiprocessing import forkserver

    from uvmms.study.runner import _context

    _context()
    forkserver.ensure_running()
    return True


def fresh_worker(tmp: Path, stop: float) -> dict:
    """Part 2: the first run on a new worker against a second one on it."""
    from dask.distributed import Client, LocalCluster
    from uvmms_physics.approach import Approach

    from uvmms.study import load_study
    from uvmms.study.runner import execute

    s = load_study(study_file(tmp, "fw0", samples=1, stop=stop, approach="intermediate", seed=0))
    execute(s.payload(s.runs[0]))  # the FMUs built (or found) outside the clock, as in a user's later study
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cl, \
            Client(cl):
        first = _study(study_file(tmp, "fw1", samples=1, stop=stop, approach="intermediate", seed=1),
                       tmp / "fw1", cl.scheduler_address)
        l1 = load()
        warm = [_study(study_file(tmp, f"fw{k}", samples=1, stop=stop, approach="intermediate", seed=k),
                       tmp / f"fw{k}", cl.scheduler_address) for k in (2, 3)]
    w = min(warm)
    return {"first_s": first[0], "first_cpu_s": first[1], "warm_s": w[0], "warm_cpu_s": w[1], "load": (l1, load())}


def throughput(tmp: Path, samples: int, stop: float) -> dict:
    """Part 3: {(approach, workers): (runs/min, cores used, load)}."""
    from dask.distributed import Client, LocalCluster

    clusters = {}
    try:
        for n in (1, 2):
            cl = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None)
            c = Client(cl)
            c.run(_warm)
            clusters[n] = (cl, c)
            for approach in (Approach.INTERMEDIATE.value, Approach.COARSE.value):  # each worker's first runs (FMU loading) outside the clock
                _study(study_file(tmp, f"w{n}{approach}", samples=2 * n, stop=0.05, approach=approach, seed=99),
                       tmp / f"w{n}{approach}", cl.scheduler_address)
        got, k = {}, 0
        for approach in (Approach.INTERMEDIATE.value, Approach.COARSE.value):
            for n in (1, 2) if Approach.parse(approach).cosim else (2, 1):
                k += 1
                name = f"mc{k}"
                wall, cpu, _ = _study(study_file(tmp, name, samples=samples, stop=stop, approach=approach, seed=k),
                                      tmp / name, clusters[n][0].scheduler_address)
                got[approach, n] = (samples / wall * 60, cpu / wall, load())
                print(f"  {approach}, {n} worker(s): {wall:.1f} s, {samples / wall * 60:.1f} runs/min, "
                      f"cores used {cpu / wall:.2f} (load {load():.1f})", flush=True)
        return got
    finally:
        for cl, c in clusters.values():
            c.close()
            cl.close()


def sections(*, samples: int = 100, stop: float = 1.0, install: bool = True, python: str = "python3") -> list[str]:
    """Parts 1-3 measured now, as markdown lines (printed as they come)."""
    t0 = time.perf_counter()
    lines = ["", "## Cold start", ""]
    if install:
        print("cold start: clone, venv, README install, quick start ...", flush=True)
        c = install_to_first_result(python)
        r1, r2, r3 = c["run1"], c["run2"], c["run3"]
        comp = lambda r: ", ".join(r["compiled"]) or "none"  # noqa: E731
        lines += [
            "A new user's steps, timed one after another in a temporary folder: a `git clone` of the committed "
            "state, `python3 -m venv`, the README's `pip install \".[cosim,plots]\"` (pip's cache of downloaded "
            "wheels used; the uvmms wheel built, its numba kernels compiled into it and the quick start's FMUs "
            "built into an empty user cache, setup.py), then the quick start: `uvmms validate "
            "systems/paper_uvmms.yaml` and `uvmms run scenarios/paper_6_5.yaml --stop 2`, then the same run twice "
            "more, each a new process. "
            "*start-up*: the run's loading and initialising of its units (metadata `startup_s`).",
            "",
            "| step | wall s | start-up s | kernels compiled | load |",
            "|---|---|---|---|---|",
            f"| venv + install (kernels compiled, FMUs built) | {c['install_s']:.1f} | | | {c['load_install']:.1f} |",
            f"| validate | {c['validate_s']:.1f} | | {'yes' if c['validate_compiled'] else 'none'} | |",
            f"| first run (2 s of 6.5) | {r1['wall_s']:.1f} | {r1['startup_s']:.2f} | {comp(r1)} | "
            f"{r1['load']:.1f} |",
            f"| second process's first run | {r2['wall_s']:.1f} | {r2['startup_s']:.2f} | {comp(r2)} | "
            f"{r2['load']:.1f} |",
            f"| third process's run (warm) | {r3['wall_s']:.1f} | {r3['startup_s']:.2f} | {comp(r3)} | "
            f"{r3['load']:.1f} |",
            "",
            f"Install plus quick start (validate and the first run): **{c['install_s'] + c['quick_start_s']:.0f} s** "
            f"(target <= 120 s); the quick start alone **{c['quick_start_s']:.1f} s** (target <= 15 s); the second "
            f"process's start-up **{r2['startup_s']:.2f} s** (target <= 1 s). The install said: "
            + ("; ".join(f"`{ln}`" for ln in c["install_log"]) or "nothing about the kernels") + ".",
        ]
    tmp = Path(tempfile.mkdtemp(prefix="uvmms-bench-study-"))
    try:
        print("cold start: a fresh Dask worker ...", flush=True)
        fw = fresh_worker(tmp, stop)
        lines += [
            "",
            f"A study of one run (6.5 through the FMUs, {stop:g} s) on a new local Dask cluster of one worker "
            f"process, then one more on the same worker (the better of two): first **{fw['first_s']:.1f} s** "
            f"({fw['first_cpu_s']:.1f} CPU s in the run's process), warm **{fw['warm_s']:.1f} s** "
            f"({fw['warm_cpu_s']:.1f} CPU s): ratio **{fw['first_s'] / fw['warm_s']:.2f}** (target <= 2; load "
            f"{fw['load'][0]:.1f}, {fw['load'][1]:.1f}).",
        ]
        print(f"study throughput: {samples} samples x 2 approaches x 1, 2 workers ...", flush=True)
        tp = throughput(tmp, samples, stop)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    lines += [
        "", "## Study throughput", "",
        f"A Monte Carlo of {samples} runs over the vehicle's mass (uniform 10.35-12.65 kg), scenario 6.5 over "
        f"{stop:g} s, on local Dask clusters of 1 and 2 single-threaded worker processes (warmed: fork server "
        "started, FMUs built, each worker's first runs done); each run a forked process (FMUs loaded, run, "
        "metrics). *cores used*: the runs' CPU time over the wall time.",
        "",
        "| approach | runs/min, 1 worker | runs/min, 2 workers | 2 / 1 | cores used (1, 2) | load (1, 2) |",
        "|---|---|---|---|---|---|",
    ]
    for approach, label in (("intermediate", "through the FMUs"), ("coarse", "monolithic (coarse)")):
        (r1, c1, l1), (r2, c2, l2) = tp[approach, 1], tp[approach, 2]
        lines.append(f"| {label} | {r1:.1f} | {r2:.1f} | {r2 / r1:.2f} | {c1:.2f}, {c2:.2f} | {l1:.1f}, {l2:.1f} |")
    lines += ["", f"(Target: through the FMUs, 2 / 1 >= 1.7. These sections took {time.perf_counter() - t0:.0f} s.)"]
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=100, help="runs of each Monte Carlo (default 100)")
    ap.add_argument("--stop", type=float, default=1.0, help="simulated seconds per study run (default 1)")
    ap.add_argument("--no-install", action="store_true", help="leave out part 1 (the fresh venv and install)")
    ap.add_argument("--python", default="python3", help="the interpreter the fresh venv is made with")
    a = ap.parse_args(argv)
    print("\n".join(sections(samples=a.samples, stop=a.stop, install=not a.no_install, python=a.python)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
