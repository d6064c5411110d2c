"""The flow field's cost per macro step: one ``FlowSampler.inputs`` call (what the fluid unit and
the monolithic reference do once per step) for the bodies of a scenario, beside the plant
units' own step (vehicle and arms, through the FMUs: ``profile_cosim.py`` gives the per-unit
table of a whole run, the fluid unit's row among them).

    python bench/bench_flow.py [--scenario bluerov2_waves] [--repeats 2000]

Prints microseconds per macro step (the process's CPU time, as ``profile_cosim.py``: other
processes on a shared machine hardly move it; best of 5 rounds of ``--repeats`` calls) for the
scenario's flow at its bodies and end effectors, and for the same flow with 60 / 120 / 240 /
480 wave components, so the cost's growth with the sea's resolution shows."""
from __future__ import annotations

import argparse
import copy
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def per_step_us(flow, points: np.ndarray, h: float, repeats: int) -> float:
    from uvmms_environment.flow import FlowSampler

    s = FlowSampler(flow, 0.0, h)
    s.inputs(points, 0)
    best = np.inf
    for _ in range(5):
        t0 = time.process_time()
        for k in range(repeats):
            s.inputs(points, k)
        best = min(best, (time.process_time() - t0) / repeats)
    return 1e6 * best


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenario", default="bluerov2_waves")
    ap.add_argument("--repeats", type=int, default=2000)
    a = ap.parse_args(argv)
    from uvmms_control import load_scenario
    from uvmms_environment.flow_spec import make_flow
    from uvmms_physics import create_data
    from uvmms_physics.flow import body_points

    sc = load_scenario(ROOT / "scenarios" / f"{a.scenario}.yaml")
    if sc.flow is None:
        print(f"{a.scenario}: no flow")
        return 1
    P = body_points(sc.model, create_data(sc.model), sc.x0())
    pts = np.vstack([P, P[-1:]])  # the bodies and an end effector (the last link's point as its stand-in)
    n_comp = len(sc.flow.waves)
    print(f"{a.scenario}: flow field at {pts.shape[0]} points ({P.shape[0]} bodies + 1 end effector), "
          f"macro step {sc.step_size:g} s")
    print(f"  {'wave components':>16}  {'us / macro step':>16}  {'share of real time':>18}")
    spec = sc.flow.to_dict()
    for n in sorted({n_comp, 60, 120, 240, 480}):
        s2 = copy.deepcopy(spec)
        for p in s2["parts"]:
            if p["type"] == "irregular_sea":
                p["components"] = n
        flow = make_flow(s2, gravity=sc.model.gravity)
        us = per_step_us(flow, pts, sc.step_size, a.repeats)
        mark = "  <- the scenario's" if n == n_comp else ""
        print(f"  {len(flow.waves):>16}  {us:>16.1f}  {us * 1e-6 / sc.step_size:>17.2%}{mark}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
