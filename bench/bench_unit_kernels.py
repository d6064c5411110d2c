"""Per-call cost of the units' kernels (the arm and vehicle units of the paper system),
the FMU adapters' lazy evaluation left out: one RK4 step (2 substeps) and one evaluation
of the plant outputs, each after an input change (so no memo serves it).

    python bench/bench_unit_kernels.py [--repeat 7] [--n 3000]

Prints the minimum over the repeats of the CPU time (thread_time: robust on a loaded machine), in microseconds per call. To compare two trees side
by side in one run, run it under each tree's PYTHONPATH alternately (the issue-21 report
did so against a0cd479)."""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--n", type=int, default=3000)
    a = ap.parse_args(argv)
    import uvmms_physics as up
    from uvmms_physics.units import ArmUnit, VehicleUnit

    spec = up.load_system_file(ROOT / "systems" / "paper_uvmms.yaml")
    arm = ArmUnit(spec, 0, np.array([0.1, -0.2, 0.3, 0.0, 0.1, 0.0]), n_substeps=2)
    veh = VehicleUnit(spec, n_substeps=2)
    iu, ju = (np.triu_indices(6)[0].astype(np.int64), np.triu_indices(6)[1].astype(np.int64))
    out = np.zeros(3 * 3 + 33)
    vout = np.zeros(28 + 19 * 4)
    pos = np.array([0, 3, 7, 13, 16, 22] + [28 + 19 * k + o for k in range(4) for o in (0, 6, 12, 16)], dtype=np.int64)
    if hasattr(arm, "bind_outputs"):  # as the FMU adapters do: checked once (a tree before issue 21 has none)
        arm.bind_outputs(out, iu, ju)
        veh.bind_outputs(vout, pos)
    cases = {
        "arm RK4 step": lambda k: (arm.tau.__setitem__(0, 1e-3 * (k % 7)), arm.step(1e-3)),
        "arm evaluation": lambda k: (arm.tau.__setitem__(0, 1e-3 * (k % 7)), arm.evaluate_bound() if hasattr(arm, "evaluate_bound") else arm.evaluate_outputs(out, iu, ju)),
        "vehicle RK4 step": lambda k: (veh.w_thr.__setitem__(0, 1e-3 * (k % 7)), veh.step(1e-3)),
        "vehicle evaluation": lambda k: (veh.w_thr.__setitem__(0, 1e-3 * (k % 7)), veh.evaluate_bound() if hasattr(veh, "evaluate_bound") else veh.evaluate_outputs(vout, pos)),
    }
    for f in cases.values():  # compile / load
        f(0), f(1)
    for name, f in cases.items():
        best = np.inf
        for _ in range(a.repeat):
            t0 = time.thread_time()
            for k in range(a.n):
                f(k)
            best = min(best, (time.thread_time() - t0) / a.n)
        print(f"{name:20s} {best * 1e6:7.2f} us")


if __name__ == "__main__":
    sys.exit(main())
