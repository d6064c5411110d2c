"""Study throughput on a local Dask cluster of 1 and of 2 single-threaded worker processes,
in one run (side by side, alternating, so that load from other processes spoils both).

    .venv/bin/python bench/bench_study.py               # 16 runs of scenario 6.5 over 1 s, 2 rounds
    .venv/bin/python bench/bench_study.py --runs 8 --stop 0.5 --rounds 1   # quicker

Each cluster is started and its workers' fork servers warmed (imports, numba kernels)
before the clock starts: what is timed is the study itself, from submitting its runs to
the table written (each run: a forked process, its FMUs loaded, the co-simulation through
the FMUs, the metrics). Prints runs per minute per cluster size and the ratio 2 / 1 (the
best round of each). Needs 2 free cores to mean anything: on a busy machine the ratio says
how busy it was, and "cores the runs got" (the runs' CPU time over the wall time) says
how much of the machine the study had.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def study_file(folder: Path, runs: int, stop: float, round_: int) -> Path:
    """Scenario 6.5 through the FMUs, the vehicle's initial depth varied over ``runs``
    values (an FMU parameter: no FMU build in the timed part); the values differ per round
    so that no run is found done."""
    z0 = [round(-0.1 + 0.2 * i / max(runs - 1, 1) + 1e-4 * round_, 9) for i in range(runs)]
    doc = {"format": "uvmms-study/1", "name": f"bench{round_}", "scenario": str(ROOT / "scenarios" / "paper_6_5.yaml"),
           "stop_time": stop, "parameters": [{"name": "z0", "path": "scenario.initial_state.vehicle.position[2]",
                                              "values": z0}],
           "metrics": {"depth_max": {"summary": "depth_hold.max_error"}}}
    p = folder / f"bench{round_}.yaml"
    p.write_text(yaml.safe_dump(doc))
    return p


def _warm():
    from multiprocessing import forkserver

    from uvmms.study.runner import _context

    _context()
    forkserver.ensure_running()
    return True


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=16)
    ap.add_argument("--stop", type=float, default=1.0, help="simulated time per run (s)")
    ap.add_argument("--rounds", type=int, default=2)
    a = ap.parse_args(argv)

    from dask.distributed import Client, LocalCluster

    from uvmms.study import load_study, run_study
    from uvmms.study.runner import execute

    tmp = Path(tempfile.mkdtemp(prefix="bench-study-"))
    s = load_study(study_file(tmp, 1, a.stop, -1))
    execute(s.payload(s.runs[0]))  # builds (or finds cached) the FMUs once, outside the clock
    clusters = {}
    for n in (1, 2):
        cl = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None)
        c = Client(cl)
        c.run(_warm)
        clusters[n] = (cl, c)
    best = {1: None, 2: None}
    print(f"{a.runs} runs of scenario 6.5 through the FMUs, {a.stop:g} s each ({round(a.stop / 0.01)} steps of 10 ms)")
    k = 0
    for r in range(a.rounds):
        for n in (1, 2) if r % 2 == 0 else (2, 1):
            k += 1
            study = load_study(study_file(tmp, a.runs, a.stop, k))
            t0 = time.perf_counter()
            res = run_study(study, tmp / f"out{k}", scheduler=clusters[n][0].scheduler_address,
                            progress=False)
            wall = time.perf_counter() - t0
            bad = [r_ for r_ in res.rows if r_["status"] != "completed"]
            rate = a.runs / wall * 60
            cpu = sum(r_.get("cpu_time_s") or 0.0 for r_ in res.rows)
            print(f"  round {r + 1}: {n} worker(s): {wall:6.1f} s, {rate:6.1f} runs/min, "
                  f"{cpu / a.runs:5.2f} CPU s per run, cores the runs got {cpu / wall:4.2f} (of {n})"
                  + (f"  ({len(bad)} failed: {bad[0]['message']})" if bad else ""), flush=True)
            best[n] = rate if best[n] is None else max(best[n], rate)
    for cl, c in clusters.values():
        c.close()
        cl.close()
    print(f"best: 1 worker {best[1]:.1f} runs/min, 2 workers {best[2]:.1f} runs/min, "
          f"ratio {best[2] / best[1]:.2f} (target >= 1.7)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
