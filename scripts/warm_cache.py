"""Compile the numba kernels once and keep them in numba's on-disk cache (``make setup``).

First the install's precompile over this tree (uvmms/precompile.py: the quick start's
commands and every scenario of scenarios/ for a few steps, coarse and through the FMUs,
6.5 refined too, in two processes at once, the FMUs built into the user cache), then
each paper scenario for a few steps in this process, through the FMUs and monolithically (``run_monolithic``, which the tests use),
which compiles what the first part did not reach; every kernel lands in the
``__pycache__`` next to its source, which the test processes and (through
fmus/code_seed.py) the FMUs' code copy load. So no two test workers compile the same
kernel at once. Prints the time it took.

    python scripts/warm_cache.py
"""
from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from uvmms_cosim.scenario_run import run_scenario_cosim  # noqa: E402
from uvmms_control import load_scenario, run_monolithic  # noqa: E402

SCENARIOS = ("paper_6_4", "paper_6_5", "paper_6_6")


def main() -> int:
    t0 = time.perf_counter()
    from uvmms.precompile import precompile

    others = tuple(sorted(p.stem for p in (ROOT / "scenarios").glob("*.yaml") if p.stem != "paper_6_5"))
    precompile(ROOT, ROOT, build=False, more=others, refined=True)  # every scenario: no test worker compiles them
    for name in SCENARIOS:
        sc = load_scenario(ROOT / "scenarios" / f"{name}.yaml")
        short = dataclasses.replace(sc, stop_time=sc.start_time + 5 * sc.step_size)
        run_monolithic(short)
        run_scenario_cosim(short)
    print(f"numba cache warm: the paper scenarios' kernels compiled or loaded in {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
