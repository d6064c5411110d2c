"""Issue 24's pick-up and release case through the FMUs against the monolithic reference.

scenarios/workclass_pickup.yaml (a work-class vehicle, two 6-joint arms; the left one
picks a 2 kg box from a world fixture at 1 s and releases it at 3 s; the right holds),
5 s at 2 ms, with each algorithm: the largest joint (rad) and vehicle position (m)
differences, the events of both runs (the impulse, the energy lost).

    python scripts/payload_events_check.py [--seconds 5] [--algorithms predictor-corrector,gauss-seidel,jacobi]
"""
from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--scenario", default=str(ROOT / "scenarios" / "workclass_pickup.yaml"))
    ap.add_argument("--algorithms", default="predictor-corrector,gauss-seidel,jacobi")
    a = ap.parse_args(argv)
    from uvmms_control import load_scenario
    from uvmms_control.payload_reference import run_monolithic_payload
    from uvmms_cosim.scenario_run import compare, monolithic_columns, run_scenario_cosim

    sc = load_scenario(a.scenario)
    sc = dataclasses.replace(sc, stop_time=a.seconds)
    res, states, _, ev = run_monolithic_payload(sc, with_impulse=True, with_events=True)
    mono = monolithic_columns(sc, res)
    for e in ev:
        print("monolithic", {k: (np.round(v, 6).tolist() if isinstance(v, list) else v) for k, v in e.items()})
    for alg in a.algorithms.split(","):
        t0 = time.perf_counter()
        co = run_scenario_cosim(sc, algorithm=alg)
        err = compare(sc, co, mono)
        P = np.column_stack([co.column(f"payload.p_{i}") for i in (1, 2, 3)])
        print(f"{alg}: joints {err['joints_rad']:.3e} rad, vehicle {err['position_m']:.3e} m, attitude "
              f"{err['attitude_rad']:.3e} rad, payload {np.max(np.abs(P - states[:, :3])):.3e} m "
              f"({time.perf_counter() - t0:.0f} s)")
        for e in co.info.get("events", []):
            m = next((x for x in ev if x["event"] == e["event"]), None)
            if m is not None and "energy_lost" in e:
                print(f"   {e['event']} at {e['time']:g} s: energy lost {e['energy_lost']:.6g} J (monolithic "
                      f"{m['energy_lost']:.6g} J)")
        for n in co.info.get("notes", []):
            print("   note:", n)
    return 0


if __name__ == "__main__":
    sys.exit(main())
