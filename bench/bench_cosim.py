"""Real-time factor of each paper scenario through the FMUs (default settings) next to
the monolithic reference's, measured in the same run, and where the co-simulation's time
goes (physics kernels inside the units, the units' Python, the FMI calls, the master).

    python bench/bench_cosim.py [--quick] [--scenarios paper_6_5 ...]

RTF = simulated time / wall time (> 1: faster than real time). The breakdown comes from
a second, profiled run of the first seconds (profiling slows everything, so only the
shares are reported from it).
"""
from __future__ import annotations

import argparse
import cProfile
import dataclasses
import pstats
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from uvmms_cosim.scenario_run import run_scenario_cosim  # noqa: E402
from uvmms_control import load_scenario, run_monolithic  # noqa: E402

KERNELS = ("unit_kernels.py", "kernels.py")
AREAS = ("physics kernels", "plant units' Python (adapters, units)", "controller units' Python",
         "FMI calls (orchestrator/fmi2.py, fmpy, ctypes)", "master algorithm and exchange", "peak observer",
         "recorder", "other (numpy internals, builtins, setup)")


def area(key) -> str:
    """The area of one profiled function (file, line, name) for ``breakdown``. The time
    inside a ctypes call (the FMU's C layer) is its caller's own time: the FMI line."""
    f, _, fn = key
    if f.endswith(KERNELS):
        return AREAS[0]
    if "/fmus/controllers/" in f or "/uvmms_control/" in f:
        return AREAS[2]
    if "/fmus/" in f or "/uvmms_physics/" in f:
        return AREAS[1]
    if f.endswith(("/orchestrator/fmu.py", "/orchestrator/fmi2.py")) or "fmpy" in f or fn.startswith("<built-in method _ctypes"):
        return AREAS[3]
    if "/orchestrator/peaks.py" in f:
        return AREAS[5]
    if "/orchestrator/recording.py" in f or fn.startswith("observe") and "/orchestrator/master.py" in f:
        return AREAS[6]
    if "/orchestrator/" in f or "/uvmms_cosim/" in f:
        return AREAS[4]
    return AREAS[7]


def breakdown(sc, seconds: float) -> dict:
    """Shares of the profiled time of a run of the first ``seconds`` by ``area``."""
    prof = cProfile.Profile()
    short = dataclasses.replace(sc, stop_time=sc.start_time + seconds)
    prof.enable()
    run_scenario_cosim(short)
    prof.disable()
    st = pstats.Stats(prof).stats
    total = sum(v[2] for v in st.values())  # tottime summed = profiled wall
    shares = dict.fromkeys(AREAS, 0.0)
    for k, v in st.items():
        shares[area(k)] += v[2] / total
    return shares


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="first 5 s of each scenario")
    ap.add_argument("--scenarios", nargs="*", default=["paper_6_4", "paper_6_5", "paper_6_6"])
    a = ap.parse_args()
    print(f"{'scenario':10s} {'sim s':>6s} {'H ms':>5s} {'FMU wall s':>10s} {'FMU RTF':>8s} "
          f"{'mono wall s':>11s} {'mono RTF':>9s} {'FMU/mono':>9s}")
    shares = {}
    for name in a.scenarios:
        sc = load_scenario(ROOT / "scenarios" / f"{name}.yaml")
        if a.quick:
            sc = dataclasses.replace(sc, stop_time=sc.start_time + 5.0)
        T = sc.stop_time - sc.start_time
        run_scenario_cosim(dataclasses.replace(sc, stop_time=sc.start_time + 0.1))  # build / load once
        t0 = time.perf_counter()
        co = run_scenario_cosim(sc)
        t_co = time.perf_counter() - t0
        t0 = time.perf_counter()
        run_monolithic(sc)
        t_mo = time.perf_counter() - t0
        print(f"{name:10s} {T:6.1f} {sc.step_size * 1e3:5.1f} {t_co:10.2f} {T / t_co:8.2f} {t_mo:11.2f} "
              f"{T / t_mo:9.2f} {t_co / t_mo:9.2f}", flush=True)
        shares[name] = breakdown(sc, 2.0)
    print("\nwhere the co-simulation's time goes (profiled run of 2 s; shares of profiled time)")
    for name, sh in shares.items():
        print(f"  {name}: " + ", ".join(f"{k} {v:.0%}" for k, v in sh.items()))


if __name__ == "__main__":
    main()
