"""The issue-26 acceptance check of the tether and seabed units over the whole scenario:
scenarios/bluerov2_tether_seabed.yaml (20 s) through the FMUs (predictor-corrector)
against the monolithic reference; prints the largest differences (vehicle position,
attitude, joints, tether tension, contact forces) and the peak tension and contact force,
and exits 1 when a difference exceeds 1e-3 m / 1e-3 rad.

    python scripts/tether_seabed_check.py [--stop 20] [--algorithm predictor-corrector] [--flow]

--flow: the scenario's uniform current replaced by a flow field (FLOW below: a 1/7
power-law current of 0.25 m/s at the surface plus a small JONSWAP sea), in which the
tether's nodes, the vehicle and the arm's links all sit.
"""
from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
FLOW = {"surface": 0.0, "water_depth": 10.25, "parts": [
    {"type": "power_law", "velocity": [-0.25, 0.05], "exponent": 1 / 7},
    {"type": "irregular_sea", "spectrum": "jonswap", "significant_height": 0.3, "peak_period": 5.0, "gamma": 3.3,
     "direction": "pi/6", "spreading": 4, "components": 60, "seed": 2026}]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--stop", type=float, default=None)
    ap.add_argument("--algorithm", default="predictor-corrector")
    ap.add_argument("--flow", action="store_true", help="a flow field (FLOW) in place of the uniform current")
    a = ap.parse_args(argv)
    from uvmms_control import load_scenario
    from uvmms_control.monolithic import run_monolithic
    from uvmms_cosim.scenario_run import compare, monolithic_columns, run_scenario_cosim

    sc = load_scenario(ROOT / "scenarios" / "bluerov2_tether_seabed.yaml")
    if a.stop is not None:
        sc = dataclasses.replace(sc, stop_time=a.stop)
    if a.flow:
        from uvmms_environment.flow_spec import make_flow
        sc = dataclasses.replace(sc, current=None, flow=make_flow(FLOW, gravity=sc.model.gravity))
    t0 = time.perf_counter()
    res = run_monolithic(sc)
    t1 = time.perf_counter()
    co = run_scenario_cosim(sc, algorithm=a.algorithm)
    t2 = time.perf_counter()
    err = compare(sc, co, monolithic_columns(sc, res))
    env = res.info["environment"]
    T = co.column("tether.T_vehicle")
    n = len(sc.seabed.radii)
    F = np.column_stack([co.column(f"seabed.f_n_{i}") for i in range(1, n + 1)])
    print(f"monolithic {t1 - t0:.2f} s, FMUs ({a.algorithm}) {t2 - t1:.2f} s wall for {sc.stop_time:g} s")
    print(f"FMUs vs monolithic: position {err['position_m']:.3e} m, attitude {err['attitude_rad']:.3e} rad, "
          f"joints {err['joints_rad']:.3e} rad")
    print(f"  tether tension at the vehicle {np.max(np.abs(env['tether']['T_vehicle'] - T)):.3e} N, "
          f"contact normal forces {np.max(np.abs(env['seabed']['f_n'] - F)):.3e} N")
    print(f"peak tether tension {T.max():.4g} N at the vehicle, {co.column('tether.T_anchor').max():.4g} N at the "
          f"surface point; peak contact force {F.sum(axis=1).max():.4g} N (one point {F.max():.4g} N)")
    ok = err["position_m"] < 1e-3 and err["attitude_rad"] < 1e-3 and err["joints_rad"] < 1e-3
    print("holds" if ok else "DOES NOT HOLD: a difference exceeds 1e-3 m / 1e-3 rad")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
