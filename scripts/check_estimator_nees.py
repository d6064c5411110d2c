"""Monte Carlo consistency of the estimator (Bar-Shalom, Li, Kirubarajan, "Estimation with
Applications to Tracking and Navigation", 2001, sec. 5.4.2): the BlueROV2 station-keeping
scenario with the default sensors, closed on the estimate. The ensemble-averaged NEES at
every tick must lie inside its two-sided 95 % interval chi2(n M) / M (n = 3 for the position)
at 90 % of the ticks at least (95 % expected) and its mean over the run inside it too.

Two ensembles (M members, every seed moved by 1000 per member; uvmms_sensors/consistency.py):
  default        the filter replayed over the recorded truth of one closed-loop run (the test,
                 tests/test_estimator.py, does this with 8 members; here 20 by default)
  --closed-loop  M closed-loop runs, each with its own truth (the vehicle moved by its own
                 estimate; slower: a run each), NEES sampled each second

Prints the numbers (position, velocity and attitude NEES); exit 1 when the position fails.

    python scripts/check_estimator_nees.py [--runs 20] [--stop 30] [--closed-loop]
"""
from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from uvmms_control.monolithic import run_monolithic  # noqa: E402
from uvmms_control.scenario_reader import load_scenario  # noqa: E402
from uvmms_sensors import consistency  # noqa: E402

BLOCKS = {"position": slice(0, 3), "velocity": slice(3, 6), "attitude": slice(6, 9), "all 9": slice(0, 9)}


def _closed_loop(base, M):
    runs = []
    for i in range(M):
        sc = dataclasses.replace(base, navigation=consistency.with_seeds(base.navigation, i))
        n = run_monolithic(sc).info["navigation"]
        r = consistency.replay(sc.navigation, sc.x0(), sc.step_size, consistency.truth_motion(n))
        every = int(round(1.0 / sc.step_size))
        runs.append({"error": r["error"][::every], "P": r["P"][::every]})
        print(f"closed loop {i + 1}/{M}: position error RMS {np.round(np.sqrt((r['error'][:, :3] ** 2).mean(0)), 4)} m",
              flush=True)
    return runs


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--stop", type=float, default=30.0)
    ap.add_argument("--closed-loop", action="store_true")
    ap.add_argument("--scenario", default=str(ROOT / "scenarios" / "bluerov2_station_keeping_estimated.yaml"))
    a = ap.parse_args(argv)
    base = dataclasses.replace(load_scenario(a.scenario), stop_time=a.stop)
    if a.closed_loop:
        runs = _closed_loop(base, a.runs)
    else:
        n = run_monolithic(base).info["navigation"]
        runs = consistency.ensemble(base.navigation, base.x0(), base.step_size, consistency.truth_motion(n), a.runs)
    ok = True
    for name, blk in BLOCKS.items():
        E = consistency.ensemble_nees(runs, blk)
        good = E.inside >= 0.90 and E.lo <= E.mean <= E.hi
        ok = ok and (good or name != "position")
        print(f"{name} NEES ({E.dof} dof, {E.members} members, {E.eps.size} times): mean {E.mean:.3f}, inside "
              f"[{E.lo:.3f}, {E.hi:.3f}] at {100 * E.inside:.1f} % of the times: "
              f"{'consistent' if good else 'NOT consistent'}")
    print(f"position error RMS over the members: {np.round(E.rms, 4)} m")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
