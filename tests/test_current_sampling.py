"""The current's sampling contract against an analytic ramp (docs/scenario-file.md,
``current``; uvmms_physics/current.py): over control step k = [t_k, t_k + h] the plant sees
v_f = V(t_k) and a_f = (V(t_{k+1}) - V(t_k)) / h, i.e. the current is linear over the step,
which is exact for a ramp V(t) = V0 + A t. A sampler or a runner that hands the plant a
sample one step early or late still produces a plausible current; these tests compare
with the ramp's values written out, and with the same ramp given to the plant as the
system file's continuous current (``environment.fluid_velocity`` + ``fluid_acceleration``
t, evaluated at every RK4 node without any sampling)."""
import numpy as np
import pytest
import yaml

from tests.conftest import ROOT
from uvmms_control import parse_scenario, run_monolithic
from uvmms_physics.current import CurrentSampler, make_current

V0 = np.array([0.05, -0.02, 0.01])  # m/s
A = np.array([0.2, -0.1, 0.05])  # m/s^2
T_END = 20.0  # s, the table's last row: V0 + A T_END
GM = {"type": "gauss_markov", "mean": [0.2, 0.0, 0.0], "std": [0.05, 0.03, 0.01], "mu": [0.5, 1.0, 2.0], "seed": 7,
      "initial": "stationary"}
RAMP = {"type": "table", "times": [0.0, T_END], "velocity": [V0.tolist(), (V0 + A * T_END).tolist()]}


