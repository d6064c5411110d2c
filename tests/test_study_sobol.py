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


@pytest.mark.parametrize("method", ["random", "lhs", "sobol"])
def test_unit_samples_are_the_documented_generators(method):
    """random: numpy's default_rng(seed).random; lhs: scipy's LatinHypercube(d, seed); sobol:
    scipy's scrambled Sobol(d, seed), also for a sample count that is not a power of two,
    without a warning (docs/studies.md says it balances best at 2^m); no dimensions: n
    empty points."""
    from scipy.stats import qmc

    n = 10
    want = {"random": lambda: np.random.default_rng(3).random((n, 2)),
            "lhs": lambda: qmc.LatinHypercube(2, seed=3).random(n),
            "sobol": lambda: qmc.Sobol(2, scramble=True, seed=3).random(n)}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        got = unit_samples(method, n, 2, seed=3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert np.array_equal(got, want[method]())
    assert unit_samples(method, 5, 0, seed=3).shape == (5, 0)


def test_distributions_map_through_their_inverse_cdf():
    """ppf is each distribution's inverse CDF (scipy's, to 1e-12 relative), increasing in u,
    and finite at u = 0 and 1 (a Sobol point can be 0: clipped to 1e-12 from the ends)."""
    from scipy import stats

    from uvmms.study.samplers import Distribution

    u = np.array([1e-6, 0.1, 0.25, 0.5, 0.8, 0.999])
    for dist, ref in ((Distribution("uniform", 2.0, 5.0), stats.uniform(2.0, 3.0)),
                      (Distribution("normal", 1.5, 0.3), stats.norm(1.5, 0.3)),
                      (Distribution("lognormal", 0.2, 0.4), stats.lognorm(0.4, scale=np.exp(0.2)))):
        x = dist.ppf(u)
        assert np.allclose(x, ref.ppf(u), rtol=1e-12, atol=0), dist
        assert np.all(np.diff(x) > 0)
        ends = dist.ppf(np.array([0.0, 1.0]))
        assert np.all(np.isfinite(ends)) and ends[0] < x[0] and ends[1] > x[-1]


def _mc(tmp_path, name, **over):
    import yaml

    from tests.conftest import ROOT
    from uvmms.study import load_study

    doc = {"format": "uvmms-study/1", "scenario": str(ROOT / "scenarios" / "paper_6_5.yaml"), "stop_time": 0.2,
           "parameters": [{"name": "m", "path": "system.vehicle.body.mass", "scale": True,
                           "distribution": {"type": "normal", "mean": 1.0, "std": 0.05}},
                          {"name": "kd", "path": "scenario.vehicle_controller.kd[2]",
                           "distribution": {"type": "uniform", "low": 80, "high": 120}}],
           "sampling": {"method": "random", "samples": 4, "seed": 9},
           "metrics": {"depth": {"summary": "depth_hold.max_error"}}}
    doc.update(over)
    p = tmp_path / name
    p.write_text(yaml.safe_dump(doc))
    return load_study(p)


@pytest.mark.parametrize("sobol", [False, True])
def test_a_sampled_designs_points_are_its_methods_points_through_the_ppf(tmp_path, sobol):
    """Each run's values are the distributions' ppf of the study's own method and seed
    (Saltelli's design of them with sobol_indices): unit_samples or saltelli with the file's
    method, samples and seed; a scaled parameter multiplies the base file's number."""
    from uvmms.study.samplers import Distribution

    st = _mc(tmp_path, f"s{sobol}.yaml", sampling={"method": "random", "samples": 4, "seed": 9,
                                                     "sobol_indices": sobol})
    u = saltelli("random", 4, 2, 9) if sobol else unit_samples("random", 4, 2, 9)
    m = Distribution("normal", 1.0, 0.05).ppf(u[:, 0])
    kd = Distribution("uniform", 80, 120).ppf(u[:, 1])
    assert len(st.runs) == len(u)
    base_mass = 11.5  # systems/paper_uvmms.yaml
    for r, mi, ki in zip(st.runs, m, kd):
        assert r.params == {"m": float(mi), "kd": float(ki)}
        assert r.system["vehicle"]["body"]["mass"] == pytest.approx(base_mass * mi, rel=1e-15)
        assert r.scenario["vehicle_controller"]["kd"][2] == float(ki)


def test_the_run_hashes_follow_the_system_the_scenario_and_the_settings(tmp_path):
    """Runs that differ only in the system differ in system_sha256 and input_sha256; their
    scenario_sha256 is the same when only the system differs; another approach (a
    setting) changes input_sha256 only."""
    st = _mc(tmp_path, "h.yaml", parameters=[{"name": "m", "path": "system.vehicle.body.mass", "scale": True,
                                               "values": [0.9, 1.1]}], sampling=None)
    a, b = st.runs
    assert a.hashes["system_sha256"] != b.hashes["system_sha256"]
    assert a.hashes["scenario_sha256"] == b.hashes["scenario_sha256"]
    assert a.hashes["input_sha256"] != b.hashes["input_sha256"]
    other = _mc(tmp_path, "h2.yaml", parameters=[{"name": "m", "path": "system.vehicle.body.mass", "scale": True,
                                                   "values": [0.9, 1.1]}], sampling=None, approach="coarse")
    c = other.runs[0]
    assert c.hashes["system_sha256"] == a.hashes["system_sha256"] and c.hashes["scenario_sha256"] == a.hashes[
        "scenario_sha256"]
    assert c.hashes["input_sha256"] != a.hashes["input_sha256"]
