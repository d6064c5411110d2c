"""The paper's scenarios on this tree against another git revision (default: main).

    .venv/bin/python scripts/paper_regression.py [REV] [--cosim]

Exports REV with ``git archive`` into a temporary folder, runs scenarios 6.4, 6.5 and
6.6 monolithically in both trees (each in its own process, the tree first on sys.path)
and prints the largest difference of the state, the joint torques and every record
column the two share, plus the columns only this tree records. ``--cosim`` adds 6.5
(first 12 s) and 6.6 (first 3 s) through the FMUs; ``--extra NAME ...`` more scenario
files (monolithic, and their first 5 s through the FMUs with ``--cosim``). New options that a scenario file
does not ask for must leave these at round-off (the issue's bound: 1e-10).
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COSIM = (("paper_6_5", 12.0), ("paper_6_6", 3.0))

_RUN = r'''
import sys, numpy as np
tree, out, cosim = sys.argv[1], sys.argv[2], sys.argv[3] == "1"
extra = [n for n in sys.argv[4].split(",") if n]
sys.path.insert(0, tree)
from uvmms_control import load_scenario, run_monolithic
import os
if os.path.isdir(f"{tree}/uvmms_cosim"):
    from uvmms_cosim.scenario_run import monolithic_record, run_scenario_cosim
else:  # a revision before the move to uvmms_cosim/ (not the installed tree's)
    from uvmms_cosim.scenario_run import monolithic_record, run_scenario_cosim
for name in ("paper_6_4", "paper_6_5", "paper_6_6", *extra):
    sc = load_scenario(f"{tree}/scenarios/{name}.yaml")
    res = run_monolithic(sc)
    cols, _, data = monolithic_record(sc, res)
    np.savez(f"{out}/{name}_mono.npz", cols=np.array(cols), data=data, x=res.x, tau=res.tau)
for name, stop in ((*%r, *((n, EXTRA_COSIM_S) for n in extra)) if cosim else ()):
    r = run_scenario_cosim(load_scenario(f"{tree}/scenarios/{name}.yaml"), stop_time=stop)
    np.savez(f"{out}/{name}_cosim.npz", cols=np.array(r.columns), data=r.data)
'''.replace("EXTRA_COSIM_S", "5.0") % (COSIM,)


def _run(tree: Path, out: Path, cosim: bool, extra=()) -> None:
    out.mkdir(parents=True, exist_ok=True)
    subprocess.run([sys.executable, "-c", _RUN, str(tree), str(out), "1" if cosim else "0", ",".join(extra)],
                   check=True, cwd=out)


def _compare(a: Path, b: Path, name: str) -> str:
    import numpy as np

    A, B = np.load(a), np.load(b)
    ca, cb = list(A["cols"]), list(B["cols"])
    common = [c for c in cb if c in ca]
    d = max(float(np.max(np.abs(A["data"][:, ca.index(c)] - B["data"][:, cb.index(c)]))) for c in common)
    line = f"{name:<18} record: {len(common)} common columns, max |diff| {d:.3g}"
    if "x" in A.files:
        line += (f"; state {float(np.max(np.abs(A['x'] - B['x']))):.3g}, "
                 f"tau {float(np.max(np.abs(A['tau'] - B['tau']))):.3g}")
    new = [c for c in ca if c not in cb]
    return line + (f"; new here: {', '.join(new)}" if new else "")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rev", nargs="?", default="main")
    ap.add_argument("--cosim", action="store_true", help="also 6.5 and 6.6 through the FMUs (first 12 s, 3 s)")
    ap.add_argument("--extra", nargs="*", default=[], metavar="SCENARIO",
                    help="more scenarios of scenarios/ (e.g. bluerov2_steps), monolithic and, with --cosim, "
                         "the first 5 s through the FMUs")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="uvmms-regression-") as tmp:
        tmp = Path(tmp)
        base = tmp / "tree"
        base.mkdir()
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", args.rev], check=True, capture_output=True)
        subprocess.run(["tar", "-x", "-C", str(base)], input=archive.stdout, check=True)
        _run(base, tmp / "base", args.cosim, args.extra)
        _run(ROOT, tmp / "here", args.cosim, args.extra)
        for f in sorted((tmp / "here").glob("*.npz")):
            print(_compare(f, tmp / "base" / f.name, f.stem))
    return 0


if __name__ == "__main__":
    sys.exit(main())
