"""The BlueROV2 scenarios on this tree against another git revision (default: main), as
scripts/paper_regression.py does for the paper's: each tree in its own process, the
monolithic run over the first 10 s and the FMUs over the first 2 s, every record column
the two share compared (a scenario without the new keys must give 0 difference).

    .venv/bin/python scripts/bluerov2_regression.py [REV]
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
NAMES = ("bluerov2_station_keeping", "bluerov2_steps", "bluerov2_t200_steps", "bluerov2_urdf_arm")
_RUN = r'''
import sys, dataclasses, numpy as np
tree, out = sys.argv[1], sys.argv[2]
sys.path.insert(0, tree)
from uvmms_control import load_scenario, run_monolithic
from uvmms_cosim.scenario_run import monolithic_record, run_scenario_cosim
for name in %r:
    sc = load_scenario(f"{tree}/scenarios/{name}.yaml")
    sc = dataclasses.replace(sc, stop_time=min(sc.stop_time, 10.0))
    cols, _, data = monolithic_record(sc, run_monolithic(sc))
    np.savez(f"{out}/{name}_mono.npz", cols=np.array(cols), data=data)
    r = run_scenario_cosim(sc, stop_time=min(sc.stop_time, 2.0))
    np.savez(f"{out}/{name}_cosim.npz", cols=np.array(r.columns), data=r.data)
''' % (NAMES,)


def _run(tree: Path, out: Path, cache: Path) -> None:
    env = {**os.environ, "PYTHONPATH": str(tree), "UVMMS_CACHE_DIR": str(cache)}
    subprocess.run([sys.executable, "-c", _RUN, str(tree), str(out)], check=True, env=env, cwd=out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("rev", nargs="?", default="main")
    a = ap.parse_args(argv)
    worst = 0.0
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        other, out_a, out_b = tmp / "tree", tmp / "a", tmp / "b"
        for d in (other, out_a, out_b):
            d.mkdir()
        subprocess.run(f"git -C {ROOT} archive {a.rev} | tar -x -C {other}", shell=True, check=True)
        _run(ROOT, out_a, tmp / "cache_a")
        _run(other, out_b, tmp / "cache_b")
        for name in NAMES:
            for kind in ("mono", "cosim"):
                x, y = np.load(out_a / f"{name}_{kind}.npz"), np.load(out_b / f"{name}_{kind}.npz")
                ca, cb = list(x["cols"]), list(y["cols"])
                common = [c for c in ca if c in cb]
                da = x["data"][:, [ca.index(c) for c in common]]
                db = y["data"][:, [cb.index(c) for c in common]]
                d = float(np.max(np.abs(da - db))) if da.shape == db.shape else float("inf")
                worst = max(worst, d)
                print(f"{name}_{kind:6s} {len(common)} common columns, max |diff| {d:g}; only this tree: "
                      f"{[c for c in ca if c not in cb]}")
    return 0 if worst == 0.0 else 1


if __name__ == "__main__":
    sys.exit(main())
