"""A payload picked up and released under a ``flow`` (JONSWAP sea over a power-law current, the
flow of scenarios/bluerov2_waves.yaml): FMUs against the monolithic reference over a few seconds,
and the same monolithic reference with the payload's part of the merged link fed the flow at the
wrong point (an ablation: what the check can tell apart).

  python scripts/payload_flow_check.py [--system paper|bluerov2] [--stop 1.0]

paper: scenarios/payload_pickup.yaml (refined, 4 arms; pick-up 0.2 s, release 0.6 s, still-water
level 4 m above the vehicle); bluerov2: the BlueROV2 Heavy of bluerov2_waves.yaml with that sample
at its jaw (intermediate; pick-up at stop/3, release at 2 stop/3). Prints the largest joint,
attitude and vehicle-position errors and the sample's path error (issue 23: 1e-3 rad / 1e-3 m).
Ablations: "link flow" (the payload's part at the last link's CoB: no correction), "merged CoB"
(the merged body's row at the merged CoB, no correction)."""
from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]


def scenario_file(system: str, stop: float, folder: Path) -> Path:
    waves = yaml.safe_load((ROOT / "scenarios" / "bluerov2_waves.yaml").read_text())
    pick = yaml.safe_load((ROOT / "scenarios" / "payload_pickup.yaml").read_text())
    if system == "paper":
        d = pick
        d["system"] = str(ROOT / "systems" / "paper_uvmms.yaml")
        d["flow"] = {**waves["flow"], "surface": -4.0}
        t1, t2 = 0.2 * stop, 0.6 * stop
    else:
        d = waves
        d["system"] = str(ROOT / "systems" / "bluerov2_heavy.yaml")
        pl = pick["payload"]
        pl.update(arm="alpha", initial_state={"twist": [0.0] * 6},
                  pickup={"tolerance": {"position": 0.1, "angle": 0.2}})
        d["payload"] = pl
        t1, t2 = stop / 3, 2 * stop / 3
    d["stop_time"] = stop
    d["payload"].update(pickup_time=round(t1, 6), release_time=round(t2, 6))
    path = folder / f"payload_flow_{system}.yaml"
    path.write_text(yaml.safe_dump(d))
    return path


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--system", choices=("paper", "bluerov2"), default="paper")
    ap.add_argument("--stop", type=float, default=1.0)
    args = ap.parse_args(argv)

    from uvmms_control import load_scenario
    from uvmms_control import payload_flow as pfm
    from uvmms_control.payload_reference import run_monolithic_payload
    from uvmms_cosim.scenario_run import compare, monolithic_columns, run_scenario_cosim
    from uvmms_physics.flow import body_points

    with tempfile.TemporaryDirectory() as tmp:
        sc = load_scenario(scenario_file(args.system, args.stop, Path(tmp)))
    co = run_scenario_cosim(sc)
    P = np.column_stack([co.column(f"payload.p_{i}") for i in (1, 2, 3)])
    rows = []
    saved = pfm.PayloadFlow.correction, pfm.PayloadFlow.flow_points
    try:
        for label in ("payload's own CoB", "link flow (ablation)", "merged CoB (ablation)"):
            if label != "payload's own CoB":
                pfm.PayloadFlow.correction = lambda self, model, data, t, x: np.zeros((model.n_arms, 6))
            if label.startswith("merged"):
                pfm.PayloadFlow.flow_points = lambda self, m, d, x: body_points(m, d, x)
            res, states, events = run_monolithic_payload(sc, with_events=True)
            err = compare(sc, co, monolithic_columns(sc, res))
            rows.append((label, err, float(np.max(np.abs(P - states[:, :3])))))
    finally:
        pfm.PayloadFlow.correction, pfm.PayloadFlow.flow_points = saved
    print(f"{sc.name} ({args.system}) under a flow, {sc.stop_time:g} s, h = {sc.step_size:g} s; events: "
          + ", ".join(f"{e['event']} at {e['time']:g} s" for e in events))
    for label, err, e_pl in rows:
        print(f"  monolithic, payload's part at {label:<24}: joints {err['joints_rad']:.2e} rad, attitude "
              f"{err['attitude_rad']:.2e} rad, vehicle {err['position_m']:.2e} m, sample {e_pl:.2e} m")
    ok = rows[0][1]["joints_rad"] < 1e-3 and rows[0][1]["attitude_rad"] < 1e-3 and rows[0][1]["position_m"] < 1e-3 \
        and rows[0][2] < 1e-3
    print("within 1e-3 rad / 1e-3 m:", "yes" if ok else "NO")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
