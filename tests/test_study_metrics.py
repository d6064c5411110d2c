"""The study's metrics (uvmms/study/metrics.py) on their own: the expression grammar and
its refusals, the evaluator's arithmetic and domain errors, the summary paths (dotted
keys, indices), a metric's window and summary cache, and one run's metric table (NaN and
a message where a metric cannot be computed, the others kept).

Values are compared exactly where the evaluator does the same floating-point operations
as the direct numpy expression in the test (no tolerance), otherwise to 1e-15 relative.
Records are synthetic (a time column and a few signals), the summary metrics use the
real summary of the paper's 6.6 scenario on such a record (as tests/test_summary_windows.py
does), so no run is needed."""
import ast
import math

import numpy as np
import pytest

from tests.conftest import ROOT
from uvmms.study import metrics as M
from uvmms.study.metrics import Metric, MetricError, evaluate, parse_expression, record_values, signal_names, \
    summary_get
from uvmms.study.paths import PathError

T = np.round(np.arange(0.0, 1.0 + 1e-9, 0.1), 10)  # 11 samples
X = np.array([0.3, -1.2, 2.5, 0.0, 4.0, -0.5, 1.5, 2.0, -3.0, 0.25, 1.0])
Y = np.linspace(1.0, 3.0, 11)
COLS = {"time": T, "vehicle.p_1": X, "alpha.q_2": Y, "q": Y + 1.0}


def ev(text, cols=None):
    return evaluate(parse_expression(text), COLS if cols is None else cols)


# --------------------------------------------------------------------- the evaluator
@pytest.mark.parametrize("text, want", [
    ("max(vehicle.p_1)", 4.0), ("min(vehicle.p_1)", -3.0), ("mean(vehicle.p_1)", float(np.mean(X))),
    ("rms(vehicle.p_1)", float(np.sqrt(np.mean(np.square(X))))), ("std(vehicle.p_1)", float(np.std(X))),
    ("sum(vehicle.p_1)", float(np.sum(X))), ("ptp(vehicle.p_1)", 7.0), ("first(vehicle.p_1)", 0.3),
    ("last(vehicle.p_1)", 1.0), ("percentile(vehicle.p_1, 50)", float(np.percentile(X, 50))),
    ("percentile(vehicle.p_1, 90)", float(np.percentile(X, 90))),
    ("max(abs(vehicle.p_1))", 4.0), ("max(sqrt(alpha.q_2))", math.sqrt(3.0)), ("max(exp(alpha.q_2))", math.exp(3.0)),
    ("min(log(alpha.q_2))", 0.0), ("max(sin(vehicle.p_1))", float(np.max(np.sin(X)))),
    ("min(cos(vehicle.p_1))", float(np.min(np.cos(X)))), ("max(degrees(vehicle.p_1))", float(np.degrees(4.0))),
    ("max(norm(vehicle.p_1, alpha.q_2))", float(np.max(np.sqrt(X ** 2 + Y ** 2)))),
    ("max(norm(vehicle.p_1, alpha.q_2, q))", float(np.max(np.sqrt(X ** 2 + Y ** 2 + (Y + 1) ** 2)))),
    ("max(maximum(vehicle.p_1, alpha.q_2))", float(np.max(np.maximum(X, Y)))),
    ("min(minimum(vehicle.p_1, alpha.q_2))", float(np.min(np.minimum(X, Y)))),
    ("2 + 3 * 4 - 6 / 4 ** 2", 2 + 3 * 4 - 6 / 4 ** 2), ("-max(vehicle.p_1)", -4.0), ("+last(q)", 4.0),
    ("2 ** 3 ** 2", 512.0), ("pi", math.pi), ("last(time) - first(time)", 1.0), ("max(q) / 2", 2.0),
    ("max(vehicle.p_1 - alpha.q_2)", float(np.max(X - Y))), ("mean(vehicle.p_1 * alpha.q_2)", float(np.mean(X * Y))),
])
def test_each_function_and_operator_computes_what_numpy_does(text, want):
    got = ev(text)
    assert type(got) is float
    assert got == pytest.approx(want, rel=1e-15, abs=0.0)


