"""Cost of the sensors and the estimator (uvmms_sensors; docs/sensors.md).

    python bench/bench_sensors.py                 # 10 s of station keeping, 1-hour records
    python bench/bench_sensors.py --seconds 30

Prints (1) the monolithic BlueROV2 station keeping on the exact state and on the
estimate (scenarios/bluerov2_station_keeping[_estimated].yaml), wall time each and the
sensors' and filter's cost per control step (the difference over the steps); (2) the
time to generate a 1-hour stationary record of each default sensor at once (vectorised,
as the statistics tests do). Each timing is the best of ``--repeat`` runs after a warm-up.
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

from uvmms_control.monolithic import run_monolithic  # noqa: E402
from uvmms_control.scenario_reader import load_scenario  # noqa: E402


def _best(fn, repeat: int) -> float:
    out = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t)
    return min(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args(argv)
    true = dataclasses.replace(load_scenario(ROOT / "scenarios" / "bluerov2_station_keeping.yaml"), stop_time=a.seconds)
    est = dataclasses.replace(load_scenario(ROOT / "scenarios" / "bluerov2_station_keeping_estimated.yaml"),
                              stop_time=a.seconds)
    run_monolithic(dataclasses.replace(true, stop_time=0.1))  # warm-up (numba's cache)
    t_true = _best(lambda: run_monolithic(true), a.repeat)
    t_est = _best(lambda: run_monolithic(est), a.repeat)
    n = int(round(a.seconds / true.step_size))
    print(f"station keeping {a.seconds:g} s ({n} control steps), monolithic: exact state {t_true:.3f} s, "
          f"on the estimate {t_est:.3f} s; sensors + filter {1e6 * (t_est - t_true) / n:.0f} us per step")
    for s in est.navigation.sensors:
        N = int(3600 * s.timing.rate)
        x = np.zeros((N, len(s.model.outputs) if s.model.kind == "imu" else 0))
        if s.model.kind != "imu":
            from uvmms_sensors.models import Motion
            m = Motion(p=np.zeros((1, 3)), R=np.eye(3)[None], nu=np.zeros((1, 6)), nu_dot=np.zeros((1, 6)))
            x = np.repeat(s.model.truth(m), N, axis=0)
        dt = _best(lambda: s.build().measure(x), a.repeat)
        print(f"1-hour record of {s.name} ({s.model.kind}, {N} samples at {s.timing.rate:g} Hz): {1e3 * dt:.1f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