@pytest.mark.parametrize("t0,h", [(0.0, 0.01), (0.0, 0.001), (2.5, 0.04)])
def test_sampler_over_step_k_gives_the_ramp_at_t_k_and_its_slope(t0, h):
    """inputs(k) = (V(t_k), A) for every k, asked for in order, out of order and again
    (rollback); velocity(k) = V(t_k). Tolerance 1e-13: np.interp's rounding on the ramp
    (measured 0 for V; 5.4e-15, 3.3e-14 and 2.9e-15 m/s^2 for the slope at the three grids,
    a difference quotient that divides a rounding of V by h: the bound grows as 1/h)."""
    s = CurrentSampler(make_current(RAMP), t0=t0, h=h)
    n = int(round(1.0 / h))
    for k in list(range(n)) + [n - 1, 3, 0, n // 2]:
        t_k = t0 + k * h
        v_f, a_f = s.inputs(k)
        assert np.max(np.abs(v_f - (V0 + A * t_k))) <= 1e-13, (k, v_f, V0 + A * t_k)
        assert np.max(np.abs(a_f - A)) <= 1e-13 * max(1.0, 0.01 / h), (k, a_f)
        assert np.max(np.abs(s.velocity(k) - (V0 + A * t_k))) <= 1e-13


def _paper_6_5(tmp_path, stop, *, current=None, fluid=None):
    system = yaml.safe_load((ROOT / "systems" / "paper_uvmms.yaml").read_text())
    if fluid is not None:
        system["environment"]["fluid_velocity"], system["environment"]["fluid_acceleration"] = fluid
    sys_path = tmp_path / f"system_{'fluid' if fluid is not None else 'still'}.yaml"
    sys_path.write_text(yaml.safe_dump(system))
    d = yaml.safe_load((ROOT / "scenarios" / "paper_6_5.yaml").read_text())
    d.update(stop_time=stop, system=str(sys_path))
    if current is not None:
        d["current"] = current
    return parse_scenario(d, str(tmp_path / "ramp.yaml"))


def test_the_plant_over_step_k_sees_the_ramp_sampled_at_t_k(tmp_path):
    """Paper 6.5 (vehicle and four arms, all of them with volume and damping) for 0.3 s
    under the ramp: (1) the monolithic runner hands the plant V(t_k) and A over each
    control step k (recorded per step; the ramp's values written out, 1e-13 as above);
    (2) the run equals the same system with the ramp as its continuous current (the
    coarse simulator evaluates V0 + A t at every RK4 node, no sampler involved): the
    sampled current is linear over each step, so both plants integrate the same ODE.
    Measured: every state component equal to 8.7e-18 (rounding of the two ways of
    forming V0 + A t); bound 1e-15. The sample one step (10 ms) early shifts the current
    by A h = 2 mm/s and moves the vehicle's position by 1.5e-5 m in 0.3 s, the largest
    state component by 1.3e-4."""
    sampled = _paper_6_5(tmp_path, 0.3, current=RAMP)
    res = run_monolithic(sampled, record_interval=sampled.step_size)
    t_k = res.t[:-1]
    v_f, a_f = np.asarray(res.info["current"]["v_f"]), np.asarray(res.info["current"]["a_f"])
    assert len(v_f) >= len(t_k) == 30
    assert np.max(np.abs(v_f[:len(t_k)] - (V0 + np.outer(t_k, A)))) <= 1e-13
    assert np.max(np.abs(a_f[:len(t_k)] - A)) <= 1e-13
    continuous = run_monolithic(_paper_6_5(tmp_path, 0.3, fluid=(V0.tolist(), A.tolist())),
                                record_interval=sampled.step_size)
    assert np.array_equal(res.t, continuous.t)
    assert np.max(np.abs(res.x - continuous.x)) <= 1e-15, np.max(np.abs(res.x - continuous.x), axis=0)
    assert np.max(np.abs(res.x[-1, :3])) > 1e-3  # the current moved the vehicle (measured 5 mm)


# ----------------------------------------------------------- both sides, many samples
def test_table_is_held_at_both_ends():
    """Outside [t_0, t_n] the table is held at its first and last rows, with a_f = 0 on a
    grid that starts before the table and ends after it (not only after its end); the step
    across t_0 sees the slope of its ends: (V(t_0 + 0.005) - V_0) / h on a 10-ms grid
    starting at t_0 - 5 ms."""
    tab = {"type": "table", "times": [1.0, 2.0], "velocity": [[0.1, -0.2, 0.3], [0.5, 0.2, -0.1]]}
    rows = np.array(tab["velocity"])
    s = CurrentSampler(make_current(tab), t0=0.0, h=0.01)
    for k in (0, 50, 99):  # before the table: held at the first row, no acceleration
        v, a = s.inputs(k)
        assert np.array_equal(v, rows[0]) and np.array_equal(a, np.zeros(3)), (k, v, a)
    for k in (200, 250):
        v, a = s.inputs(k)
        assert np.array_equal(v, rows[1]) and np.array_equal(a, np.zeros(3)), (k, v, a)
    late = CurrentSampler(make_current(tab), t0=0.995, h=0.01)  # step 0 straddles t_0
    v, a = late.inputs(0)
    assert np.array_equal(v, rows[0])
    np.testing.assert_allclose(a, (rows[1] - rows[0]) * 0.005 / 0.01, rtol=0, atol=1e-13)


def test_gauss_markov_bounds_are_reached_on_both_sides():
    """Bounds on both sides of two components, every one of them reached (std 0.05 and 0.03
    against half-widths 0.05 and 0.01 over 5000 steps of 0.1 s) and none passed: a bound
    that only clipped one side passes a test that looks at one."""
    s = CurrentSampler(make_current({**GM, "min": [0.15, -0.01, -1], "max": [0.25, 0.01, 1]}), 0.0, 0.1)
    v = np.array([s.velocity(k) for k in range(5000)])
    assert v[:, 0].min() == 0.15 and v[:, 0].max() == 0.25
    assert v[:, 1].min() == -0.01 and v[:, 1].max() == 0.01
    assert -1 < v[:, 2].min() and v[:, 2].max() < 1  # the third component's wide bounds never act


def test_gauss_markov_initial_state_across_seeds():
    """'stationary' draws X_0 ~ N(0, sigma^2) per component: over 400 seeds the sample mean
    of V_0 - mean lies within 5 standard errors (5 sigma / 20) of 0 and the sample standard
    deviation within 25 % of sigma (its relative standard error is 1 / sqrt(2 * 399) = 3.5 %;
    measured: means 0.03-1.7 standard errors off, deviations 0.94-1.03 sigma); and
    independent of the seed's process noise: the correlation of X_0 with the first noise
    step over the 400 seeds is below 5 / sqrt(400) = 0.25 (measured at most 0.016).
    'mean' starts at the mean exactly for every seed, a given vector at that vector."""
    n = 400
    v0, w0 = [], []
    for seed in range(n):
        gm = make_current({**GM, "seed": seed})
        s = CurrentSampler(gm, 0.0, 0.01)
        a, b = s.velocity(0), s.velocity(1)
        phi, sd = gm.discretisation(0.01)
        v0.append(a - gm.mean)
        w0.append((b - gm.mean - phi * (a - gm.mean)) / sd)
        assert np.array_equal(CurrentSampler(make_current({**GM, "seed": seed, "initial": "mean"}), 0.0,
                                             0.01).velocity(0), gm.mean)
    x, w = np.array(v0), np.array(w0)
    std = np.array(GM["std"])
    assert np.all(np.abs(x.mean(axis=0)) <= 5 * std / np.sqrt(n)), x.mean(axis=0) / std
    assert np.all(np.abs(x.std(axis=0, ddof=1) / std - 1) <= 0.25), x.std(axis=0, ddof=1) / std
    for i in range(3):
        assert abs(np.corrcoef(x[:, i], w[:, i])[0, 1]) < 5 / np.sqrt(n)
    given = CurrentSampler(make_current({**GM, "initial": [0.3, -0.1, 0.0]}), 0.0, 0.01)
    assert np.array_equal(given.velocity(0), [0.3, -0.1, 0.0])


def test_the_grid_index_of_a_time_and_off_grid_times():
    """index(t) is the k of t = t0 + k h for a grid that does not start at 0; a time off the
    grid by more than 1e-9 relative (to max(1 s, |t|)) is refused with a message naming
    the time and the step; within that (a sum of steps' rounding) it is accepted, also far
    from 0 where the relative tolerance is the larger one."""
    s = CurrentSampler(make_current(RAMP), t0=2.5, h=0.04)
    for k in (0, 1, 37, 1000):
        assert s.index(2.5 + k * 0.04) == k
    with pytest.raises(ValueError, match=r"current sampled at t = 2.52, not on its grid t0 \+ k\*0.04"):
        s.index(2.52)
    z = CurrentSampler(make_current(RAMP), t0=0.0, h=0.01)
    with pytest.raises(ValueError):
        z.index(0.5 + 1.5e-9)  # 1.5e-9 s off at t < 1 s: refused
    assert z.index(0.5 + 0.5e-9) == 50
    assert z.index(1000.0 + 3e-7) == 100_000  # 3e-10 relative at t = 1000 s: accepted


def test_a_bad_current_lists_every_problem_in_its_message():
    """CurrentSpecError's text is every (field, message), 'field: message' joined by '; '."""
    from uvmms_physics.current import CurrentSpecError

    with pytest.raises(CurrentSpecError) as ei:
        make_current({**GM, "mu": 0, "seed": -1})
    fields = [f for f, _ in ei.value.problems]
    assert set(fields) == {"current.mu", "current.seed"}
    assert str(ei.value) == "; ".join(f"{f}: {m}" for f, m in ei.value.problems)


def test_gauss_markov_dict_form_is_plain_finite_and_round_trips():
    """The current FMU is built from to_dict (a parameter file: plain lists, no NaN or
    infinity, json.dumps(allow_nan=False)): bounds on some components only are written with
    -+1e12 for the open sides (the reader's largest magnitude: a bound no current reaches),
    a given initial velocity as a plain list, and make_current of the dict gives the same
    samples bit for bit. (The open sides used to be written as +-1e300, which the reader
    refuses: such a model's dict did not read back.)"""
    import dataclasses
    import json

    inf = np.inf
    base = make_current(GM)
    for lo, hi, init in (([0.15, -inf, -0.5], [inf] * 3, "stationary"), ([-inf] * 3, [inf, 0.01, 0.2], "mean"),
                         ([0.1, -inf, -inf], [inf, 0.05, inf], np.array([0.2, 0.01, -0.02]))):
        m = dataclasses.replace(base, v_min=np.array(lo), v_max=np.array(hi), initial=init)
        d = m.to_dict()
        json.dumps(d, allow_nan=False)  # plain and finite
        for key, bound, sign in (("min", lo, -1.0), ("max", hi, 1.0)):
            if np.any(np.isfinite(bound)):
                assert d[key] == [x if np.isfinite(x) else sign * 1e12 for x in bound], (key, d[key])
            else:
                assert key not in d
        assert d["initial"] == (init if isinstance(init, str) else init.tolist())
        again = make_current(d)
        a, b = CurrentSampler(m, 0.0, 0.1), CurrentSampler(again, 0.0, 0.1)
        assert all(np.array_equal(a.velocity(k), b.velocity(k)) for k in range(0, 2000, 13))


def test_a_bad_step_or_index_is_refused():
    """The sampling step must be positive and finite, a sample index non-negative; each
    refusal names the value."""
    m = make_current(GM)
    for h in (0.0, -0.01, np.inf, np.nan):
        with pytest.raises(ValueError, match=r"^current sampling step must be a positive number, got "):
            CurrentSampler(m, 0.0, h)
    with pytest.raises(ValueError, match=r"^current sample index must be >= 0, got -1$"):
        CurrentSampler(m, 0.0, 0.01).velocity(-1)


def test_the_start_is_held_within_the_bounds_and_its_components_are_independent():
    """A 'stationary' start drawn outside [min, max] starts on the bound (both sides; a
    given initial velocity outside them is refused by the reader, test_current_file_exact);
    the 'stationary' start's three components are independent draws: over 400 seeds their
    pairwise correlations are below 5 / sqrt(400) = 0.25 (one draw for all three would
    correlate them at 1)."""
    lo, hi = [-0.01, -0.2, -1e3], [0.01, 0.2, 1e3]
    v0 = np.array([CurrentSampler(make_current({**GM, "mean": [0, 0, 0], "std": 0.5, "seed": k, "min": lo,
                                                "max": hi}), 0.0, 0.01).velocity(0) for k in range(40)])
    assert np.all(v0 >= lo) and np.all(v0 <= hi)
    assert {0.01, -0.01} <= set(v0[:, 0].tolist())  # std 0.5 against +-0.01: nearly every draw is held
    assert len(set(v0[:, 2].tolist())) == 40  # far bounds: the draws themselves
    x = np.array([CurrentSampler(make_current({**GM, "seed": k}), 0.0, 0.01).velocity(0) for k in range(400)])
    r = np.corrcoef(x.T)
    assert np.max(np.abs(r[~np.eye(3, dtype=bool)])) < 0.25, r


def test_each_noise_sample_is_used_once():
    """X_{k+1} = phi X_k + sigma_d w_k with a new w_k every step: over 5000 steps (five of the
    generator's 1024-sample blocks) the recovered w_k of each component are all distinct:
    sorted, no two closer than 1e-12 (a sample used twice comes back equal to rounding,
    ~1e-15; independent ones have a smallest gap of ~1e-7, one below 1e-12 has a chance of
    ~1e-5), and N(0, 1): mean within 5 / sqrt(5000) of 0, variance within 10 % of 1 (its
    relative standard error is 2 %)."""
    gm = make_current({**GM, "initial": "mean"})
    s = CurrentSampler(gm, 0.0, 0.01)
    v = np.array([s.velocity(k) for k in range(5001)])
    phi, sd = gm.discretisation(0.01)
    w = (v[1:] - gm.mean - phi * (v[:-1] - gm.mean)) / sd
    for i in range(3):
        assert np.min(np.diff(np.sort(w[:, i]))) > 1e-12
    assert np.all(np.abs(w.mean(axis=0)) < 5 / np.sqrt(5000)) and np.all(np.abs(w.var(axis=0) - 1) < 0.1)