@pytest.mark.parametrize("text, message", [
    ("vehicle.p_1", "gives 11 values, not one: reduce it with max(), mean(), rms(), last() ..."),
    ("max(alpha.q_2) / (first(q) - 2)", "cannot be computed: "),  # 2 / 0
    ("10.0 ** 400", "cannot be computed: "),  # overflow
    ("exp(1000)", "cannot be computed: "),  # numpy overflow raised
    ("sqrt(-1)", "gives nan (a value outside a function's domain, such as sqrt or log of a negative number, "
                 "or of no samples)"),
    ("log(0) - log(0)", "cannot be computed: "),
    ("max(vehicle.p_1) - max(vehicle.p_1) + log(-1)", "gives nan"),
])
def test_values_that_cannot_be_computed_are_refused_by_name(text, message):
    with pytest.raises(MetricError) as exc:
        ev(text)
    assert str(exc.value).startswith(message), str(exc.value)


def test_the_evaluator_returns_one_plain_float_and_reads_only_its_columns():
    assert ev("3") == 3.0 and type(ev("3")) is float
    assert ev("max(q)", {"q": np.array([1.0, 7.0])}) == 7.0
    with pytest.raises(KeyError):
        ev("max(vehicle.p_9)")  # the study reader checks the names first (signal_names)
    assert ev("pi", {"pi": np.array([5.0])}) == math.pi  # pi is the constant, never a column


