"""The master's per-step cost as a count: Python function calls per step of the step loop
(cProfile counts calls exactly, whatever else runs on the machine), in all and in
orchestrator/, on 6.5's floor system (every FMU replaced by its trivial twin: what is
left is the master, the FMI calls and the recorder).

    python bench/master_calls.py [TREE]

TREE: another checkout (e.g. ``git archive`` of a base commit) to count on, first on
sys.path; default this tree. Run it on two trees to compare the master's hot loop
without the noise of a timed run.
"""
from __future__ import annotations

import cProfile
import pstats
import sys
from pathlib import Path

TREE = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parents[1]).resolve()
sys.path.insert(0, str(TREE))
sys.path.insert(0, str(TREE / "bench"))

from bench_speed import floor_system  # noqa: E402
from orchestrator.master import Execution, SignalRecorder  # noqa: E402
from uvmms_control import load_scenario  # noqa: E402

STEPS = 200


def main() -> int:
    sc = load_scenario(TREE / "scenarios" / "paper_6_5.yaml")
    ss = floor_system(sc)
    t_warm = sc.start_time + 100 * ss.step_size
    with Execution(ss.system, step_size=ss.step_size, start_time=sc.start_time,
                   observers=[SignalRecorder(ss.signals, sc.record.interval)]) as ex:
        ex.initialize(t_warm + STEPS * ss.step_size)
        ex.run_until(t_warm)
        prof = cProfile.Profile()
        prof.enable()
        ex.run_until(t_warm + STEPS * ss.step_size)
        prof.disable()
    st = pstats.Stats(prof)
    total = sum(v[1] for v in st.stats.values())
    orch = sum(v[1] for k, v in st.stats.items() if "/orchestrator/" in k[0])
    print(f"{TREE}: {total / STEPS:.1f} function calls per step ({orch / STEPS:.1f} in orchestrator/), "
          f"6.5 floor system, predictor-corrector")
    return 0


if __name__ == "__main__":
    sys.exit(main())
