"""Peak memory of a run against its simulated length: does a long run need more than a
short one?

    python bench/bench_memory.py                                   # coarse 6.6, 60 s and 600 s
    python bench/bench_memory.py --approach intermediate --stops 20 200
    python bench/bench_memory.py --no-plots --stops 30 300 --out results/bench_memory

Each run is ``python -m uvmms run SCENARIO --approach A --stop T`` (plots and summary
included, as a user runs it) in a fresh subprocess after one short warm-up run (the
FMUs built, numba's cache loaded), and its peak resident set is read from
``getrusage(RUSAGE_CHILDREN).ru_maxrss`` of a fresh wrapper process whose only child the
run is. Prints each run's peak, its CSV's size and the ratio of the longest to the
shortest; exits 1 if that ratio is above ``--limit`` (default 1.3, issue 22's bound for
600 s against 60 s).

Where the memory of a run went before: the coarse run kept every control sample's
record (a dict of arrays per 2 ms) and every row, then built the summary from the whole
record; the FMU run kept every row in the recorder and copied them into one array.
Now the rows go to the CSV as they come and the summary, the checks and the plots read
them back a chunk (or a column) at a time.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


_WRAPPER = ("import resource, subprocess, sys\n"
            "r = subprocess.run(sys.argv[1:], capture_output=True, text=True)\n"
            "sys.stderr.write(r.stderr)\n"
            "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)\n"
            "sys.exit(r.returncode)\n")


def _run(scenario: str, approach: str, stop: float, out: Path, plots: bool) -> tuple[float, float, int]:
    """(wall s, peak RSS in MB, CSV bytes) of one CLI run: started by a fresh wrapper
    process, whose only child it is, so that the wrapper's RUSAGE_CHILDREN maximum is the
    run's own peak."""
    cmd = [sys.executable, "-m", "uvmms", "run", scenario, "--approach", approach, "--stop", f"{stop:g}",
           "--out", str(out), "--quiet"] + ([] if plots else ["--no-plots"])
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    t = time.perf_counter()
    r = subprocess.run([sys.executable, "-c", _WRAPPER, *cmd], cwd=ROOT, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t
    if r.returncode != 0:
        raise SystemExit(f"bench_memory: {' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip()[-400:]}")
    rss = float(r.stdout.split()[-1]) / 1024.0  # ru_maxrss: kB on Linux
    size = sum(p.stat().st_size for p in out.glob("*/signals.csv"))
    return wall, rss, size


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="scenarios/paper_6_6.yaml")
    ap.add_argument("--approach", default="coarse", choices=("coarse", "intermediate", "refined"))
    ap.add_argument("--stops", nargs="+", type=float, default=[60.0, 600.0], metavar="T")
    ap.add_argument("--no-plots", action="store_true")
    ap.add_argument("--out", type=Path, help="keep the run folders here (default: a temporary folder)")
    ap.add_argument("--limit", type=float, default=1.3, help="largest allowed ratio longest/shortest (default 1.3)")
    a = ap.parse_args(argv)
    stops = sorted(a.stops)
    with tempfile.TemporaryDirectory(prefix="bench_memory_") as tmp:
        tmp = a.out or Path(tmp)
        w, _, _ = _run(a.scenario, a.approach, min(stops[0], 0.1), tmp / "warm", False)
        print(f"warm-up ({a.approach}, 0.1 s): {w:.1f} s")
        peaks = []
        print(f"{'stop [s]':>9}{'peak RSS [MB]':>15}{'CSV [MB]':>10}{'wall [s]':>10}")
        for s in stops:
            wall, rss, size = _run(a.scenario, a.approach, s, tmp / f"run{s:g}", not a.no_plots)
            peaks.append(rss)
            print(f"{s:>9g}{rss:>15.1f}{size / 1e6:>10.1f}{wall:>10.1f}", flush=True)
    ratio = peaks[-1] / peaks[0]
    ok = ratio < a.limit
    print(f"peak RSS {stops[-1]:g} s / {stops[0]:g} s = {ratio:.3f} ({'<' if ok else '>='} {a.limit:g})")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
