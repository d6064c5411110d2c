"""Parallel against sequential stepping (orchestrator.parallel), paired and alternating.

    python bench/bench_parallel.py [--seconds 1] [--pairs 3] [--case refined_6_6 ...]

Cases: the refined approach on scenario 6.6 (13 plant units); a system of 8 arms (the
paper's system with arms 5-8 added, copies of arms 1-4 at other attachment points, under
scenario 6.6's controllers: arms 5-8 hold q = 0), intermediate; and the paper scenarios
6.4, 6.5, 6.6, intermediate. Every case is built once (FMUs from the cache), warmed up by a
short sequential run, then run ``--pairs`` times each way in one process, alternating
which goes first (off-on, on-off, ...), over the first ``--seconds`` of the scenario.

Per case: the step loop's wall time per macro step (median over the runs; the first step
apart, as orchestrator.run times it), the start-up (loading and initialising the units:
a worker process loads its FMUs again), the speed-up sequential / parallel of each pair
(median, min-max) for the step loop and for the whole run, the CPU of the master and of
its worker processes per step, whether every pair's recorded arrays are bit-identical, and
what ``parallel: auto`` chooses for the scenario's full horizon. The machine's load
average (1 min) is printed before and after: the figures are only comparable at a
similar load, and on a machine loaded by other processes a second process gets a share
of a core, not a core.
"""
from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

CASES = ("refined_6_6", "arms8_6_6", "paper_6_4", "paper_6_5", "paper_6_6")


def eight_arm_scenario(tmp: Path):
    """Scenario 6.6 on the paper's system with 8 arms (arms 5-8: arms 1-4 moved 0.16 m along
    x, holding q = 0); written into ``tmp``."""
    from uvmms_control import load_scenario

    sysd = yaml.safe_load((ROOT / "systems" / "paper_uvmms.yaml").read_text())
    extra = []
    for k, m in enumerate(sysd["manipulators"][:4]):
        m2 = dict(m, name=f"arm{k + 5}")
        x, y, z = m["attachment"]["position"]
        m2["attachment"] = dict(m["attachment"], position=[x + (0.16 if x > 0 else -0.16), y, z])
        extra.append(m2)
    sysd["manipulators"] += extra
    sysd["name"] = "paper_uvmms_8_arms"
    (tmp / "eight_arms.yaml").write_text(yaml.safe_dump(sysd, sort_keys=False))
    scd = yaml.safe_load((ROOT / "scenarios" / "paper_6_6.yaml").read_text())
    scd["system"] = str(tmp / "eight_arms.yaml")
    scd["name"] = "paper_6_6_8_arms"
    for k in range(5, 9):
        scd["arms"][f"arm{k}"] = scd["arms"]["arm2"]
    path = tmp / "paper_6_6_8_arms.yaml"
    path.write_text(yaml.safe_dump(scd, sort_keys=False))
    return load_scenario(path)


def case(name: str, tmp: Path):
    """(scenario, approach) of a case."""
    from uvmms_control import load_scenario

    if name == "refined_6_6":
        return load_scenario(ROOT / "scenarios" / "paper_6_6.yaml"), "refined"
    if name == "arms8_6_6":
        return eight_arm_scenario(tmp), None
    return load_scenario(ROOT / "scenarios" / f"{name}.yaml"), None


class CpuClock:
    """Observer: the master's CPU (process_time) and its workers' (asked of them: one
    message each way, twice a run) from the end of the first step to the end of the last."""

    def __init__(self, n_steps: int):
        self.n_steps = n_steps
        self.w0 = self.w1 = 0.0

    def start(self, ex):
        self.workers = getattr(ex.plan, "workers", [])

    def observe(self, ex):
        if ex.k == 1:
            self.w0 = sum(w.cpu_time() for w in self.workers)
            self.t0 = (time.perf_counter(), time.process_time())
        if ex.k == self.n_steps:
            self.t1 = (time.perf_counter(), time.process_time())
            self.w1 = sum(w.cpu_time() for w in self.workers)


