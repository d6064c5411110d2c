"""Real-time pacing on scenario 6.5 for 20 s (the check of issue 25, too long for the
test suite): ``uvmms run scenarios/paper_6_5.yaml --stop 20 --realtime [FACTOR]``, then
the paced span's wall time against the simulated span (20 s less the unpaced warm-up
step) over the factor, within 2 %, and the lateness and overruns the run recorded.

    python bench/bench_realtime.py [--factor 1] [--stop 20] [--tolerance 0.02]

Exit code 1 when the paced wall time is off by more than the tolerance.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--factor", type=float, default=1.0)
    ap.add_argument("--stop", type=float, default=20.0)
    ap.add_argument("--tolerance", type=float, default=0.02)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="uvmms-bench-rt-") as out:
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "uvmms", "run", str(ROOT / "scenarios" / "paper_6_5.yaml"),
                        "--stop", str(a.stop), "--realtime", str(a.factor), "--out", out, "--no-plots", "--quiet"],
                       check=True)
        wall = time.perf_counter() - t0
        meta = json.loads(next(Path(out).iterdir()).joinpath("metadata.json").read_text())
    rt, timing = meta["realtime"], meta["timing"]
    want = rt["paced_sim_s"] / a.factor
    err = rt["paced_wall_s"] / want - 1
    print(f"6.5, {a.stop:g} s at real time x{a.factor:g}: paced span {rt['paced_sim_s']:.6g} s simulated in "
          f"{rt['paced_wall_s']:.4f} s of wall time ({err * 100:+.3f} %, tolerance +-{a.tolerance * 100:g} %)")
    print(f"  step loop {timing['step_loop_s']:.4f} s + first step {timing['first_step_s']:.4f} s "
          f"(start-up {timing['startup_s']:.3f} s; the whole command {wall:.2f} s)")
    print(f"  lateness per step: p50 {rt['lateness_p50_s'] * 1e3:.3f} ms, p99 {rt['lateness_p99_s'] * 1e3:.3f} ms, "
          f"max {rt['lateness_max_s'] * 1e3:.3f} ms; overruns {rt['overruns']} of {rt['steps']} steps; "
          f"kept pace: {rt['kept_pace']}")
    return 0 if abs(err) <= a.tolerance else 1


if __name__ == "__main__":
    sys.exit(main())
