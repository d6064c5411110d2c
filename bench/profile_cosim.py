"""Where one scenario's co-simulation time goes, per unit type and per FMI call.

    python bench/profile_cosim.py [--scenario paper_6_4] [--seconds 2] [--no-cprofile]

Two runs of the first ``--seconds`` of the scenario (after a short warm-up run that loads
the FMUs and numba's cache):

1. *Per unit*: every FMI call of the master (``FmuInstance.get``, ``set``, ``do_step``,
   ``get_state``, ``set_state``, ``free_state``) timed on the process's CPU clock
   (``time.process_time``: other processes on a loaded machine hardly move it) around it, summed per unit type (vehicle, arm, joint controller, vehicle controller,
   references; the unit name without its arm number) and call. The time of a call is
   everything the FMU does for it: the C layer of pythonfmu, the slave's Python, the
   kernels. The rest of the step loop (master, exchange, recorder, peak observer) is
   the loop's CPU time (from the end of the first step, as ``bench_speed``) minus the sum
   (the first step's calls are in the sums: about 0.1 % here). The timer itself adds
   about 0.5 us per call.
2. *cProfile* (unless ``--no-cprofile``): the shares of the profiled time by area
   (``bench_cosim.area``), and the ``--top`` functions with the most own time. Profiling slows
   Python code several times more than compiled code, so read its shares as an order.

Microseconds are per macro step (``us/step``) and per call (``us/call``).
"""
from __future__ import annotations

import argparse
import collections
import cProfile
import dataclasses
import pstats
import re
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

CALLS = ("get", "set", "do_step", "get_state", "set_state", "free_state")


def unit_type(name: str) -> str:
    """The unit's type from its instance name: 'arm2' -> 'arm', 'joint_controller_arm1' -> 'joint_controller'."""
    if name.startswith("joint_controller"):
        return "joint_controller"
    return re.sub(r"_?\d+$", "", name)


def timed_run(sc, system=None):
    """(per (type, call): [seconds, calls], step-loop seconds, steps) of one run."""
    from bench_speed import CpuClock
    from orchestrator import fmu
    from uvmms_cosim.scenario_run import run_scenario_cosim

    acc = collections.defaultdict(lambda: [0.0, 0])
    real = {c: getattr(fmu.FmuInstance, c) for c in CALLS}
    pc = time.process_time  # CPU time: other processes on a loaded machine hardly move it

    def wrap(call, fn):
        def timed(self, *a):
            t0 = pc()
            try:
                return fn(self, *a)
            finally:
                e = acc[(unit_type(self.name), call)]
                e[0] += pc() - t0
                e[1] += 1
        return timed

    for c, fn in real.items():
        setattr(fmu.FmuInstance, c, wrap(c, fn))
    try:
        clock = CpuClock()
        run_scenario_cosim(sc, progress=clock, system=system)
    finally:
        for c, fn in real.items():
            setattr(fmu.FmuInstance, c, fn)
    steps = int(round((sc.stop_time - sc.start_time) / sc.step_size))
    return acc, clock.seconds(), steps - 1  # the clock runs from the end of the first step


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenario", default="paper_6_4")
    ap.add_argument("--seconds", type=float, default=2.0)
    ap.add_argument("--no-cprofile", action="store_true")
    ap.add_argument("--top", type=int, default=25, help="functions listed by own time")
    ap.add_argument("--floor", action="store_true", help="the trivial-FMU floor of the same topology (bench_speed)")
    a = ap.parse_args(argv)
    from uvmms_control import load_scenario
    from uvmms_cosim.scenario_run import run_scenario_cosim

    sc = load_scenario(ROOT / "scenarios" / f"{a.scenario}.yaml")
    system = None
    if a.floor:
        from bench_speed import floor_system

        system = floor_system(sc)
    run_scenario_cosim(dataclasses.replace(sc, stop_time=sc.start_time + 10 * sc.step_size),
                       system=system)  # load, numba cache
    sc = dataclasses.replace(sc, stop_time=sc.start_time + a.seconds)
    acc, loop_s, steps = timed_run(sc, system)
    print(f"{a.scenario}{' (floor)' if a.floor else ''}, {a.seconds:g} s simulated, {steps} steps: step loop {loop_s:.3f} s CPU = "
          f"{loop_s / steps * 1e6:.0f} us/step (RTF {a.seconds / loop_s:.2f})")
    types = sorted({t for t, _ in acc})
    print(f"\n{'unit type':18s} " + " ".join(f"{c:>17s}" for c in CALLS) + f" {'total us/step':>14s} {'share':>6s}")
    print(f"{'':18s} " + " ".join(f"{'us/step (us/call)':>17s}" for _ in CALLS))
    in_units = 0.0
    for t in types:
        cells, tot = [], 0.0
        for c in CALLS:
            s, n = acc.get((t, c), (0.0, 0))
            tot += s
            cells.append(f"{s / steps * 1e6:7.1f} ({s / n * 1e6:6.1f})" if n else f"{'-':>17s}")
        in_units += tot
        print(f"{t:18s} " + " ".join(cells) + f" {tot / steps * 1e6:14.1f} {tot / loop_s:6.1%}")
    rest = loop_s - in_units
    print(f"{'master, recorder, peaks (rest)':50s} {rest / steps * 1e6:.1f} us/step {rest / loop_s:6.1%}")
    if a.no_cprofile:
        return 0
    from bench_cosim import AREAS, area

    prof = cProfile.Profile()
    prof.enable()
    run_scenario_cosim(sc, system=system)
    prof.disable()
    st = pstats.Stats(prof)
    total = sum(v[2] for v in st.stats.values())
    shares = dict.fromkeys(AREAS, 0.0)
    for k, v in st.stats.items():
        shares[area(k)] += v[2] / total
    print("\ncProfile shares of the profiled time: " + ", ".join(f"{k} {v:.0%}" for k, v in shares.items()))
    print(f"\nthe {a.top} functions with the most own time (tottime s, calls, file:line function):")
    rows = sorted(st.stats.items(), key=lambda kv: -kv[1][2])[:a.top]
    for (f, line, fn), v in rows:
        f = re.sub(r".*/(fmus|uvmms_\w+|orchestrator|fmpy|numba|numpy)/", r"\1/", f)
        print(f"  {v[2]:7.3f} {v[1]:8d}  {f}:{line} {fn}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
