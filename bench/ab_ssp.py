"""The exported 6.5 package run by our Jacobi in a new process (``uvmms run-ssp``'s path),
for two or more trees side by side, alternating (issue 21's "no loss of speed").

    python bench/ab_ssp.py --tree a0cd479=/work/base:/tmp/uvmms-cache-base \\
                           --tree speed28=/work/wt/speed28:/tmp/uvmms-cache-speed28 [--stop 20] [--rounds 3]

Each tree (NAME=PATH:CACHE) exports its own package with its own code into its own
cache, then: one untimed warm-up run per tree (unpacking, numba's cache), then ``rounds``
rounds of one run per tree in turn. Printed per run: the run's own wall time (loading
included), the process's CPU time (hardly moved by other load) and wall time, the load.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

EXPORT = r"""
import dataclasses, sys
from pathlib import Path
from uvmms_cosim.scenario_run import export_scenario_ssp
from uvmms_control import load_scenario
sc = load_scenario(Path(sys.argv[1]) / "scenarios" / "paper_6_5.yaml")
sc = dataclasses.replace(sc, stop_time=min(sc.stop_time, float(sys.argv[3])))
export_scenario_ssp(sc, Path(sys.argv[2]))
"""
CHILD = r"""
import json, sys, time
from orchestrator.run import run_ssp
res = run_ssp(sys.argv[1], algorithm="jacobi", stop_time=float(sys.argv[2]))
print(json.dumps({"wall": res.info["wall_time_s"], "cpu": time.process_time()}))
"""


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tree", action="append", required=True, help="NAME=PATH:CACHE (repeatable)")
    ap.add_argument("--stop", type=float, default=20.0)
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args(argv)
    trees = {}
    for t in a.tree:
        name, _, rest = t.partition("=")
        path, _, cache = rest.partition(":")
        if not (name and path and cache):
            ap.error(f"--tree {t!r}: expected NAME=PATH:CACHE")
        trees[name] = (path, cache)
    tmp = tempfile.mkdtemp(prefix="uvmms-ab-")
    pkg = {}

    def env(tree, cache):
        return dict(os.environ, PYTHONPATH=tree, UVMMS_CACHE_DIR=cache)

    for i, (name, (tree, cache)) in enumerate(trees.items()):
        pkg[name] = os.path.join(tmp, f"tree{i}.ssp")
        subprocess.run([sys.executable, "-c", EXPORT, tree, pkg[name], str(a.stop)], env=env(tree, cache), cwd=tree,
                       check=True, capture_output=True)

    def run(name):
        tree, cache = trees[name]
        t0 = time.perf_counter()
        out = subprocess.run([sys.executable, "-c", CHILD, pkg[name], str(a.stop)], env=env(tree, cache), cwd=tree,
                             capture_output=True, text=True)
        if out.returncode != 0:
            raise RuntimeError(f"{name}: {out.stderr[-1500:]}")
        r = json.loads(out.stdout.strip().splitlines()[-1])
        r["total"], r["load"] = time.perf_counter() - t0, os.getloadavg()[0]
        return r

    for name in trees:
        run(name)  # warm-up
    res = {n: [] for n in trees}
    for k in range(a.rounds):
        for name in trees:
            r = run(name)
            res[name].append(r)
            print(f"round {k + 1} {name}: run's wall {r['wall']:.2f} s, process CPU {r['cpu']:.2f} s, "
                  f"process wall {r['total']:.2f} s (load {r['load']:.1f})", flush=True)
    for name, rs in res.items():
        print(f"{name}: best run's wall {min(r['wall'] for r in rs):.2f} s, "
              f"best process CPU {min(r['cpu'] for r in rs):.2f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
