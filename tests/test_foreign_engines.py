"""libcosim and Ecos run our packages as our Jacobi does: intermediate and refined, with
and without a payload, sampled alike, equal to 1e-12 (measured exactly 0).

All three run one fixed-step Jacobi exchange (every unit stepped from t with the inputs
of t); they differ in where a run is *sampled*:

* libcosim (its last-value observer) and our recorder read after the step, before the
  exchange at the new time: the inputs are those the step used, outputs with direct
  feedthrough are evaluated with them;
* Ecos (ecos::simulation::step: the algorithm's step, then every connection transferred,
  then every unit's inputs set and outputs read again) samples after the exchange.

So our Jacobi is sampled once as libcosim samples (our recorder) and once as Ecos
samples (an observer that does the exchange at the new time first: the next step sets
the same values again, so the run itself is unchanged). Every unit must then give the
same numbers in the three engines, bit for bit: the same FMUs, the same parameters, the
same time points (the units put libcosim's nanosecond time on their grid), so 1e-12 is
the issue's bound and exactly 0 what is measured. Before the FMI-contract fix of the arm
adapters (an arm's M_a read alone was stale), libcosim differed from our Jacobi on the
refined packages (by up to 14.5 N on 6.5 refined over the whole run).

The runs are 0.3 s: scenario 6.5's arms and vehicle controller at work, and the payload
picked up at 0.2 s (payload_pickup, 2 ms steps)."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from orchestrator.master import Execution
from orchestrator.recording import SignalRecorder, read_csv
from orchestrator.ssp import read_ssp
from tests.conftest import ROOT
from uvmms_control import load_scenario
from uvmms_cosim.scenario_run import export_scenario_ssp

pytestmark = [pytest.mark.integration, pytest.mark.slow]
T = 0.3
CASES = [("paper_6_5", "intermediate"), ("paper_6_5", "refined"), ("payload_pickup", "intermediate"),
         ("payload_pickup", "refined")]
IDS = [f"{s}-{a}" for s, a in CASES]


class SampledAfterTheExchange:
    """Observer (before the recorder): the exchange at the new time point, as Ecos does it
    after every step, so that the recorder samples what Ecos samples."""

    def start(self, ex):
        pass

    def observe(self, ex):
        ex.plan.set_inputs()  # every connected input from the outputs just read


def ours(package, sampling: str):
    """(times, columns, rows) of our Jacobi on the package to T, every step recorded."""
    system, exp = read_ssp(package)
    H, t_end, signals, _ = exp.settings(package, system, stop_time=T)
    rec = SignalRecorder(signals, H)
    first = [SampledAfterTheExchange()] if sampling == "ecos" else []
    with Execution(system, step_size=H, start_time=exp.start_time, algorithm="jacobi", observers=first + [rec]) as ex:
        ex.initialize(t_end)
        ex.run_until(t_end)
    rec.close()
    data = rec.recorder.array()
    return data[:, 0], rec.recorder.columns[1:], data[:, 1:], H


@pytest.fixture(scope="module", params=CASES, ids=IDS)
def package(request, tmp_path_factory):
    scen, approach = request.param
    sc = load_scenario(ROOT / "scenarios" / f"{scen}.yaml")
    return export_scenario_ssp(sc, tmp_path_factory.mktemp("pkg") / f"{scen}_{approach}.ssp", approach=approach,
                               algorithm="jacobi")


def _max_diff(t, cols, data, t_other, cols_other, other):
    """Largest |ours - other| over the columns both have, at the time points both have."""
    idx = np.searchsorted(t, t_other - 1e-9)
    keep = idx < len(t)
    keep[keep] = np.abs(t[idx[keep]] - t_other[keep]) <= 1e-9
    assert keep.sum() >= round(T / 0.01) - 1, "too few common time points"
    worst, where, n = 0.0, None, 0
    for j, c in enumerate(cols_other):
        if c in cols:
            n += 1
            d = float(np.max(np.abs(data[idx[keep], cols.index(c)] - other[keep, j])))
            if d > worst or where is None:
                worst, where = d, c
    assert n >= 20, "too few common columns"
    return worst, where


def test_libcosim_equals_our_jacobi(package, tmp_path):
    out = tmp_path / "lc"
    res = subprocess.run([sys.executable, "-m", "uvmms", "run-ssp", str(package), "--engine", "libcosim", "--stop",
                          str(T), "--out", str(out), "--quiet"], capture_output=True, text=True, cwd=ROOT, timeout=900)
    assert res.returncode == 0, res.stdout + res.stderr
    (run_dir,) = list(out.iterdir())
    cols, _, lc = read_csv(run_dir / "signals.csv")
    t, oc, od, _ = ours(package, "libcosim")
    d, where = _max_diff(t, oc, od, lc[:, 0], cols[1:], lc[:, 1:])
    print(f"{package.name}: libcosim vs our Jacobi: max |diff| = {d:.3g} ({where})")
    assert d <= 1e-12
    assert d == 0.0  # measured


def _ecos_env():
    lib = os.path.join(sys.prefix, "lib")  # pip's tbb puts libtbb.so.12 there
    return dict(os.environ, LD_LIBRARY_PATH=os.pathsep.join(filter(None, [lib, os.environ.get("LD_LIBRARY_PATH")])))


def test_ecos_equals_our_jacobi(package, tmp_path):
    env = _ecos_env()
    probe = subprocess.run([sys.executable, "-c", "import ecospy"], capture_output=True, text=True, env=env)
    if probe.returncode:
        pytest.skip(f"ecospy is not installed or cannot load (pip install ecospy==0.7.2 tbb): {probe.stderr[-200:]}")
    t, oc, od, H = ours(package, "ecos")
    reals = oc  # (all recorded signals are Reals)
    out = tmp_path / "ecos.npy"
    res = subprocess.run([sys.executable, str(ROOT / "tests" / "ecos_run.py"), str(package), repr(H),
                          str(int(round(T / H))), json.dumps(reals), str(out)], capture_output=True, text=True,
                         env=env, cwd=ROOT, timeout=900)
    assert res.returncode == 0, res.stdout + res.stderr
    ec = np.load(out)
    assert len(ec) == int(round(T / H)) and ec[-1, 0] == pytest.approx(T)  # every step, to T (not one short)
    d, where = _max_diff(t, oc, od, ec[:, 0], reals, ec[:, 1:])
    print(f"{package.name}: Ecos vs our Jacobi sampled as Ecos samples: max |diff| = {d:.3g} ({where})")
    assert d <= 1e-12
    assert d == 0.0  # measured
