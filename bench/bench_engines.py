"""One SSP package, three ways, measured in one run: libcosim's fixed-step algorithm,
our orchestrator's Jacobi (the same exchange) and its default predictor-corrector.

    python bench/bench_engines.py [--scenario paper_6_5] [--stop 20]

Every engine runs in its own process pinned to one core (pythonfmu units share one
interpreter lock; libcosim's thread pool gains nothing), one after the other on the
same core, after one untimed warm-up run of each so that FMU unpacking and numba's
cache are out of the timings (``measure``). The wall time is the run's own (from after loading to
the end), as each engine reports it. RTF = simulated time / wall time.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

CHILD = r"""
import json, os, sys, time
sys.path.insert(0, {root!r})
os.sched_setaffinity(0, {{{cpu}}})
engine, ssp, stop = sys.argv[1], sys.argv[2], float(sys.argv[3])
if engine == "libcosim":
    from orchestrator.libcosim_engine import run_ssp_libcosim
    res = run_ssp_libcosim(ssp, stop_time=stop, pin=False)
else:
    from orchestrator.run import run_ssp
    res = run_ssp(ssp, algorithm=engine, stop_time=stop)
print(json.dumps({{"wall": res.info["wall_time_s"], "rows": len(res.data), "cpu": time.process_time(),
                  "total": time.perf_counter()}}))
"""
# "cpu" (the child's CPU time) and "total" (its clock at the end) include its start-up:
# the difference between two runs of one engine to two stop times is the stepping alone.


def run(engine: str, ssp: Path, stop: float, cpu: int) -> dict:
    """The run's numbers; ``total`` is the child's wall time from its start (time.perf_counter
    is the system's monotonic clock, shared by parent and child on Linux)."""
    import time

    code = CHILD.format(root=str(ROOT), cpu=cpu)
    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", code, engine, str(ssp), repr(stop)], capture_output=True,
                         text=True, cwd=ROOT)
    if out.returncode != 0:
        raise RuntimeError(f"{engine}: {out.stderr[-2000:]}")
    res = json.loads(out.stdout.strip().splitlines()[-1])
    res["total"] -= t0
    return res


def stepping(longs: list[dict], shorts: list[dict]) -> tuple[float | None, float | None]:
    """(wall s, CPU s) of the steps between two stop times: the best (least) of the runs to
    the later one minus the best of those to the earlier one, start-up, loading and
    initialisation cancelled; the runs are taken after a warm-up (unpacking, numba's
    cache), alternating, so that a burst of load spoils one run, not the difference. A
    difference that is not positive (the load swamped the steps) is None, never printed
    as a negative time."""
    w = min(x["total"] for x in longs) - min(x["total"] for x in shorts)
    c = min(x["cpu"] for x in longs) - min(x["cpu"] for x in shorts)
    return (w if w > 0 else None), (c if c > 0 else None)


def measure(engines, ssp: Path, short_stop: float, stop: float, cpu: int, rounds: int = 2) -> dict:
    """engine -> {"wall": best run's own wall time to ``stop``, "steps_wall", "steps_cpu"
    (stepping), "runs": the runs to ``stop``}: one untimed warm-up run of each engine, then
    ``rounds`` rounds of a run to ``short_stop`` and one to ``stop`` of every engine in turn."""
    for e in engines:
        run(e, ssp, short_stop, cpu)  # warm-up: unpack, numba cache
    shorts, longs = {e: [] for e in engines}, {e: [] for e in engines}
    for _ in range(rounds):
        for e in engines:
            shorts[e].append(run(e, ssp, short_stop, cpu))
            longs[e].append(run(e, ssp, stop, cpu))
    out = {}
    for e in engines:
        sw, sc = stepping(longs[e], shorts[e])
        out[e] = {"wall": min(x["wall"] for x in longs[e]), "steps_wall": sw, "steps_cpu": sc, "runs": longs[e]}
    return out


def ratio(a: float | None, b: float | None) -> str:
    """a / b to two decimals, or "n/a" where either is missing (see stepping)."""
    return "n/a" if a is None or b is None else f"{a / b:.2f}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenario", default="paper_6_5")
    ap.add_argument("--stop", type=float, default=20.0)
    a = ap.parse_args()
    from uvmms_cosim.scenario_run import export_scenario_ssp
    from uvmms_control import load_scenario

    sc = load_scenario(ROOT / "scenarios" / f"{a.scenario}.yaml")
    sc = dataclasses.replace(sc, stop_time=min(sc.stop_time, a.stop))
    tmp = Path(tempfile.mkdtemp(prefix="uvmms-bench-"))
    ssp = export_scenario_ssp(sc, tmp / f"{a.scenario}.ssp")
    cpu = min(os.sched_getaffinity(0))
    engines = ["libcosim", "jacobi", "predictor-corrector"]
    res = measure(engines, ssp, min(1.0, sc.stop_time), sc.stop_time, cpu, rounds=1)
    sim = sc.stop_time - sc.start_time
    print(f"{a.scenario}: {sim:g} s simulated at a {sc.step_size * 1e3:g} ms step, each engine on cpu {cpu}")
    print(f"{'engine':28s} {'wall s':>8s} {'RTF':>6s} {'vs libcosim':>12s}")
    base = res["libcosim"]["wall"]
    for e in engines:
        w = res[e]["wall"]
        label = {"libcosim": "libcosim fixed-step", "jacobi": "uvmms jacobi",
                 "predictor-corrector": "uvmms predictor-corrector"}[e]
        print(f"{label:28s} {w:8.2f} {sim / w:6.2f} {w / base:11.2f}x  steps (CPU) "
              f"{ratio(res[e]['steps_cpu'], res['libcosim']['steps_cpu'])}x")


if __name__ == "__main__":
    main()
