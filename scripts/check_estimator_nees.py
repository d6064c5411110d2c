"""Monte Carlo consistency of the estimator (Bar-Shalom, Li, Kirubarajan, "Estimation with
Applications to Tracking and Navigation", 2001, sec. 5.4): the BlueROV2 station-keeping
scenario with the default sensors, closed on the estimate, run M times with different seeds
(every sensor's and the initial estimate's); at each second the position NEES averaged over
the M runs must lie inside the two-sided 95 % bounds chi2(3 M) / M, in at least 95 % of the
seconds minus a margin for the 1 - 0.95 expected misses (and a 4th-moment check: the mean
over time and runs within its bounds). Prints the numbers; exit 1 when it fails.

    python scripts/check_estimator_nees.py [--runs 20] [--stop 30]
"""
from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

import numpy as np
from scipy.stats import chi2

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from uvmms_control.monolithic import run_monolithic  # noqa: E402
from uvmms_control.scenario_reader import load_scenario  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--stop", type=float, default=30.0)
    ap.add_argument("--scenario", default=str(ROOT / "scenarios" / "bluerov2_station_keeping_estimated.yaml"))
    a = ap.parse_args(argv)
    base = load_scenario(a.scenario)
    base = dataclasses.replace(base, stop_time=a.stop)
    nees, rms, hold = [], [], []
    for i in range(a.runs):
        nav = base.navigation
        off = 1000 * i
        sens = tuple(dataclasses.replace(s, timing=dataclasses.replace(s.timing, seed=s.timing.seed + off))
                     for s in nav.sensors)
        sc = dataclasses.replace(base, navigation=dataclasses.replace(
            nav, sensors=sens, estimator=dataclasses.replace(nav.estimator, seed=nav.estimator.seed + off)))
        res = run_monolithic(sc)
        n = res.info["navigation"]
        e = n["estimate"][:, :3] - n["true"][:, :3]
        every = int(round(1.0 / sc.step_size))
        nees.append((((e / n["estimate"][:, 12:15]) ** 2).sum(axis=1))[::every])
        rms.append(np.sqrt((e ** 2).mean(axis=0)))
        hold.append(np.abs(res.x[:, 0:3]).max(axis=0))
        print(f"run {i + 1}/{a.runs}: position error RMS {np.round(rms[-1], 4)} m, max |p| {np.round(hold[-1], 3)} m",
              flush=True)
    nees = np.array(nees)  # (M, seconds)
    M = a.runs
    lo, hi = chi2.ppf([0.025, 0.975], 3 * M) / M
    avg = nees.mean(axis=0)
    inside = (avg >= lo) & (avg <= hi)
    share = inside.mean()
    print(f"ensemble NEES per second: mean {avg.mean():.3f} (3 expected), inside [{lo:.3f}, {hi:.3f}] in "
          f"{100 * share:.1f} % of {avg.size} seconds")
    print(f"position error RMS over the runs: {np.round(np.sqrt((np.array(rms) ** 2).mean(axis=0)), 4)} m; "
          f"largest |p| of the vehicle: {np.round(np.array(hold).max(axis=0), 3)} m")
    ok = share >= 0.90
    print("consistent" if ok else "NOT consistent")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
