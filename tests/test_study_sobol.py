"""Sobol indices and the runs' payload of a study beyond the SALib comparison of
test_study_file.py: the bootstrap confidence intervals from their definition, the level's
quantile, the defaults, the degenerate metrics, invariance to the metric's units; the
Saltelli design built from each method's own points; what a worker receives."""
import json
import warnings

import numpy as np
import pytest
from scipy.stats import norm

from uvmms.study.samplers import saltelli, unit_samples
from uvmms.study.sobol import sobol_indices

D, N = 3, 64


def _ishigami(n=N, seed=1):
    x = -np.pi + 2 * np.pi * saltelli("sobol", n, D, seed=seed)
    return np.sin(x[:, 0]) + 7 * np.sin(x[:, 1]) ** 2 + 0.1 * x[:, 2] ** 4 * np.sin(x[:, 0])


def test_confidence_intervals_are_the_bootstrap_over_base_points():
    """S1_conf and ST_conf are z_(1+level)/2 times the standard deviation (ddof 1) of the
    indices over n_boot resamples of the base points drawn by default_rng(seed).integers,
    the estimators of the module docstring (Saltelli 2010, Jansen 1999) on the metric
    standardised over all runs; written out here independently, to 1e-12."""
    y = _ishigami()
    got = sobol_indices(y, D, n_boot=50, seed=4, level=0.9)
    rows = y.reshape(-1, D + 2)
    rows = (rows - rows.mean()) / rows.std()

    def est(r):
        fA, fAB, fB = r[:, 0], r[:, 1:D + 1], r[:, D + 1]
        V = np.var(np.r_[fA, fB])
        return (np.mean(fB[:, None] * (fAB - fA[:, None]), axis=0) / V,
                np.mean((fA[:, None] - fAB) ** 2, axis=0) / (2 * V))

    rng = np.random.default_rng(4)
    boot = [est(rows[rng.integers(N, size=N)]) for _ in range(50)]
    z = norm.ppf(0.95)
    s1, st = est(rows)
    for key, want in (("S1", s1), ("ST", st), ("S1_conf", z * np.std([b[0] for b in boot], axis=0, ddof=1)),
                      ("ST_conf", z * np.std([b[1] for b in boot], axis=0, ddof=1))):
        assert got[key].shape == (D,) and np.max(np.abs(got[key] - want)) <= 1e-12, key
    assert got["n"] == N
    assert np.all(got["S1_conf"] != got["ST_conf"])


def test_the_level_sets_the_quantile_and_the_defaults_are_reproducible():
    """The same bootstrap at two levels: the intervals scale by the ratio of the normal
    quantiles (2.576 / 1.960 for 99 % against 95 %); the defaults are n_boot = 200,
    seed 0, level 0.95 and give the same numbers on every call."""
    y = _ishigami()
    a = sobol_indices(y, D)
    assert all(np.array_equal(a[k], sobol_indices(y, D)[k]) for k in ("S1", "ST", "S1_conf", "ST_conf"))
    b = sobol_indices(y, D, n_boot=200, seed=0, level=0.95)
    assert all(np.array_equal(a[k], b[k]) for k in ("S1_conf", "ST_conf"))
    c = sobol_indices(y, D, level=0.99)
    ratio = norm.ppf(0.995) / norm.ppf(0.975)
    for k in ("S1_conf", "ST_conf"):
        assert np.allclose(c[k], ratio * a[k], rtol=1e-12, atol=0)
    assert not np.array_equal(sobol_indices(y, D, seed=1)["S1_conf"], a["S1_conf"])


def test_indices_do_not_depend_on_the_metrics_units():
    """The indices are ratios of variances: a metric in mm instead of m, or offset by a
    constant, gives the same indices (to 1e-12), also when its whole range is below 1."""
    y = _ishigami()
    a = sobol_indices(y, D)
    for yy in (1e-3 * y, 1e3 * y + 5.0, 1e-6 * (y - 40.0)):
        b = sobol_indices(yy, D)
        for k in ("S1", "ST", "S1_conf", "ST_conf"):
            assert np.max(np.abs(b[k] - a[k])) <= 1e-12, k


def test_degenerate_metrics_give_nan_without_warnings():
    """Fewer than two usable base points (NaN rows are failed runs, left out) or a metric
    that does not vary: every index NaN, n the usable base points, and no numpy warning
    (no division by a zero variance); two usable base points are enough."""
    y = _ishigami(n=4)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for yy, n in ((np.full(4 * (D + 2), 3.0), 4), (np.r_[y[:D + 2], np.full(3 * (D + 2), np.nan)], 1),
                      (np.full(4 * (D + 2), np.nan), 0)):
            r = sobol_indices(yy, D)
            assert set(r) == {"S1", "ST", "S1_conf", "ST_conf", "n"} and r["n"] == n
            for k in ("S1", "ST", "S1_conf", "ST_conf"):
                assert r[k].shape == (D,) and np.all(np.isnan(r[k])), k
        two = sobol_indices(np.r_[y[:2 * (D + 2)], np.full(2 * (D + 2), np.nan)], D, n_boot=20)
    assert two["n"] == 2 and np.all(np.isfinite(two["S1"])) and np.all(np.isfinite(two["ST"]))


@pytest.mark.parametrize("method", ["random", "lhs", "sobol"])
def test_saltelli_design_is_built_from_the_methods_own_points(method):
    """A = the first d columns and B = the last d of unit_samples(method, n, 2d, seed), in
    SALib's row order (A, AB_1 .. AB_d, B per base point), the same for the same seed."""
    n = 8
    base = unit_samples(method, n, 2 * D, seed=5)
    s = saltelli(method, n, D, seed=5).reshape(n, D + 2, D)
    assert np.array_equal(s[:, 0], base[:, :D]) and np.array_equal(s[:, -1], base[:, D:])
    for i in range(D):
        want = base[:, :D].copy()
        want[:, i] = base[:, D + i]
        assert np.array_equal(s[:, 1 + i], want)
    assert np.array_equal(saltelli(method, n, D, seed=5), saltelli(method, n, D, seed=5))


def test_the_payload_holds_what_a_worker_needs(tmp_path):
    """Study.payload: plain JSON with the run's index, resolved inputs, hashes, the scenario
    path and system file name, the settings, the metrics, the timeout, and the folder to
    keep the run in (None when not kept)."""
    import yaml

    from tests.conftest import ROOT
    from uvmms.study import load_study

    p = tmp_path / "s.yaml"
    p.write_text(yaml.safe_dump({
        "format": "uvmms-study/1", "scenario": str(ROOT / "scenarios" / "paper_6_5.yaml"), "stop_time": 0.2,
        "timeout": 30,
        "parameters": [{"name": "z0", "path": "scenario.initial_state.vehicle.position[2]", "values": [0.0, 0.1]}],
        "metrics": {"depth": {"summary": "depth_hold.max_error"}}}))
    st = load_study(p)
    run = st.runs[1]
    pl = st.payload(run)
    json.dumps(pl)
    assert pl["index"] == 1 and pl["hashes"] == run.hashes and pl["system"] == run.system
    assert pl["scenario"] == run.scenario and pl["scenario"]["initial_state"]["vehicle"]["position"][2] == 0.1
    assert pl["scenario_path"] == str(st.scenario_path) and pl["system_name"] == st.system_name
    assert pl["timeout"] == 30 and [m["name"] for m in pl["metrics"]] == ["depth"]
    assert {"approach", "algorithm", "corrections"} <= set(pl) and pl["keep_dir"] is None
    assert st.payload(run, tmp_path / "keep")["keep_dir"] == str(tmp_path / "keep")
