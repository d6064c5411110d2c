"""A study's random inputs across its runs (docs/studies.md, ``seed_paths``): a Monte Carlo
over current realisations is only one if every run gets its own realisation, the same one
each time the study is read, and realisations that are independent of each other. A
study that gave every run the same seed would still run, and report a spread of zero.

The seed of run i is ``SeedSequence([sampling.seed, i]).generate_state(1)[0] mod (2^31 - 1)``
(``uvmms.study.spec.run_seed``, documented in docs/studies.md): it is pinned here, as a
changed mapping silently changes every published Monte Carlo's realisations."""
import numpy as np
import yaml

from tests.conftest import ROOT

BR = str(ROOT / "scenarios" / "bluerov2_station_keeping.yaml")  # a Gauss-Markov current
N_RUNS, N_STEPS = 48, 400


def _study(tmp_path, seed, name="mc.yaml"):
    from uvmms.study import load_study

    doc = {"format": "uvmms-study/1", "scenario": BR, "stop_time": 0.2,
           "parameters": [{"name": "kp_x", "path": "scenario.vehicle_controller.kp[0]", "scale": True,
                           "distribution": {"type": "uniform", "low": 0.99, "high": 1.01}}],
           "sampling": {"method": "random", "samples": N_RUNS, "seed": seed},
           "seed_paths": ["scenario.current.seed"],
           "metrics": {"x": {"summary": "vehicle_tracking.x.max"}}}
    p = tmp_path / name
    p.write_text(yaml.safe_dump(doc))
    return load_study(p)


def _realisations(study):
    """Each run's current as the runner builds it (its payload through scenario_of):
    V_k (N_STEPS, 3) and the standardised noise (V_{k+1} - mean - phi (V_k - mean)) / sigma_d."""
    from uvmms.study.resolve import scenario_of

    out = []
    for run in study.runs:
        p = study.payload(run)
        with scenario_of(p["system"], p["scenario"], __import__("pathlib").Path(p["scenario_path"]),
                         p["system_name"]) as sc:
            assert sc.current.seed == run.seed  # the run simulates the seed its row reports
            s = sc.current_sampler()
            v = np.array([s.velocity(k) for k in range(N_STEPS)])
            phi, sigma_d = sc.current.discretisation(s.h)
            out.append((v, (v[1:] - sc.current.mean - phi * (v[:-1] - sc.current.mean)) / sigma_d))
    return out


def test_seed_paths_give_each_run_its_own_reproducible_realisation(tmp_path):
    """48 runs: 48 distinct seeds and 48 distinct current histories (no two runs share a
    sample); reading the study again gives the same seeds and the same histories bit for
    bit; another sampling seed gives other seeds for every run."""
    a, b, c = _study(tmp_path, 3), _study(tmp_path, 3, "again.yaml"), _study(tmp_path, 4, "other.yaml")
    seeds = [r.seed for r in a.runs]
    assert len(seeds) == N_RUNS and len(set(seeds)) == N_RUNS
    assert [r.seed for r in b.runs] == seeds
    assert not set(r.seed for r in c.runs) & set(seeds)
    ra, rb = _realisations(a), _realisations(b)
    for (va, _), (vb, _) in zip(ra, rb):
        assert np.array_equal(va, vb)
    firsts = {tuple(v[1]) for v, _ in ra}  # V_1 of each run: the first sample after the common start
    assert len(firsts) == N_RUNS


