"""Cost per macro step of the paper's three approaches (Section 5) on scenario 6.5,
measured side by side in one run: coarse (the monolithic reference, one block),
intermediate (one FMU per arm) and refined (one FMU per link), all at the scenario's
step with the same controllers.

    python bench/bench_approaches.py [--window T0 T1] [--scenario paper_6_5]

The window (default 10-15 s of 6.5, where the first joints move) is run once per
approach after a short warm-up run that builds the FMUs and compiles the kernels, so
the numbers are the stepping cost only. Shared machines are noisy: compare the ratios.
"""
from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from uvmms_cosim.scenario_run import compare, monolithic_columns, run_scenario_cosim, scenario_system  # noqa: E402
from uvmms_control import load_scenario, run_monolithic  # noqa: E402
from uvmms_physics.approach import COSIM_APPROACHES, Approach  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="paper_6_5")
    ap.add_argument("--window", nargs=2, type=float, default=(10.0, 15.0), metavar=("T0", "T1"))
    a = ap.parse_args(argv)
    base = load_scenario(ROOT / "scenarios" / f"{a.scenario}.yaml")
    sc = dataclasses.replace(base, start_time=a.window[0], stop_time=a.window[1])
    warm = dataclasses.replace(sc, stop_time=sc.start_time + 5 * sc.step_size)
    H = sc.step_size
    n = int(round((sc.stop_time - sc.start_time) / H))
    rec = H * max(1, round(sc.record.interval / H))
    run_monolithic(warm, step_size=H, record_interval=rec)
    t = time.perf_counter()
    mono = monolithic_columns(sc, run_monolithic(sc, step_size=H, record_interval=rec))
    rows = [(Approach.COARSE, 1, 0, time.perf_counter() - t, None)]
    for ap_name in COSIM_APPROACHES:
        ss = scenario_system(sc, approach=ap_name)
        run_scenario_cosim(warm, system=ss)
        t = time.perf_counter()
        co = run_scenario_cosim(sc, system=ss)
        wall = time.perf_counter() - t
        plant = sum(1 for c in ss.system.components if c.name == "vehicle" or "_controller" not in c.name
                    and c.name not in ("references", "current"))
        rows.append((ap_name, plant, len(ss.system.connections), wall, compare(sc, co, mono)))
    print(f"{a.scenario} {sc.start_time:g}-{sc.stop_time:g} s, H = {H * 1e3:g} ms, {n} macro steps")
    print(f"{'approach':13s} {'plant units':>11s} {'connections':>11s} {'ms/step':>8s} {'x coarse':>8s} "
          f"{'joints err rad':>14s} {'att. err rad':>12s}")
    c0 = rows[0][3] / n
    for name, units, ncon, wall, err in rows:
        e = ("-", "-") if err is None else (f"{err['joints_rad']:.1e}", f"{err['attitude_rad']:.1e}")
        print(f"{name:13s} {units:11d} {ncon:11d} {wall / n * 1e3:8.2f} {wall / n / c0:8.1f} {e[0]:>14s} {e[1]:>12s}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
