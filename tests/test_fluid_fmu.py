"""The fluid FMU alone in our master with the real fmpy: the same field, the same seed, the same
sea as the library (what the monolithic reference evaluates)."""
from pathlib import Path

import numpy as np
import pytest

from uvmms_environment.flow import FlowSampler
from uvmms_environment.flow_spec import make_flow

ROOT = Path(__file__).resolve().parents[1]
FLOW = {"water_depth": 30.0, "parts": [
    {"type": "power_law", "velocity": [0.25, 0.05]},
    {"type": "uniform", "current": {"type": "gauss_markov", "mean": [0, 0.05, 0], "std": 0.02, "mu": 0.1, "seed": 4}},
    {"type": "irregular_sea", "spectrum": "jonswap", "significant_height": 0.8, "peak_period": 7.0,
     "spreading": 4, "components": 60, "seed": 2026}]}
POINTS = np.array([[0.0, 0.0, 5.0], [0.6, 0.2, 5.4]])


@pytest.mark.integration
def test_fluid_fmu_equals_library_same_seed_same_sea():
    from fmus.build import UnitSpec, cached_fmu
    from orchestrator.run import run_system
    from orchestrator.system import Component, SystemStructure

    spec = make_flow(FLOW).to_dict()
    unit = UnitSpec("fluid", "fluid", {"flow": spec, "gravity": 9.81, "step_size": 0.05, "bodies": ["vehicle", "tip"]})
    fmu = cached_fmu(unit)
    h, n = 0.05, 40
    sig = [f"fluid.eta_{i}" for i in (1, 2)] + [f"fluid.{v}_{i}_{c}" for v in ("v_f", "a_f") for i in (1, 2)
                                                for c in (1, 2, 3)]
    start = {f"p_{i + 1}_{c + 1}": float(POINTS[i, c]) for i in range(2) for c in range(3)}
    runs = {}
    for seed in (2026, 7):
        system = SystemStructure("fluid", [Component("fluid", str(fmu), {"step_size": h, "seed_3": seed, **start})], [])
        co = run_system(system, step_size=h, stop_time=n * h, signals=sig, algorithm="jacobi")
        FLOW["parts"][2]["seed"] = seed
        s = FlowSampler(make_flow(FLOW), 0.0, h)
        ref = [s.inputs(POINTS, k) for k in range(n + 1)]
        for i in (1, 2):
            assert np.array_equal(co.column(f"fluid.eta_{i}"), np.array([r[2][i - 1] for r in ref]))
            for c in (1, 2, 3):
                assert np.array_equal(co.column(f"fluid.v_f_{i}_{c}"), np.array([r[0][i - 1, c - 1] for r in ref]))
                assert np.array_equal(co.column(f"fluid.a_f_{i}_{c}"), np.array([r[1][i - 1, c - 1] for r in ref]))
        runs[seed] = co.column("fluid.eta_1")
    FLOW["parts"][2]["seed"] = 2026
    assert np.max(np.abs(runs[2026] - runs[7])) > 1e-2  # the seed parameter changes the sea
