"""The paper scenarios through FMI 3.0 units against the FMI 2.0 runs (issue 29).

For each scenario: the FMUs run as FMI 2.0 (all units), FMI 3.0 (all units) and mixed
(the vehicle, arm1 and the references unit FMI 3.0, the rest 2.0), through our master
with the scenario's algorithm and step, to ``--stop`` seconds; prints the largest
difference of every recorded signal from the FMI 2.0 run (the bound is 1e-12).

    python scripts/fmi3_paper_check.py [--stop S] [SCENARIO ...]   (default: paper_6_4 paper_6_5 paper_6_6)
"""
from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
TOL = 1e-12


def main(argv=None) -> int:
    from uvmms_control.scenario_reader import load_scenario
    from uvmms_cosim.fmi_version import FmiChoice
    from uvmms_cosim.scenario_run import run_scenario_cosim

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scenarios", nargs="*", default=["paper_6_4", "paper_6_5", "paper_6_6"])
    ap.add_argument("--stop", type=float, default=None, help="stop time (default: the scenario's)")
    a = ap.parse_args(argv)
    bad = 0
    for name in a.scenarios:
        sc = load_scenario(ROOT / "scenarios" / f"{name}.yaml")
        runs = {}
        for label, choice in (("2.0", None), ("3.0", FmiChoice(3)),
                              ("mixed", FmiChoice(2, (("vehicle", 3), ("arm1", 3), ("references", 3))))):
            t0 = time.time()
            runs[label] = run_scenario_cosim(dataclasses.replace(sc, fmi=choice), stop_time=a.stop)
            print(f"{name} {label}: {runs[label].data.shape[0]} rows, {time.time() - t0:.1f} s", flush=True)
        ref = runs["2.0"]
        for label in ("3.0", "mixed"):
            r = runs[label]
            same = r.columns == ref.columns and r.data.shape == ref.data.shape
            d = float(np.max(np.abs(r.data - ref.data))) if same else float("inf")
            ok = d <= TOL
            bad += not ok
            print(f"{'ok  ' if ok else 'FAIL'} {name} {label} vs 2.0: {len(ref.columns) - 1} signals to "
                  f"t = {ref.data[-1, 0]:g} s, max |diff| = {d:.3g} (max |signal| {np.max(np.abs(ref.data[:, 1:])):.3g})")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
