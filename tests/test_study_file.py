"""Study files: every bad input is one problem naming the study file and the field; the
design (grids, lists, samplers, Saltelli) and the parameter paths do what the file says;
the metric evaluator is safe; our Sobol indices equal SALib's on the same design."""
from pathlib import Path

import numpy as np
import pytest
import yaml

from conftest import ROOT

SC65 = str(ROOT / "scenarios" / "paper_6_5.yaml")
BR = str(ROOT / "scenarios" / "bluerov2_station_keeping.yaml")


def _study(tmp_path, **over):
    doc = {"format": "uvmms-study/1", "scenario": SC65, "stop_time": 0.2,
           "parameters": [{"name": "z0", "path": "scenario.initial_state.vehicle.position[2]",
                           "grid": {"low": -0.1, "high": 0.1, "num": 3}}],
           "metrics": {"depth": {"summary": "depth_hold.max_error"}}}
    doc.update(over)
    p = tmp_path / "study.yaml"
    p.write_text(yaml.safe_dump(doc))
    return p


def _problems(tmp_path, **over):
    from uvmms.study import StudyFileError, load_study

    p = _study(tmp_path, **over)
    with pytest.raises(StudyFileError) as ei:
        load_study(p)
    assert all(line.startswith(f"{p}: ") for line in str(ei.value).splitlines())  # names the file
    return ei.value.problems


def _one(tmp_path, field, *words, **over):
    probs = _problems(tmp_path, **over)
    assert [f for f, _ in probs] == [field], probs
    for w in words:
        assert w in probs[0][1], probs
    return probs[0][1]


def _param(**p):
    return {"parameters": [{"name": "p", **p}]}


BAD = [  # (field, words of the message, the study's changes)
    ("parameters[0].path", ("unknown path", "no key 'kp_typo'"),
     _param(path="scenario.vehicle_controller.kp_typo[0]", values=[1, 2])),
    ("parameters[0].path", ("unknown path", "must start with system. or scenario."),
     _param(path="vehicle_controller.kp[0]", values=[1, 2])),
    ("parameters[0].path", ("has 6 items, no [9]",), _param(path="scenario.vehicle_controller.kp[9]", values=[1])),
    ("parameters[0].path", ("is a list, not a value",), _param(path="scenario.vehicle_controller.kp", values=[1])),
    ("parameters[0].path", ("no key 'added_mas'",),
     _param(path="system.vehicle.body.added_mas", values=[1])),
    ("parameters[0].distribution.type", ("unknown distribution 'gauss'", "uniform, normal, lognormal"),
     _param(path="scenario.vehicle_controller.kp[2]", distribution={"type": "gauss", "mean": 1, "std": 1})),
    ("parameters[0].distribution.high", ("bounds reversed",),
     {**_param(path="scenario.vehicle_controller.kp[2]", distribution={"type": "uniform", "low": 2, "high": 1}),
      "sampling": {"samples": 4}}),
    ("parameters[0].grid.high", ("bounds reversed",),
     _param(path="scenario.vehicle_controller.kp[2]", grid={"low": 5, "high": 1, "num": 3})),
    ("parameters[0].distribution.std", ("positive spread",),
     {**_param(path="scenario.vehicle_controller.kp[2]", distribution={"type": "normal", "mean": 1, "std": 0}),
      "sampling": {"samples": 4}}),
    ("parameters[0].distribution.sigma", ("missing required key",),
     {**_param(path="scenario.vehicle_controller.kp[2]", distribution={"type": "lognormal", "mu": 0}),
      "sampling": {"samples": 4}}),
    ("parameters[0]", ("exactly one of values, grid, distribution",),
     _param(path="scenario.vehicle_controller.kp[2]", values=[1], grid={"low": 0, "high": 1, "num": 2})),
    ("parameters[0].path", ("scale: true needs a number",),
     _param(path="scenario.vehicle_controller.mode", scale=True, values=[0.8, 1.2])),
    ("sampling.samples", ("say how many samples",),
     _param(path="scenario.vehicle_controller.kp[2]", distribution={"type": "uniform", "low": 1, "high": 2})),
    ("sampling.method", ("expected one of 'random', 'lhs', 'sobol'",),
     {**_param(path="scenario.vehicle_controller.kp[2]", distribution={"type": "uniform", "low": 1, "high": 2}),
      "sampling": {"samples": 4, "method": "halton"}}),
    ("metrics.m.summary", ("unknown metric", "'tracking'", "vehicle_tracking"), {"metrics": {"m": {"summary": "tracking.x.rms"}}}),
    ("metrics.m.summary", ("unknown metric", "no key 'yaw'"),
     {"metrics": {"m": {"summary": "vehicle_tracking.yaw.rms"}}}),  # 6.5 controls z only
    ("metrics.m.expr", ("unknown signal(s) vehicle.p_9",), {"metrics": {"m": {"expr": "max(vehicle.p_9)"}}}),
    ("metrics.m.expr", ("'__import__' is not a known function",), {"metrics": {"m": {"expr": "__import__('os')"}}}),
    ("metrics.m.expr", ("Subscript is not allowed",), {"metrics": {"m": {"expr": "vehicle.p_1[0]"}}}),
    ("metrics.m.window", ("must be after its start",),
     {"metrics": {"m": {"expr": "max(vehicle.p_3)", "window": [0.2, 0.1]}}}),
    ("sampling.sobol_indices", ("every parameter given by a distribution",),
     {"parameters": [{"name": "a", "path": "scenario.vehicle_controller.kp[2]", "values": [1, 2]},
                     {"name": "b", "path": "scenario.vehicle_controller.kd[2]",
                      "distribution": {"type": "uniform", "low": 1, "high": 2}}],
      "sampling": {"samples": 4, "sobol_indices": True}}),
    ("approach", ("expected one of",), {"approach": "hybrid"}),
    ("set.scenario.vehicle_controller.kq", ("unknown path", "no key 'kq'"), {"set": {"scenario.vehicle_controller.kq": 1}}),
    ("seed_paths[0]", ("no key 'current'",), {"seed_paths": ["scenario.current.seed"]}),  # 6.5 has no current
    ("stop_time", ("positive",), {"stop_time": -1}),
    ("metrics", ("expected a mapping",), {"metrics": []}),
    ("colour", ("unknown key",), {"colour": "red"}),
]


