"""The acceptance check of scenarios/bluerov2_waves.yaml (issue 23): the whole 20 s through the
FMUs (predictor-corrector, the default) and the monolithic reference, compared.

    python scripts/check_waves.py [--stop 20]

Prints the largest joint, attitude and position differences (bound 1e-3 rad / 1e-3 m), the
largest difference of the recorded flow (wave elevation and v_f at every body: the same sea,
evaluated at positions that differ by the position difference), and the co-simulation's
real-time factor of the step loop (the bound: > 1). Exit status 1 if a bound fails."""
from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--stop", type=float, default=20.0)
    a = ap.parse_args(argv)
    from uvmms_control import load_scenario, run_monolithic
    from uvmms_cosim.scenario_run import compare, monolithic_columns, monolithic_record, run_scenario_cosim

    sc = load_scenario(ROOT / "scenarios" / "bluerov2_waves.yaml")
    sc = dataclasses.replace(sc, stop_time=sc.start_time + a.stop)
    t0 = time.perf_counter()
    res = run_monolithic(sc)
    t_mono = time.perf_counter() - t0
    co = run_scenario_cosim(sc)
    mono = monolithic_columns(sc, res)
    err = compare(sc, co, mono)
    names, _, data = monolithic_record(sc, res)
    rec = dict(zip(names, data.T))
    fl = [c for c in rec if c.startswith("fluid.") and c in co.columns]
    d_flow = max(float(np.max(np.abs(co.column(c) - rec[c]))) for c in fl)
    rtf = co.info.get("rtf_step_loop")
    print(f"bluerov2_waves, {a.stop:g} s, FMUs vs monolithic: joints {err['joints_rad']:.3g} rad, "
          f"attitude {err['attitude_rad']:.3g} rad, position {err['position_m']:.3g} m (bound 1e-3)")
    print(f"  recorded flow ({len(fl)} columns: eta, v_f, a_f per body, the end effector's eta, v_f): "
          f"largest difference {d_flow:.3g}")
    print(f"  co-simulation RTF of the step loop: {rtf:.3g} (with start-up: {co.info['rtf']:.3g}); "
          f"monolithic wall {t_mono:.1f} s")
    ok = max(err.values()) < 1e-3 and (rtf is None or rtf > 1)
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