def one_run(sc, ss, mode: str) -> dict:
    from uvmms_cosim.scenario_run import run_scenario_cosim

    steps = int(round((sc.stop_time - sc.start_time) / sc.step_size))
    clock = CpuClock(steps)
    t = time.perf_counter()
    r = run_scenario_cosim(sc, system=ss, parallel=mode, progress=clock)
    wall = time.perf_counter() - t
    n = steps - 1
    return {"loop": r.info["step_loop_s"] / n, "wall": wall, "startup": r.info["startup_s"],
            "master_cpu": (clock.t1[1] - clock.t0[1]) / n, "worker_cpu": (clock.w1 - clock.w0) / n,
            "data": r.data, "parallel": r.info["parallel"], "n": n}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=1.0, help="simulated seconds per run")
    ap.add_argument("--pairs", type=int, default=3)
    ap.add_argument("--case", action="append", choices=CASES, help="(repeatable; default: all)")
    a = ap.parse_args(argv)
    from orchestrator.parallel import choose
    from uvmms_cosim.scenario_run import run_scenario_cosim, scenario_system

    print(f"load average before: {' '.join(open('/proc/loadavg').read().split()[:3])}; "
          f"{os.cpu_count()} processors; {a.pairs} pairs of {a.seconds:g} s simulated")
    print(f"{'case':12s} {'units':>5s} {'seq ms/step':>11s} {'par ms/step':>11s} {'loop speed-up':>20s} "
          f"{'run speed-up':>20s} {'start-up s seq/par':>18s} {'CPU ms/step seq | par master+workers':>37s} "
          f"{'identical':>9s}  auto (full horizon)")
    with tempfile.TemporaryDirectory() as tmpd:
        for name in a.case or CASES:
            sc_full, approach = case(name, Path(tmpd))
            sc = dataclasses.replace(sc_full, stop_time=sc_full.start_time + a.seconds)
            ss = scenario_system(sc, approach=approach)
            run_scenario_cosim(dataclasses.replace(sc, stop_time=sc.start_time + 10 * sc.step_size), system=ss,
                               parallel="off")  # load the FMUs, numba's cache
            runs: dict[str, list] = {"off": [], "on": []}
            for i in range(a.pairs):
                for mode in (("off", "on") if i % 2 == 0 else ("on", "off")):
                    runs[mode].append(one_run(sc, ss, mode))
            off, on = runs["off"], runs["on"]
            loop_r = [x["loop"] / y["loop"] for x, y in zip(off, on)]
            wall_r = [x["wall"] / y["wall"] for x, y in zip(off, on)]
            same = all(x["data"].shape == y["data"].shape and np.array_equal(x["data"], y["data"])
                       for x, y in zip(off, on))
            med = statistics.median
            full_steps = int(round((sc_full.stop_time - sc_full.start_time) / sc_full.step_size))
            auto = choose(ss.system, "auto", n_steps=full_steps).describe()
            cpu_on = med(y["master_cpu"] + y["worker_cpu"] for y in on)
            print(f"{name:12s} {len(ss.system.components):5d} {med(x['loop'] for x in off) * 1e3:11.2f} "
                  f"{med(y['loop'] for y in on) * 1e3:11.2f} "
                  f"{med(loop_r):7.2f} ({min(loop_r):.2f}-{max(loop_r):.2f})".ljust(0)
                  + f"    {med(wall_r):7.2f} ({min(wall_r):.2f}-{max(wall_r):.2f})"
                  f" {med(x['startup'] for x in off):8.2f} / {med(y['startup'] for y in on):5.2f}"
                  f"    {med(x['master_cpu'] for x in off) * 1e3:6.2f} | {med(y['master_cpu'] for y in on) * 1e3:5.2f}"
                  f" + {med(y['worker_cpu'] for y in on) * 1e3:5.2f} = {cpu_on * 1e3:5.2f}"
                  f" {str(same):>9s}  {auto}", flush=True)
    print(f"load average after: {' '.join(open('/proc/loadavg').read().split()[:3])}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