@pytest.mark.parametrize("field,words,over", BAD, ids=[f"{b[0]}:{b[1][0][:24]}" for b in BAD])
def test_bad_study_names_the_field(tmp_path, field, words, over):
    _one(tmp_path, field, *words, **over)


def test_missing_scenario_file(tmp_path):
    _one(tmp_path, "scenario", "cannot be read", scenario=str(tmp_path / "nope.yaml"))


def test_cli_bad_study_is_one_line_exit_2(tmp_path, capsys):
    from uvmms.cli import main

    p = _study(tmp_path, **_param(path="scenario.vehicle_controller.kp_typo[0]", values=[1]))
    assert main(["study", str(p), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"{p}: parameters[0].path: unknown path"), err
    assert not (tmp_path / "out").exists()


def test_design_grid_list_scale_and_aliases(tmp_path):
    """Grid x list (last fastest); scale multiplies the base value; a YAML alias (6.5's four
    arms share one mapping) is changed in one place only; fixed `set` values apply to all."""
    from uvmms.study import load_study

    p = _study(tmp_path, parameters=[
        {"name": "kp1", "path": "scenario.arms.arm1.gains.kp[1]", "scale": True, "grid": {"low": 0.5, "high": 1.5, "num": 3}},
        {"name": "z0", "path": ["scenario.initial_state.vehicle.position[2]"], "values": [0.0, 0.1]}],
        set={"scenario.vehicle_controller.kd[2]": 120})
    s = load_study(p)
    assert [r.params for r in s.runs] == [{"kp1": a, "z0": b} for a in (0.5, 1.0, 1.5) for b in (0.0, 0.1)]
    base = 0.8  # Table 5's kp of q2 in scenarios/paper_6_5.yaml
    for r in s.runs:
        arms = r.scenario["arms"]
        assert arms["arm1"]["gains"]["kp"][1] == pytest.approx(base * r.params["kp1"], rel=1e-15)
        assert [arms[a]["gains"]["kp"][1] for a in ("arm2", "arm3", "arm4")] == [base] * 3
        assert r.scenario["initial_state"]["vehicle"]["position"][2] == r.params["z0"]
        assert r.scenario["vehicle_controller"]["kd"][2] == 120
    assert len({r.hashes["input_sha256"] for r in s.runs}) == 6
    assert load_study(p).runs[3].hashes == s.runs[3].hashes  # reproducible


@pytest.mark.parametrize("method", ["random", "lhs", "sobol"])
def test_samplers_follow_their_distributions(method):
    """2048 draws of each distribution through its inverse CDF: bounds hold exactly, and
    the sample moments are within 5 standard errors of the distribution's (a fixed seed;
    LHS and Sobol are far closer than random)."""
    from uvmms.study.samplers import Distribution, unit_samples

    n = 2048
    u = unit_samples(method, n, 3, seed=7)
    assert u.shape == (n, 3) and np.all((u >= 0) & (u < 1))
    x = Distribution("uniform", 0.8, 1.2).ppf(u[:, 0])
    assert x.min() >= 0.8 and x.max() <= 1.2 and abs(x.mean() - 1.0) < 5 * 0.4 / np.sqrt(12 * n)
    y = Distribution("normal", 3.0, 0.5).ppf(u[:, 1])
    assert abs(y.mean() - 3.0) < 5 * 0.5 / np.sqrt(n) and abs(y.std() - 0.5) < 5 * 0.5 / np.sqrt(2 * n)
    z = Distribution("lognormal", 0.1, 0.2).ppf(u[:, 2])
    assert z.min() > 0 and abs(np.median(np.log(z)) - 0.1) < 5 * 0.2 * 1.25 / np.sqrt(n)
    assert np.array_equal(unit_samples(method, n, 3, seed=7), u)  # seeded


def test_sobol_indices_equal_salib_on_ishigami():
    """Ishigami (a = 7, b = 0.1) over Saltelli's design of 1024 base points: our S1 and ST
    are SALib's ``sobol.analyze`` on the same outputs to 1e-12 (the same estimators; only
    rounding differs), and within 0.02 of the analytic indices (measured: 0.004 at most;
    the estimator's standard error at N = 1024 is about 0.02)."""
    from SALib.analyze import sobol as salib_sobol

    from uvmms.study.samplers import saltelli
    from uvmms.study.sobol import sobol_indices

    d, n = 3, 1024
    x = -np.pi + 2 * np.pi * saltelli("sobol", n, d, seed=1)
    y = np.sin(x[:, 0]) + 7 * np.sin(x[:, 1]) ** 2 + 0.1 * x[:, 2] ** 4 * np.sin(x[:, 0])
    ours = sobol_indices(y, d)
    ref = salib_sobol.analyze({"num_vars": 3, "names": list("abc"), "bounds": [[-np.pi, np.pi]] * 3}, y,
                              calc_second_order=False, print_to_console=False, seed=1)
    assert np.allclose(ours["S1"], ref["S1"], rtol=0, atol=1e-12)
    assert np.allclose(ours["ST"], ref["ST"], rtol=0, atol=1e-12)
    v = 7 ** 2 / 8 + 0.1 * np.pi ** 4 / 5 + 0.1 ** 2 * np.pi ** 8 / 18 + 0.5
    s1 = [0.5 * (1 + 0.1 * np.pi ** 4 / 5) ** 2 / v, 7 ** 2 / 8 / v, 0.0]
    st = [s1[0] + 8 * 0.1 ** 2 * np.pi ** 8 / 225 / v, s1[1], 8 * 0.1 ** 2 * np.pi ** 8 / 225 / v]
    assert np.allclose(ours["S1"], s1, atol=0.02) and np.allclose(ours["ST"], st, atol=0.02)


def test_summary_metrics_with_dotted_keys(tmp_path):
    """A joint's summary key holds a dot (``arm1.q2``); windows of induced motion are a list."""
    from uvmms.study import load_study

    s = load_study(_study(tmp_path, metrics={"q2": {"summary": "joint_tracking.arm1.q2.rms"},
                                             "f": {"summary": "reactions.arm3.force_peak"},
                                             "x": {"summary": "time.stop"}}))
    assert {m.summary for m in s.metrics} == {"joint_tracking.arm1.q2.rms", "reactions.arm3.force_peak", "time.stop"}
    msg = _one(tmp_path, "metrics.m.summary", "no key 'arm9'",
               metrics={"m": {"summary": "joint_tracking.arm9.q2.rms"}})
    assert "arm1.q1" in msg  # lists the keys that are there


def test_sobol_study_design(tmp_path):
    """sobol_indices: n (d + 2) runs in Saltelli's layout (A, AB_1..AB_d, B per base point)."""
    from uvmms.study import load_study

    p = _study(tmp_path, parameters=[
        {"name": "a", "path": "scenario.vehicle_controller.kp[2]", "distribution": {"type": "uniform", "low": 200, "high": 400}},
        {"name": "b", "path": "scenario.vehicle_controller.kd[2]", "distribution": {"type": "normal", "mean": 100, "std": 5}}],
        sampling={"method": "sobol", "samples": 4, "seed": 3, "sobol_indices": True})
    runs = load_study(p).runs
    assert len(runs) == 4 * 4
    for k in range(4):
        A, AB1, AB2, B = (runs[4 * k + i].params for i in range(4))
        assert AB1 == {"a": B["a"], "b": A["b"]} and AB2 == {"a": A["a"], "b": B["b"]}


def test_expression_evaluator():
    """Signals by name, numpy reductions, a window; anything else refused, never eval'd."""
    from uvmms.study.metrics import Metric, MetricError, evaluate, parse_expression, signal_names

    t = np.linspace(0, 1, 11)
    cols = {"time": t, "vehicle.p_1": t ** 2, "arm1.q_2": -t}
    tree = parse_expression("max(abs(arm1.q_2)) + rms(vehicle.p_1) * 2 - pi")
    assert signal_names(tree) == {"arm1.q_2", "vehicle.p_1"}
    assert evaluate(tree, cols) == 1.0 + np.sqrt(np.mean(t ** 4)) * 2 - np.pi
    data = np.column_stack([t, t ** 2, -t])
    m = Metric("m", expr="last(vehicle.p_1) - first(vehicle.p_1)", window=(0.2, 0.5))
    assert m.value(list(cols), ["s", "m", "rad"], data, None, {}) == pytest.approx(0.25 - 0.04, abs=1e-15)
    for bad in ("().__class__", "open('x')", "lambda: 1", "vehicle.p_1 if 1 else 2", "'a'", "max(x, key=1)"):
        with pytest.raises(MetricError):
            parse_expression(bad)
    with pytest.raises(MetricError, match="gives 11 values"):
        evaluate(parse_expression("abs(vehicle.p_1)"), cols)


def test_grid_points_are_written_as_the_user_would_read_them(tmp_path):
    """A grid 100..300 in 4 points: 166.666666667 (12 significant digits), not the division's
    166.66666666666669; the ends exactly as given; the table's cell is that number."""
    from uvmms.study import load_study
    from uvmms.study.table import _cell
    p = _study(tmp_path, parameters=[{"name": "kp_x", "path": "scenario.vehicle_controller.kp[2]", "unit": "N/m",
                                      "grid": {"low": 100, "high": 300, "num": 4}}])
    st = load_study(p)
    (par,) = st.parameters
    assert par.values == (100.0, 166.666666667, 233.333333333, 300.0) and par.unit == "N/m"
    assert _cell(par.values[1]) == "166.666666667"


@pytest.mark.parametrize("where,obj,msg", [
    ("parameters[0].unit", {"parameters": [{"path": "scenario.vehicle_controller.kp[2]", "unit": ["kg"],
                                            "values": [1, 2]}]}, "short unit string"),
    ("parameters[0].unit", {"parameters": [{"path": "scenario.vehicle_controller.kp[2]", "unit": "kg", "scale": True,
                                            "values": [1, 2]}]}, "a scale factor has no unit"),
    ("metrics.depth.unit", {"metrics": {"depth": {"summary": "depth_hold.max_error", "unit": 3}}}, "short unit string"),
])
def test_bad_units_are_named(tmp_path, where, obj, msg):
    _one(tmp_path, where, msg, **obj)


def test_study_plots_label_their_units(tmp_path):
    """The metric-vs-parameter plot's axes carry the units the study file gives."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from uvmms.study import load_study
    from uvmms.study.report import _plots
    p = _study(tmp_path, parameters=[{"name": "kp_z", "path": "scenario.vehicle_controller.kp[2]", "unit": "N/m",
                                      "values": [200, 300]}],
               metrics={"depth": {"summary": "depth_hold.max_error", "unit": "m"}})
    st = load_study(p)
    rows = [{"status": "completed", "params": {"kp_z": v}, "metrics": {"depth": d}} for v, d in ((200, 0.1), (300, 0.05))]
    labels = []
    orig = plt.Figure.savefig

    def grab(fig, *a, **k):
        labels.extend((ax.get_xlabel(), ax.get_ylabel()) for ax in fig.axes)
        return orig(fig, *a, **k)

    plt.Figure.savefig = grab
    try:
        _plots(st, rows, tmp_path, [])
    finally:
        plt.Figure.savefig = orig
    assert ("kp_z [N/m]", "depth [m]") in labels


def test_a_parameter_path_ending_in_an_index_gets_a_valid_default_name(tmp_path):
    """path scenario.vehicle_controller.kp[2] without a name: 'kp_2' (a name becomes file names)."""
    from uvmms.study import load_study
    p = _study(tmp_path, parameters=[{"path": "scenario.vehicle_controller.kp[2]", "values": [200, 300]}])
    assert [x.name for x in load_study(p).parameters] == ["kp_2"]