def test_domain_errors_are_silent_refusals_and_one_sample_is_one_value():
    """Under warnings-as-errors (a study's workers may run so) a value outside a function's
    domain is still the MetricError, not a RuntimeWarning escaping from numpy; a column of
    one sample (a window of one row) is one value."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for text in ("sqrt(-1)", "max(log(vehicle.p_1 - 100))", "min(sqrt(vehicle.p_1))"):
            with pytest.raises(MetricError, match="gives nan"):
                ev(text)
        assert ev("vehicle.p_1", {"vehicle.p_1": np.array([2.0])}) == 2.0
        assert ev("q * 3", {"q": np.array([0.5])}) == 1.5


def test_an_unknown_node_is_a_bug_report_not_a_crash():
    tree = ast.Expression(body=ast.List(elts=[], ctx=ast.Load()))  # parse_expression never lets it through
    with pytest.raises(MetricError, match="cannot evaluate List"):
        evaluate(tree, COLS)


# --------------------------------------------------------------------- the grammar
@pytest.mark.parametrize("text, message", [
    ("", "expected an expression over recorded signals, got ''"),
    ("   ", "expected an expression over recorded signals, got '   '"),
    (3, "expected an expression over recorded signals, got 3"),
    (None, "expected an expression over recorded signals, got None"),
    ("x" * 2001, "expression longer than 2000 characters"),
    ("max(", "'max(' is not an expression: "),
    ("__import__('os')", "'__import__' is not a known function (known: abs, sqrt, exp, log, sin, cos, degrees, max, "
                         "min, mean, rms, std, sum, ptp, first, last, percentile, norm, maximum, minimum)"),
    ("np.max(q)", "'np.max' is not a known function"),
    ("max(q, 2)", "max() takes 1 argument(s)"),
    ("percentile(q)", "percentile() takes 2 argument(s)"),
    ("maximum(q)", "maximum() takes 2 argument(s)"),
    ("max(q, axis=0)", "max() takes 1 argument(s)"),
    ("norm(q, axis=0)", "norm() takes None argument(s)"),
    ("q[0]", "'q[0]': Subscript is not allowed (numbers, signals, + - * / ** and the known functions only)"),
    ("q if q else 1", "'q if q else 1': IfExp is not allowed"),
    ("q % 2", "'q % 2': Mod is not allowed"),
    ("q // 2", "'q // 2': FloorDiv is not allowed"),
    ("not q", "'not q': Not is not allowed"),
    ("q < 1", "'q < 1': Compare is not allowed"),
    ("lambda: 1", "'lambda: 1': Lambda is not allowed"),
    ("'a'", "\"'a'\": 'a' is not a number"),
    ("True", "'True': True is not a number"),
    ("1j", "'1j': 1j is not a number"),
    ("max(q).real", "'max(q).real': 'max(q).real' is not a signal name"),
])
def test_the_grammar_refuses_what_it_does_not_allow(text, message):
    with pytest.raises(MetricError) as exc:
        parse_expression(text)
    assert str(exc.value).startswith(message), str(exc.value)


def test_limits_of_length_and_depth_are_exact():
    assert isinstance(parse_expression("1" * 2000), ast.Expression)  # 2000 characters: allowed
    assert parse_expression("  q  ").body.id == "q"  # stripped
    # the tree of "-" * n + "q" has depth n + 3 (Expression, n UnaryOp, USub at the last, Name, Load)
    assert M._depth(parse_expression("-" * 61 + "q")) == 64
    parse_expression("-" * 61 + "q")  # depth 64 = MAX_DEPTH: allowed
    with pytest.raises(MetricError, match="^expression nested more than 64 levels deep$"):
        parse_expression("-" * 62 + "q")
    # the deep branch first, a shallow one after it: every branch is measured, not the last
    with pytest.raises(MetricError, match="^expression nested more than 64 levels deep$"):
        parse_expression("-" * 62 + "q + 1")
    assert M._depth(parse_expression("(" + "-" * 40 + "q) * max(q) + 2")) == 45  # 2 BinOp, 40 UnaryOp, Name, Load
    assert M._depth(ast.parse("q", mode="eval")) == 3  # Expression, Name, Load
    assert M._depth(ast.parse("1", mode="eval")) == 2


def test_the_signals_an_expression_reads():
    assert signal_names(parse_expression("max(norm(vehicle.p_1, alpha.q_2)) + pi * last(time) - max(q)")) == \
        {"vehicle.p_1", "alpha.q_2", "time", "q"}
    assert signal_names(parse_expression("3 + pi")) == set()
    assert signal_names(parse_expression("max(a.b.c) + -min(d)")) == {"a.b.c", "d"}
    assert signal_names(parse_expression("max")) == set()  # a function's name alone is not a signal
    assert signal_names(parse_expression("maximum(x, minimum(y, z))")) == {"x", "y", "z"}


# --------------------------------------------------------------------- summary paths
SUMMARY = {"vehicle_tracking": {"x": {"rms": 0.25, "max": 0.5}},
           "joint_tracking": {"alpha.q1": {"rms": 0.125}, "a.b.c": {"peak": 3.0}},
           "induced_motion": [{"label": "before"}, {"dofs": {"pitch": {"peak": 0.0625}}}],
           "time": {"stop": 20.0}}


@pytest.mark.parametrize("path, want", [
    ("vehicle_tracking.x.rms", 0.25), ("joint_tracking.alpha.q1.rms", 0.125), ("joint_tracking.a.b.c.peak", 3.0),
    ("induced_motion[1].dofs.pitch.peak", 0.0625), ("time.stop", 20.0), ("induced_motion[0].label", "before"),
    ("vehicle_tracking.x", {"rms": 0.25, "max": 0.5}),
])
def test_summary_paths_with_dotted_keys_and_indices(path, want):
    assert summary_get(SUMMARY, path) == want


@pytest.mark.parametrize("path, message", [
    ("vehicle_tracking.y.rms", "vehicle_tracking has no key 'y' (it has: x)"),
    ("joint_tracking.alpha.q9.rms", "joint_tracking has no key 'alpha' (it has: alpha.q1, a.b.c)"),
    ("induced_motion[5].dofs", "induced_motion has 2 items, no [5]"),
    ("induced_motion[1].dofs.roll", "induced_motion[1].dofs has no key 'roll' (it has: pitch)"),
    ("time.stop.x", "time.stop is not a mapping, so it has no key 'x'"),
    ("induced_motion.x", "induced_motion is not a mapping, so it has no key 'x'"),
    ("vehicle_tracking.y[0].rms", "vehicle_tracking has no key 'y' (it has: x)"),  # an index after a missing key
])
def test_summary_paths_that_lead_nowhere(path, message):
    with pytest.raises(PathError) as exc:
        summary_get(SUMMARY, path)
    assert str(exc.value) == f"{path!r}: {message}"


# --------------------------------------------------------------------- a metric of a record
def _data():
    return ["time", "vehicle.p_1", "alpha.q_2"], ["s", "m", "rad"], np.column_stack([T, X, Y])


def test_an_expression_metric_over_its_window_edges_inclusive():
    cols, units, data = _data()
    assert Metric("m", expr="max(vehicle.p_1)").value(cols, units, data, None, {}) == 4.0
    m = Metric("m", expr="first(vehicle.p_1) + 10 * last(vehicle.p_1) + 100 * sum(alpha.q_2 * 0 + 1)",
               window=(0.2, 0.5))
    assert m.value(cols, units, data, None, {}) == 2.5 + 10 * -0.5 + 100 * 4  # samples 0.2, 0.3, 0.4, 0.5
    edge = Metric("m", expr="sum(alpha.q_2 * 0 + 1)", window=(0.2 + 5e-13, 0.5 - 5e-13))
    assert edge.value(cols, units, data, None, {}) == 4.0  # within the 1e-12 s slack: the edge samples count
    inner = Metric("m", expr="sum(alpha.q_2 * 0 + 1)", window=(0.2 + 2e-12, 0.5 - 2e-12))
    assert inner.value(cols, units, data, None, {}) == 2.0  # beyond it: they do not
    exact = Metric("m", expr="sum(alpha.q_2 * 0 + 1)", window=(0.2 + 1e-12, 0.5 - 1e-12))
    assert exact.window[0] - 1e-12 == 0.2 and exact.window[1] + 1e-12 == 0.5  # the slack lands on the samples
    assert exact.value(cols, units, data, None, {}) == 4.0  # which count: >= and <=
    single = Metric("m", expr="last(vehicle.p_1)", window=(0.7, 0.7))
    assert single.value(cols, units, data, None, {}) == 2.0


def test_a_metric_that_cannot_be_computed_names_itself():
    cols, units, data = _data()
    with pytest.raises(MetricError) as exc:
        Metric("late", expr="max(vehicle.p_1)", window=(2.0, 3.0)).value(cols, units, data, None, {})
    assert str(exc.value) == "metric 'late': no recorded sample in the window [2.0, 3.0] s"
    with pytest.raises(MetricError) as exc:
        Metric("raw", expr="vehicle.p_1").value(cols, units, data, None, {})
    assert str(exc.value) == ("metric 'raw': gives 11 values, not one: reduce it with max(), mean(), rms(), "
                              "last() ...")
    with pytest.raises(MetricError) as exc:
        Metric("neg", expr="sqrt(min(vehicle.p_1))", window=(0.8, 0.8)).value(cols, units, data, None, {})
    assert str(exc.value).startswith("metric 'neg': gives nan")


def test_summary_metrics_read_one_summary_per_window():
    """The summary of a record is computed once per window (the cache's key) and read by
    path; a value that is not a number, or a path that leads nowhere, is a MetricError
    naming the metric."""
    from uvmms.summary import summarize
    from uvmms_control import load_scenario

    sc = load_scenario(ROOT / "scenarios" / "paper_6_6.yaml")
    t = np.round(np.arange(0.0, 20.0 + 1e-9, 0.01), 10)
    err = np.where((t >= 5.0) & (t <= 15.0), 0.01 * np.sin(3.0 * t), 0.5 * np.cos(t))
    ref = 0.2 * np.sin(0.1 * t)
    cols, units = ["time", "references.eta_d_x", "vehicle.p_1"], ["s", "m", "m"]
    data = np.column_stack([t, ref, ref - err])
    cache = {}
    whole = Metric("x_rms", summary="vehicle_tracking.x.rms").value(cols, units, data, sc, cache)
    assert whole == summarize(cols, units, data, sc)["vehicle_tracking"]["x"]["rms"]
    windowed = Metric("x_max", summary="vehicle_tracking.x.max", window=(5.0, 15.0))
    got = windowed.value(cols, units, data, sc, cache)
    assert got == summarize(cols, units, data, sc, tracking_window=(5.0, 15.0))["vehicle_tracking"]["x"]["max"]
    assert got < 0.011 < whole  # the window's summary, not the whole record's
    assert set(cache) == {None, (5.0, 15.0)}
    cache[None] = {"vehicle_tracking": {"x": {"rms": 7.5, "flag": True, "label": "x", "none": None, "n": 3}}}
    assert Metric("x_rms", summary="vehicle_tracking.x.rms").value(cols, units, data, sc, cache) == 7.5  # cached
    assert Metric("n", summary="vehicle_tracking.x.n").value(cols, units, data, sc, cache) == 3.0
    for key, shown in (("flag", "True"), ("label", "'x'"), ("none", "None")):
        with pytest.raises(MetricError) as exc:
            Metric("m", summary=f"vehicle_tracking.x.{key}").value(cols, units, data, sc, cache)
        assert str(exc.value) == f"metric 'm': summary 'vehicle_tracking.x.{key}' is {shown}, not a number"
    with pytest.raises(MetricError) as exc:
        Metric("m", summary="vehicle_tracking.y.rms").value(cols, units, data, sc, cache)
    assert str(exc.value).startswith("metric 'm': summary ") and "no key 'y'" in str(exc.value)


class _Broken:
    """A metric whose evaluation fails the way a bug would (not a MetricError)."""
    name = "broken"

    def value(self, *args):
        raise ZeroDivisionError("boom")


class _Interrupted:
    name = "stop"

    def value(self, *args):
        raise KeyboardInterrupt


def test_one_runs_metric_table_keeps_the_others_when_one_fails():
    cols, units, data = _data()
    metrics = [Metric("peak", expr="max(vehicle.p_1)"), Metric("late", expr="max(q)", window=(5.0, 6.0)),
               _Broken(), Metric("last", expr="last(alpha.q_2)")]
    values, problems = record_values(metrics, cols, units, data, None)
    assert list(values) == ["peak", "late", "broken", "last"]
    assert values["peak"] == 4.0 and values["last"] == 3.0
    assert math.isnan(values["late"]) and math.isnan(values["broken"])
    assert problems == {"late": "metric 'late': no recorded sample in the window [5.0, 6.0] s",
                        "broken": "metric 'broken': ZeroDivisionError: boom"}
    with pytest.raises(KeyboardInterrupt):
        record_values([Metric("peak", expr="max(vehicle.p_1)"), _Interrupted()], cols, units, data, None)
    assert record_values([], cols, units, data, None) == ({}, {})


def test_a_runs_table_passes_units_scenario_and_one_cache_to_summary_metrics():
    """Two summary metrics of one window share one summary (one cache for the table), read
    with the record's units and the run's scenario: their values equal the summary's own."""
    from uvmms.summary import summarize
    from uvmms_control import load_scenario

    sc = load_scenario(ROOT / "scenarios" / "paper_6_6.yaml")
    t = np.round(np.arange(0.0, 2.0 + 1e-9, 0.01), 10)
    cols, units = ["time", "references.eta_d_x", "vehicle.p_1", "vehicle.pitch"], ["s", "m", "m", "rad"]
    data = np.column_stack([t, 0.1 * t, 0.1 * t - 0.02 * np.sin(5 * t), 3.1 + 0.1 * np.sin(t)])
    want = summarize(cols, units, data, sc)
    values, problems = record_values([Metric("rms", summary="vehicle_tracking.x.rms"),
                                      Metric("max", summary="vehicle_tracking.x.max"),
                                      Metric("stop", summary="time.stop")], cols, units, data, sc)
    assert problems == {}
    assert values == {"rms": want["vehicle_tracking"]["x"]["rms"], "max": want["vehicle_tracking"]["x"]["max"],
                      "stop": want["time"]["stop"]}