def test_the_runs_realisations_are_independent(tmp_path):
    """Across the 48 runs the standardised noise w_k (N(0, 1) per component and step within
    a run) must also be N(0, 1) across runs at a fixed step and uncorrelated between runs:
    (1) for each of the first 20 steps and 3 components the 48 runs' w_k have a mean within
    5 standard errors (5 / sqrt(48) = 0.72; measured at most 0.41) of 0 and a sample
    variance within [0.4, 1.9] (the chi-square_47 / 47 quantiles at 1e-4 are 0.48 and 1.68;
    measured 0.54 .. 1.38); runs with one seed would give variance 0; (2) the correlation
    of two runs' noise over their 399 steps x 3 components is below 5 / sqrt(1197) = 0.145
    in magnitude for each of the 1128 pairs (measured at most 0.118), and so is the
    correlation of one run's noise with another's one step later (measured at most 0.105):
    seeds that made runs copies, or shifted copies, of one stream would correlate at 1.
    For independent runs the chance that one of the 3,384 correlations exceeds 5 standard
    errors is about 2e-3; the seeds are pinned, so the test's outcome is too."""
    ws = np.array([w for _, w in _realisations(_study(tmp_path, 3))])  # (runs, steps, 3)
    for k in range(20):
        x = ws[:, k, :]  # (runs, 3)
        assert np.all(np.abs(x.mean(axis=0)) <= 5 / np.sqrt(N_RUNS)), (k, x.mean(axis=0))
        var = x.var(axis=0, ddof=1)
        assert np.all((var > 0.4) & (var < 1.9)), (k, var)
    flat = ws.reshape(N_RUNS, -1)
    r = np.corrcoef(flat)
    off = r[~np.eye(N_RUNS, dtype=bool)]
    assert np.max(np.abs(off)) < 5 / np.sqrt(flat.shape[1]), np.max(np.abs(off))
    # a shifted copy of one stream (w of run j = w of run i one step later) would not show
    # in the aligned correlation: compare every pair shifted by one step as well
    lag = np.corrcoef(ws[:, 1:, :].reshape(N_RUNS, -1), ws[:, :-1, :].reshape(N_RUNS, -1))[:N_RUNS, N_RUNS:]
    assert np.max(np.abs(lag)) < 5 / np.sqrt(flat.shape[1] - 3), np.max(np.abs(lag))


def test_the_run_seed_mapping_is_pinned():
    """run_seed(seed, i) = SeedSequence([seed, i]).generate_state(1)[0] mod (2^31 - 1), as
    docs/studies.md states, and its values for the first runs of seeds 0 and 3 are the
    ones published studies were run with (numpy's SeedSequence is stable across versions
    by its documented contract)."""
    from uvmms.study.spec import run_seed

    for seed in (0, 3, 12345):
        for i in (0, 1, 2, 47, 1000):
            want = int(np.random.SeedSequence([seed, i]).generate_state(1)[0]) % (2 ** 31 - 1)
            assert run_seed(seed, i) == want
    assert [run_seed(0, i) for i in range(4)] == PINNED_0
    assert [run_seed(3, i) for i in range(4)] == PINNED_3


PINNED_0 = [821328063, 1817441349, 993632896, 465539300]
PINNED_3 = [1576890651, 457190280, 960329833, 2105776028]


def test_each_sampling_method_depends_on_its_seed_and_lhs_stratifies():
    """For every method the same seed gives the same points and another seed other points
    (a sampler that dropped its seed would give one design for every study); a Latin
    hypercube of n points has exactly one point in each of the n strata [i/n, (i+1)/n) of
    every dimension, a scrambled Sobol sequence of 2^m points likewise in each of its 2^m
    strata (its balance property); plain random points do not (measured: 23 of 64 strata
    empty in dimension 0)."""
    from uvmms.study.samplers import saltelli, unit_samples

    n, d = 64, 3
    for method in ("random", "lhs", "sobol"):
        a, b = unit_samples(method, n, d, seed=11), unit_samples(method, n, d, seed=12)
        assert np.array_equal(a, unit_samples(method, n, d, seed=11))
        assert not np.any(np.all(a == b, axis=1)), method  # no point in common
        assert a.shape == (n, d) and np.all((a >= 0) & (a < 1))
        strata = np.sort(np.floor(a * n).astype(int), axis=0)
        if method in ("lhs", "sobol"):
            assert np.array_equal(strata, np.tile(np.arange(n)[:, None], (1, d))), method
        else:
            assert len(np.unique(strata[:, 0])) < n
        s1, s2 = saltelli(method, 8, d, seed=11), saltelli(method, 8, d, seed=12)
        assert s1.shape == (8 * (d + 2), d) and not np.array_equal(s1, s2)
