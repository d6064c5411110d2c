"""The study file's validation (``uvmms/study/spec.py``) compared exactly: each reader
function on its own (the problems it records, ``(field, message)``, as a list, and the
value it returns), then ``load_study`` on whole files for the top-level fields. A
changed message, a problem at another field, a second problem for one cause, a boundary
moved by one or a default replaced is a failure here (``test_study_file.py`` checks the
refusals by their words)."""
import os
from pathlib import Path

import numpy as np
import pytest
import yaml

from conftest import ROOT
from uvmms.study import spec
from uvmms.study.metrics import Metric
from uvmms.study.samplers import Distribution
from uvmms.study.spec import Parameter, StudyFileError, _Reader

SC65 = str(ROOT / "scenarios" / "paper_6_5.yaml")
RULE = spec._NAME_RULE


def _rd(*earlier):
    rd = _Reader("s.yaml")
    rd.problems.extend(earlier)  # a problem of another field recorded before
    return rd


# -- _Reader.integer / choice / window ----------------------------------------------------

@pytest.mark.parametrize("obj,kw,value,problems", [
    (None, {"minimum": 1, "default": 7}, 7, []),
    (None, {"minimum": 0, "default": 0}, 0, []),  # a default of 0 is a default
    (None, {"minimum": 2}, 2, [("f", "expected a whole number >= 2, got None")]),
    (1e3, {"minimum": 0}, 1000, []),
    (4, {"minimum": 4}, 4, []),
    (3, {"minimum": 4}, 4, [("f", "expected a whole number >= 4, got 3")]),
    (2.5, {"minimum": 1}, 1, [("f", "expected a whole number >= 1, got 2.5")]),
    (float("inf"), {"minimum": 1}, 1, [("f", "expected a whole number >= 1, got inf")]),
    (True, {"minimum": 0}, 0, [("f", "expected a whole number >= 0, got True")]),
    ("3", {"minimum": 0, "default": 5}, 0, [("f", "expected a whole number >= 0, got '3'")]),
])
def test_integer(obj, kw, value, problems):
    rd = _rd()
    got = rd.integer(obj, "f", **kw)
    assert (got, type(got), rd.problems) == (value, int, problems)


@pytest.mark.parametrize("obj,value,problems", [
    (None, "b", []),
    ("a", "a", []),
    ("c", "b", [("f", "expected one of 'a', 'b', got 'c'")]),
])
def test_choice(obj, value, problems):
    rd = _rd()
    assert rd.choice(obj, "f", ("a", "b"), "b") == value and rd.problems == problems


@pytest.mark.parametrize("obj,value,problems", [
    (None, None, []),
    ([0, "pi/2"], (0.0, np.pi / 2), []),
    ((1, 2), (1.0, 2.0), []),
    ([-1e-9, 0], (-1e-9, 0.0), []),
    ([1], None, [("w", "expected [start, end] in s, got [1]")]),
    ([0, 1, 2], None, [("w", "expected [start, end] in s, got [0, 1, 2]")]),
    ("01", None, [("w", "expected [start, end] in s, got '01'")]),
    ([0.2, 0.2], None, [("w", "the window's end (0.2 s) must be after its start (0.2 s)")]),
    ([3, 1.5], None, [("w", "the window's end (1.5 s) must be after its start (3 s)")]),
])
def test_window(obj, value, problems):
    rd = _rd()
    assert rd.window(obj, "w") == value and rd.problems == problems


def test_window_names_the_bad_end():
    rd = _rd()
    rd.window(["x", 1], "w")
    assert rd.problems == [("w[0]", "expected a number (or an expression like 'pi/2'), got 'x'")]
    rd = _rd()
    rd.window([0, None], "w")
    assert rd.problems == [("w[1]", "expected a number (or an expression like 'pi/2'), got None")]


# -- _distribution --------------------------------------------------------------------------

KEYS = "expected a mapping with type (uniform, normal, lognormal) and its keys"


@pytest.mark.parametrize("obj,value,problems", [
    ({"type": "uniform", "low": 1, "high": "3/2"}, Distribution("uniform", 1.0, 1.5), []),
    ({"type": "normal", "mean": -2, "std": 0.5}, Distribution("normal", -2.0, 0.5), []),
    ({"type": "uniform", "low": -2, "high": 0}, Distribution("uniform", -2.0, 0.0), []),  # no spread rule here
    ({"type": "lognormal", "mu": 0, "sigma": 1e-6}, Distribution("lognormal", 0.0, 1e-6), []),
    ([1, 2], None, [("d", KEYS)]),
    ({"low": 1}, None, [("d.type", KEYS)]),
    ({"type": "gauss"}, None, [("d.type", "unknown distribution 'gauss'; expected one of uniform, normal, lognormal")]),
    ({"type": "uniform", "low": 1}, None, [("d.high", "missing required key")]),
    ({"type": "normal", "std": 1}, None, [("d.mean", "missing required key")]),
    ({"type": "uniform", "low": 1, "high": 2, "mean": 0}, None,
     [("d.mean", "unknown key; expected one of ['high', 'low', 'type']")]),
    ({"type": "uniform", "low": "a", "high": 2}, None,
     [("d.low", "expected a number (or an expression like 'pi/2'), got 'a'")]),
    ({"type": "uniform", "low": 1, "high": 1}, None,
     [("d.high", "must be greater than low (1); got 1 (bounds reversed or equal)")]),
    ({"type": "uniform", "low": 2.5, "high": 1}, None,
     [("d.high", "must be greater than low (2.5); got 1 (bounds reversed or equal)")]),
    ({"type": "normal", "mean": 1, "std": 0}, None, [("d.std", "expected a positive spread, got 0")]),
    ({"type": "lognormal", "mu": 1, "sigma": -0.5}, None, [("d.sigma", "expected a positive spread, got -0.5")]),
])
def test_distribution(obj, value, problems):
    rd = _rd()
    assert spec._distribution(rd, obj, "d") == value and rd.problems == problems


def test_distribution_after_another_fields_problem():
    """A problem recorded before (another parameter's) does not refuse this one."""
    other = ("x", "earlier")
    rd = _rd(other)
    assert spec._distribution(rd, {"type": "normal", "mean": 1, "std": 2}, "d") == Distribution("normal", 1.0, 2.0)
    assert rd.problems == [other]


# -- _name and _short ---------------------------------------------------------------------

@pytest.mark.parametrize("name,ok,problems", [
    ("kp_2", True, []),
    ("a" * 64, True, []),
    ("_x.y+z-1", True, []),
    ("a" * 65, False, [("n", f"a metric's name must be {RULE}; got {'a' * 65!r}")]),
    ("-a", False, [("n", f"a metric's name must be {RULE}; got '-a'")]),
    ("a b", False, [("n", f"a metric's name must be {RULE}; got 'a b'")]),
    (5, False, [("n", f"a metric's name must be {RULE}; got 5")]),
    ("x" * 100, False, [("n", f"a metric's name must be {RULE}; got '{'x' * 76}...")]),
    ("run", False, [("n", "a metric's name 'run' is a column of the results table already (choose another)")]),
    ("seed", False, [("n", "a metric's name 'seed' is a column of the results table already (choose another)")]),
])
def test_name(name, ok, problems):
    rd = _rd()
    assert spec._name(rd, name, "n", "a metric's name") is ok and rd.problems == problems


def test_short_keeps_80_characters():
    assert spec._short("a" * 78) == repr("a" * 78)  # 80 characters with the quotes
    assert spec._short("a" * 79) == "'" + "a" * 76 + "..."
    assert len(spec._short(list(range(100)))) == 80
    assert spec._short(None) == "None"


# -- _grid -------------------------------------------------------------------------------------

@pytest.mark.parametrize("obj,value,problems", [
    ({"low": 100, "high": 300, "num": 4}, (100.0, 166.666666667, 233.333333333, 300.0), []),
    ({"low": 0.1, "high": 0.7, "num": 7}, (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7), []),
    ({"low": -1, "high": "1/3", "num": 2}, (-1.0, 1 / 3), []),
    ({"low": 0, "high": 1, "num": 3.0}, (0.0, 0.5, 1.0), []),
    ({"low": 0, "high": 1, "num": 1}, (0.0, 1.0), [("g.num", "expected a whole number >= 2, got 1")]),
    ({"low": 0, "high": 1}, None, [("g.num", "missing required key")]),
    ({"high": 1, "num": 2}, None, [("g.low", "missing required key")]),
    ({"low": 0, "num": 2}, None, [("g.high", "missing required key")]),
    ([0, 1, 2], None, [("g", "expected a mapping with keys ['high', 'low', 'num'], got list")]),
    ({"low": 0, "high": 1, "num": 2, "step": 1}, (0.0, 1.0),
     [("g.step", "unknown key; expected one of ['high', 'low', 'num']")]),
    ({"low": 0, "high": 1, "num": 10_001}, None, [("g.num", "10001 grid points: a study has at most 10000 runs")]),
    ({"low": 2, "high": 2, "num": 3}, None,
     [("g.high", "must be greater than low (2); got 2 (bounds reversed or equal)")]),
    ({"low": 5, "high": 1, "num": 3}, None,
     [("g.high", "must be greater than low (5); got 1 (bounds reversed or equal)")]),
])
def test_grid(obj, value, problems):
    rd = _rd()
    assert spec._grid(rd, obj, "g") == value and rd.problems == problems


@pytest.mark.filterwarnings("ignore:invalid value encountered:RuntimeWarning")  # linspace of an inf end
def test_grid_of_the_largest_size_and_with_a_bad_end():
    rd = _rd()
    g = spec._grid(rd, {"low": 0, "high": 1, "num": 10_000}, "g")
    assert rd.problems == [] and len(g) == 10_000 and (g[0], g[1], g[-1]) == (0.0, float(f"{1 / 9999:.12g}"), 1.0)
    for bad, probs in (({"low": float("inf"), "high": 1, "num": 2}, [("g.low", "expected a finite number, got inf")]),
                       ({"low": 0, "high": float("-inf"), "num": 2},
                        [("g.high", "expected a finite number, got -inf")])):
        rd = _rd()
        spec._grid(rd, bad, "g")
        assert rd.problems == probs  # one problem: the reversed-bounds check needs two finite ends


# -- _lookup, _parameter, _unit ------------------------------------------------------------------

DOCS = {"system": {"vehicle": {"mass": 11.5, "body": {"damping": [1.0, 2.0]}}},
        "scenario": {"kp": [1.0, 2.0, 3.0], "mode": "pd", "gains": {"kp": [[1, 2], [3, 4]]}, "gain": "2*3"}}


def test_lookup():
    rd = _rd()
    assert spec._lookup(rd, DOCS, "scenario.kp[1]", "f") == 2.0
    assert spec._lookup(rd, DOCS, "system.vehicle.mass", "f") == 11.5 and rd.problems == []
    assert spec._lookup(rd, DOCS, "scenario.kq", "f") is spec._MISSING
    assert spec._lookup(rd, DOCS, "vehicle.mass", "g") is spec._MISSING
    assert rd.problems == [
        ("f", "unknown path: 'scenario.kq': the file has no key 'kq' (it has: kp, mode, gains, gain)"),
        ("g", "unknown path: 'vehicle.mass': must start with system. or scenario. (the file it changes)")]


def _par(obj, *earlier):
    rd = _rd(*earlier)
    return spec._parameter(rd, obj, "p", DOCS), rd.problems[len(earlier):]


U = Distribution("uniform", 1.0, 2.0)
KINDS = "expected exactly one of values, grid, distribution, got "
PKEYS = "['distribution', 'grid', 'name', 'path', 'scale', 'unit', 'values']"


@pytest.mark.parametrize("obj,value,problems", [
    ({"path": "scenario.kp[2]", "values": [1, "x"]}, Parameter("kp_2", ("scenario.kp[2]",), False, (1, "x")), []),
    ({"path": "scenario.gains.kp[1][0]", "values": [1]}, Parameter("kp_1_0", ("scenario.gains.kp[1][0]",), False, (1,)),
     []),
    ({"path": "system.vehicle.mass", "grid": {"low": 1, "high": 2, "num": 2}, "unit": "kg"},
     Parameter("mass", ("system.vehicle.mass",), False, (1.0, 2.0), unit="kg"), []),
    ({"path": ["scenario.kp[0]", "scenario.kp[1]"], "name": "k", "scale": True, "values": ["1/2", 2]},
     Parameter("k", ("scenario.kp[0]", "scenario.kp[1]"), True, (0.5, 2.0)), []),
    ({"path": "scenario.gain", "scale": True, "values": [2]}, Parameter("gain", ("scenario.gain",), True, (2.0,)), []),
    ({"path": "scenario.mode", "values": ["pd", "pid"]}, Parameter("mode", ("scenario.mode",), False, ("pd", "pid")),
     []),
    ({"path": "scenario.kp[0]", "distribution": {"type": "uniform", "low": 1, "high": 2}, "unit": "x" * 32},
     Parameter("kp_0", ("scenario.kp[0]",), False, None, U, "x" * 32), []),
    ([1], None, [("p", f"expected a mapping with keys {PKEYS}, got list")]),
    ({"values": [1]}, None, [("p.path", "missing required key")]),
    ({"path": "scenario.kp[0]"}, None, [("p", KINDS + "none")]),
    ({"path": "scenario.kp[0]", "values": [1], "grid": {}}, None, [("p", KINDS + "values, grid")]),
    ({"path": "scenario.kp[0]", "grid": {}, "distribution": {}}, None, [("p", KINDS + "grid, distribution")]),
    ({"path": "scenario.kq", "values": [1]}, None,
     [("p.path", "unknown path: 'scenario.kq': the file has no key 'kq' (it has: kp, mode, gains, gain)")]),
    ({"path": ["scenario.kp[0]", "scenario.kp[7]"], "values": [1]}, None,
     [("p.path[1]", "unknown path: 'scenario.kp[7]': kp has 3 items, no [7]")]),
    ({"path": ["scenario.kq", "scenario.gains", "scenario.kp[0]", "scenario.kp[9]"], "values": [1]}, None,
     [("p.path[0]", "unknown path: 'scenario.kq': the file has no key 'kq' (it has: kp, mode, gains, gain)"),
      ("p.path[1]", "'scenario.gains' is a mapping, not a value; name one number (a list item as [i])"),
      ("p.path[3]", "unknown path: 'scenario.kp[9]': kp has 3 items, no [9]")]),
    ({"path": ["scenario.mode", "scenario.gains", "scenario.gain", "scenario.mode"], "scale": True, "values": [1]}, None,
     [("p.path[0]", "scale: true needs a number at 'scenario.mode' in the base file, it has 'pd'"),
      ("p.path[1]", "'scenario.gains' is a mapping, not a value; name one number (a list item as [i])"),
      ("p.path[3]", "scale: true needs a number at 'scenario.mode' in the base file, it has 'pd'")]),
    ({"path": ["scenario.kp[0]", "system.vehicle.mass"], "values": [1]},
     Parameter("kp_0", ("scenario.kp[0]", "system.vehicle.mass"), False, (1,)), []),
    ({"path": "scenario.gains", "values": [1]}, None,
     [("p.path", "'scenario.gains' is a mapping, not a value; name one number (a list item as [i])")]),
    ({"path": ["scenario.kp[0]", "scenario.gains.kp"], "values": [1]}, None,
     [("p.path[1]", "'scenario.gains.kp' is a list, not a value; name one number (a list item as [i])")]),
    ({"path": "scenario.mode", "scale": True, "values": [1]}, None,
     [("p.path", "scale: true needs a number at 'scenario.mode' in the base file, it has 'pd'")]),
    ({"path": "scenario.kp[0]", "scale": "yes", "values": [1]}, Parameter("kp_0", ("scenario.kp[0]",), False, (1,)),
     [("p.scale", "expected true or false, got 'yes'")]),
    ({"path": [], "values": [1]}, None, [("p.path", "expected a path or a list of paths")]),
    ({"path": "scenario.kp[0]", "name": "a b", "values": [1]}, None,
     [("p.name", f"a parameter's name must be {RULE}; got 'a b'")]),
    ({"path": "system.vehicle.body.damping[0]", "name": "run", "values": [1]}, None,
     [("p.name", "a parameter's name 'run' is a column of the results table already (choose another)")]),
    ({"path": "scenario.kp[0]", "values": 3}, None, [("p.values", "expected a non-empty list, got 3")]),
    ({"path": "scenario.kp[0]", "values": []}, None, [("p.values", "expected a non-empty list, got []")]),
    ({"path": "scenario.kp[0]", "scale": True, "values": [1, "b"]},
     Parameter("kp_0", ("scenario.kp[0]",), True, (1.0, float("nan"))),
     [("p.values[1]", "expected a number (or an expression like 'pi/2'), got 'b'")]),
    ({"path": "scenario.kp[0]", "grid": {"low": 1, "high": 1, "num": 2}}, None,
     [("p.grid.high", "must be greater than low (1); got 1 (bounds reversed or equal)")]),
    ({"path": "scenario.kp[0]", "distribution": {"type": "normal", "mean": 1, "std": 0}}, None,
     [("p.distribution.std", "expected a positive spread, got 0")]),
    ({"path": "scenario.kp[0]", "values": [1], "unit": ["kg"]}, None,
     [("p.unit", "expected a short unit string such as 'kg' or 'N m/rad', got ['kg']")]),
    ({"path": "scenario.kp[0]", "values": [1], "unit": "x" * 33}, None,
     [("p.unit", f"expected a short unit string such as 'kg' or 'N m/rad', got {'x' * 33!r}")]),
    ({"path": "scenario.kp[0]", "values": [1], "unit": "k\ng"}, None,
     [("p.unit", "expected a short unit string such as 'kg' or 'N m/rad', got 'k\\ng'")]),
    ({"path": "scenario.kp[0]", "scale": True, "values": [1], "unit": "kg"}, None,
     [("p.unit", "a scale factor has no unit (scale: true multiplies the base values)")]),
])
def test_parameter(obj, value, problems):
    got, probs = _par(obj)
    assert probs == problems
    if value is not None and value.values is not None and any(v != v for v in value.values if isinstance(v, float)):
        assert got.values[0] == value.values[0] and np.isnan(got.values[1])  # nan is not equal to itself
        assert (got.name, got.paths, got.scale, got.distribution, got.unit) == \
               (value.name, value.paths, value.scale, value.distribution, value.unit)
    else:
        assert got == value


def test_parameter_default_name_that_is_not_valid_says_where_it_came_from():
    got, probs = _par({"path": "scenario.kp[0]", "values": [1]}, ("x", "earlier"))
    assert got == Parameter("kp_0", ("scenario.kp[0]",), False, (1,))  # an earlier problem elsewhere: still read
    docs = {"system": {}, "scenario": {"-k": 1.0}}
    rd = _rd()
    assert spec._parameter(rd, {"path": "scenario.-k", "values": [1]}, "p", docs) is None
    assert rd.problems == [("p.name", f"a parameter's name (default: the path's last key) must be {RULE}; got '-k'")]


@pytest.mark.parametrize("m,value,problems", [
    ({}, "", []),
    ({"unit": "rad"}, "rad", []),
    ({"unit": "y" * 32}, "y" * 32, []),
    ({"unit": "y" * 33}, "", [("m.unit", f"expected a short unit string such as 'rad' or 'N', got {'y' * 33!r}")]),
    ({"unit": "a\nb"}, "", [("m.unit", "expected a short unit string such as 'rad' or 'N', got 'a\\nb'")]),
    ({"unit": 3}, "", [("m.unit", "expected a short unit string such as 'rad' or 'N', got 3")]),
])
def test_unit(m, value, problems):
    rd = _rd()
    assert spec._unit(rd, m, "m") == value and rd.problems == problems


# -- _metric -------------------------------------------------------------------------------------

COLS = {"time", "vehicle.p_1", "vehicle.p_3"}
SUMMARY = {"vehicle_tracking": {"x": {"rms": 0.5, "max": 1}}, "depth_hold": {"max_error": 2},
           "induced_motion": [{"peak": 1.0}], "reactions": None, "thrust": {"flag": True, "name": "t"},
           "time": {"stop": 0.2}}
MKEYS = "['expr', 'summary', 'unit', 'window']"
ONE = ("expected exactly one of summary (a path into the run's summary) or expr (an expression over recorded "
       "signals)")


def _met(name, obj, columns=COLS):
    rd = _rd()
    return spec._metric(rd, name, obj, "metrics.m", columns, SUMMARY), rd.problems


@pytest.mark.parametrize("name,obj,value,problems", [
    ("m", {"summary": "vehicle_tracking.x.rms"}, Metric("m", summary="vehicle_tracking.x.rms"), []),
    ("m", {"summary": "depth_hold.max_error", "window": [0, 1], "unit": "m"},
     Metric("m", summary="depth_hold.max_error", window=(0.0, 1.0), unit="m"), []),
    ("m", {"expr": "max(vehicle.p_3) - time", "unit": "m"}, Metric("m", expr="max(vehicle.p_3) - time", unit="m"), []),
    ("m", {"expr": "rms(vehicle.p_1)", "window": [0.1, 0.2]}, Metric("m", expr="rms(vehicle.p_1)", window=(0.1, 0.2)),
     []),
    ("m", {"expr": "rms(vehicle.p_1)", "unit": 5}, Metric("m", expr="rms(vehicle.p_1)"),
     [("metrics.m.unit", "expected a short unit string such as 'rad' or 'N', got 5")]),
    ("m", {"summary": "time.stop", "unit": 5}, Metric("m", summary="time.stop"),
     [("metrics.m.unit", "expected a short unit string such as 'rad' or 'N', got 5")]),
    ("a b", {"summary": "time.stop"}, None, [("metrics.m", f"a metric's name must be {RULE}; got 'a b'")]),
    ("status", {"summary": "time.stop"}, None,
     [("metrics.m", "a metric's name 'status' is a column of the results table already (choose another)")]),
    ("m", "time.stop", None, [("metrics.m", f"expected a mapping with keys {MKEYS}, got str")]),
    ("m", {"summary": "time.stop", "colour": 1}, Metric("m", summary="time.stop"),
     [("metrics.m.colour", f"unknown key; expected one of {MKEYS}")]),
    ("m", {}, None, [("metrics.m", ONE)]),
    ("m", {"summary": "time.stop", "expr": "max(time)"}, None, [("metrics.m", ONE)]),
    ("m", {"expr": "max(time)", "window": [1, 0]}, Metric("m", expr="max(time)"),
     [("metrics.m.window", "the window's end (0 s) must be after its start (1 s)")]),
    ("m", {"expr": "open(time)"}, None, [("metrics.m.expr", "'open' is not a known function (known: abs, sqrt, exp, log, sin, cos, "
                                                   "degrees, max, min, mean, rms, std, sum, ptp, first, last, "
                                                   "percentile, norm, maximum, minimum)")]),
    ("m", {"expr": "max(vehicle.p_9) + min(arm.q)"}, None,
     [("metrics.m.expr", "unknown signal(s) arm.q, vehicle.p_9; a run records: time, vehicle.p_1, vehicle.p_3")]),
    ("m", {"summary": 3}, None,
     [("metrics.m.summary", "unknown metric: expected a path like 'vehicle_tracking.x.rms', got 3")]),
    ("m", {"summary": "tracking.x"}, None,
     [("metrics.m.summary", "unknown metric: 'tracking.x': unknown summary quantity 'tracking'; expected one of "
                            "vehicle_tracking, joint_tracking, induced_motion, passive_excursion, reactions, thrust, "
                            "allocation, depth_hold, time")]),
    ("m", {"summary": "vehicle_tracking.y.rms"}, None,
     [("metrics.m.summary", "unknown metric: 'vehicle_tracking.y.rms': vehicle_tracking has no key 'y' (it has: x)")]),
    ("m", {"summary": "vehicle_tracking.x"}, None,
     [("metrics.m.summary", "unknown metric: 'vehicle_tracking.x' is a mapping of the summary with keys rms, max; "
                            "name one number")]),
    ("m", {"summary": "induced_motion"}, None,
     [("metrics.m.summary", "unknown metric: 'induced_motion' is a list of the summary; name one number")]),
    ("m", {"summary": "reactions"}, None,
     [("metrics.m.summary", "unknown metric: 'reactions': this scenario's summary has no such quantity (it is None)")]),
    ("m", {"summary": "thrust.flag"}, None,
     [("metrics.m.summary", "unknown metric: 'thrust.flag' is True, not a number")]),
    ("m", {"summary": "thrust.name"}, None,
     [("metrics.m.summary", "unknown metric: 'thrust.name' is 't', not a number")]),
    ("m", {"summary": "induced_motion[0].peak"}, Metric("m", summary="induced_motion[0].peak"), []),
])
def test_metric(name, obj, value, problems):
    got, probs = _met(name, obj)
    assert (got, probs) == (value, problems)
    if got is not None:
        assert type(got.name) is str


@pytest.mark.parametrize("n,more", [(40, ""), (41, " ...")])
def test_metric_lists_at_most_40_signals(n, more):
    cols = {f"s{i:02d}" for i in range(n)}
    got, probs = _met("m", {"expr": "max(q)"}, cols)
    assert got is None
    assert probs == [("metrics.m.expr", "unknown signal(s) q; a run records: "
                      + ", ".join(f"s{i:02d}" for i in range(40)) + more)]


# -- _size ---------------------------------------------------------------------------------------------

def _grids(*counts):
    return [Parameter(f"g{i}", ("scenario.x",), False, tuple(range(c))) for i, c in enumerate(counts)] + \
           [Parameter("d", ("scenario.y",), False, None, U)]


MAXR = "a study has at most 10000"


@pytest.mark.parametrize("counts,samples,per,n,problems", [
    ((3, 2), 1, 1, 6, []),
    ((), 1, 1, 1, []),
    ((100,), 25, 4, 10_000, []),
    ((), 10_001, 1, 10_001, [("sampling.samples", f"10001 samples make 1e+04 runs; {MAXR}")]),
    ((), 2000, 6, 12_000,
     [("sampling.samples", f"2000 samples x 6 (Saltelli's design: d + 2 runs a sample) make 1.2e+04 runs; {MAXR}")]),
    ((100,), 200, 1, 20_000, [("sampling.samples", f"200 samples x 100 grid/list points make 2e+04 runs; {MAXR}")]),
    ((10_000,), 2, 1, 20_000, [("sampling.samples", f"2 samples x 10000 grid/list points make 2e+04 runs; {MAXR}")]),
    ((200, 100), 1, 1, 20_000, [("parameters", f"the grids and lists make 200 x 100 = 2e+04 runs; {MAXR}")]),
    ((200, 100), 2, 1, 40_000,
     [("parameters", f"the grids and lists make 200 x 100 = 2e+04 runs (x 2 samples: 4e+04); {MAXR}")]),
    ((5000,), 1, 3, 15_000,
     [("parameters", f"the grids and lists make 5000 = 5000 runs (x 3 samples: 1.5e+04); {MAXR}")]),
    ((2,), 1, 10_000, 20_000,
     [("parameters", f"the grids and lists make 2 = 2 runs (x 10000 samples: 2e+04); {MAXR}")]),
    ((2,), 1, 10_001, 20_002, [("sampling.samples", "1 samples x 10001 (Saltelli's design: d + 2 runs a sample) x 2 "
                                                      f"grid/list points make 2e+04 runs; {MAXR}")]),
    ((), 5001, 2, 10_002,
     [("sampling.samples", f"5001 samples x 2 (Saltelli's design: d + 2 runs a sample) make 1e+04 runs; {MAXR}")]),
    ((2,), 10_000, 1, 20_000,
     [("sampling.samples", f"10000 samples x 2 grid/list points make 2e+04 runs; {MAXR}")]),
])
def test_size(counts, samples, per, n, problems):
    rd = _rd()
    assert spec._size(rd, _grids(*counts), samples, per) == n and rd.problems == problems


# -- _base_summary ----------------------------------------------------------------------------------------

@pytest.mark.parametrize("start,stop,interval,samples", [
    (0.0, 0.2, 0.01, 21), (0.0, 0.01, 0.03, 2), (0.0, 100.0, 0.01, 2001), (0.0, 0.3, 0.1, 4), (0.0, 20.0, 0.01, 2001),
    (0.0, 19.99, 0.01, 2000), (0.5, 0.7, 0.01, 21)])
def test_base_summary_spans_the_scenario(start, stop, interval, samples):
    from uvmms.study import resolve
    from uvmms_cosim.scenario_run import default_signals

    sc_doc = yaml.safe_load(Path(SC65).read_text())
    sys_doc = yaml.safe_load((Path(SC65).parent / sc_doc["system"]).read_text())
    sc_doc = dict(sc_doc, start_time=start, stop_time=stop, record={"interval": interval})
    with resolve.scenario_of(sys_doc, sc_doc, Path(SC65)) as sc:
        cols, summary = spec._base_summary(sc)
        assert cols == {"time", *default_signals(sc, sc.vehicle_controller.enabled)} and "vehicle.p_3" in cols
    assert (summary["time"]["start"], summary["time"]["stop"], summary["time"]["samples"]) == (start, stop, samples)
    assert summary["depth_hold"]["max_error"] == 0.0  # a record of zeros


# -- read_study / load_study: whole files ------------------------------------------------------------------

def _doc(**over):
    doc = {"scenario": SC65, "stop_time": 0.2, "metrics": {"depth": {"summary": "depth_hold.max_error"}}}
    doc.update(over)
    return {k: v for k, v in doc.items() if v is not None}


def _read(doc, source="dir/s.yaml"):
    return spec.read_study(doc, source, Path(ROOT))


def _problems(doc):
    with pytest.raises(StudyFileError) as ei:
        _read(doc)
    assert str(ei.value).splitlines() == [f"dir/s.yaml: {f}: {m}" for f, m in ei.value.problems]
    return ei.value.problems


def test_a_minimal_study_has_the_documented_defaults():
    st = _read(_doc())
    assert (st.name, st.description, st.source, st.scenario_path, st.system_name) == \
           ("s", "", Path("dir/s.yaml"), Path(SC65).resolve(), "paper_uvmms.yaml")
    assert (st.approach, st.algorithm, st.corrections, st.keep_runs, st.timeout) == \
           ("intermediate", "predictor-corrector", 1, False, 3600.0)
    assert (st.parameters, st.method, st.samples, st.seed, st.sobol_indices) == ([], None, 1, 0, False)
    assert st.metrics == [Metric("depth", summary="depth_hold.max_error")]
    (run,) = st.runs
    assert run.params == {} and run.scenario["stop_time"] == 0.2 and run.scenario["step_size"] == 0.01


def test_the_top_level_settings_are_read():
    st = _read(_doc(name="n1", description="d", approach="monolithic", algorithm="jacobi", corrections=0,
                    keep_runs=True, timeout="60*2", step_size=0.005, format="uvmms-study/1",
                    parameters=[{"path": "scenario.vehicle_controller.kp[2]",
                                 "distribution": {"type": "uniform", "low": 1, "high": 2}}],
                    sampling={"method": "lhs", "samples": 3, "seed": 9}))
    assert (st.name, st.description, st.approach, st.algorithm, st.corrections, st.keep_runs, st.timeout) == \
           ("n1", "d", "coarse", "jacobi", 0, True, 120.0)
    assert (st.method, st.samples, st.seed, len(st.runs)) == ("lhs", 3, 9, 3)
    assert {r.scenario["step_size"] for r in st.runs} == {0.005}
    assert _read(_doc(approach="fmus")).approach == "intermediate"
    assert _read(_doc(approach="coarse")).approach == "coarse"


def test_sobol_runs_and_seed_paths():
    st = _read(_doc(parameters=[
        {"name": "a", "path": "scenario.vehicle_controller.kp[2]", "distribution": {"type": "uniform", "low": 1, "high": 2}},
        {"name": "b", "path": "scenario.vehicle_controller.kd[2]", "distribution": {"type": "normal", "mean": 5, "std": 1}}],
        sampling={"samples": 2, "sobol_indices": True}, seed_paths=["scenario.vehicle_controller.kp[0]"]))
    assert (st.method, st.samples, st.sobol_indices, len(st.runs)) == ("random", 2, True, 8)
    assert [r.scenario["vehicle_controller"]["kp"][0] for r in st.runs] == [spec.run_seed(0, i) for i in range(8)]


PATH = "scenario.vehicle_controller.kp[2]"
UNI = {"type": "uniform", "low": 1, "high": 2}


@pytest.mark.parametrize("over,problems", [
    ({"format": "uvmms-study/2"}, [("format", "expected 'uvmms-study/1', got 'uvmms-study/2'")]),
    ({"approach": "hybrid"}, [("approach", "expected one of 'intermediate', 'fmus', 'coarse', 'monolithic', got 'hybrid'")]),
    ({"corrections": -1}, [("corrections", "expected a whole number >= 0, got -1")]),
    ({"keep_runs": 1}, [("keep_runs", "expected true or false, got 1")]),
    ({"timeout": 0}, [("timeout", "expected a positive number, got 0.0")]),
    ({"stop_time": 0}, [("stop_time", "expected a positive number, got 0.0")]),
    ({"step_size": "a"}, [("step_size", "expected a number (or an expression like 'pi/2'), got 'a'")]),
    ({"set": [1]}, [("set", "expected a mapping of paths to values, got list")]),
    ({"seed_paths": "scenario.x"}, [("seed_paths", "expected a list of paths, got 'scenario.x'")]),
    ({"seed_paths": ["scenario.vehicle_controller.kp[0]", "scenario.nope"]},
     [("seed_paths[1]", "unknown path: 'scenario.nope': the file has no key 'nope' (it has: format, name, description, "
                        "system, start_time, stop_time, step_size, integration_step, initial_state, vehicle_controller, "
                        "vehicle_reference, definitions, ...)")]),
    ({"parameters": {"a": 1}}, [("parameters", "expected a list of parameters, got dict")]),
    ({"parameters": [{"name": "a", "path": PATH, "values": [1]}, {"name": "a", "path": PATH, "values": [2]}]},
     [("parameters[1].name", "'a' is already the name of another parameter")]),
    ({"parameters": [{"name": "a", "path": PATH, "distribution": UNI}, {"name": "b", "path": PATH, "distribution": UNI}]},
     [("sampling.samples", "parameter(s) a, b have a distribution: say how many samples to draw")]),
    ({"sampling": {"samples": 2}}, [("sampling", "no parameter has a distribution to sample (grids and lists are run in "
                                                 "full)")]),
    ({"sampling": {}}, [("sampling", "no parameter has a distribution to sample (grids and lists are run in full)")]),
    ({"sampling": {"sample": 2}}, [("sampling.sample", "unknown key; expected one of ['method', 'samples', 'seed', "
                                                       "'sobol_indices']"),
                                   ("sampling", "no parameter has a distribution to sample (grids and lists are run "
                                                "in full)")]),
    ({"parameters": [{"name": "a", "path": PATH, "distribution": UNI}],
      "sampling": {"samples": 0, "seed": -1, "sobol_indices": 1, "method": "x"}},
     [("sampling.method", "expected one of 'random', 'lhs', 'sobol', got 'x'"),
      ("sampling.samples", "expected a whole number >= 1, got 0"),
      ("sampling.seed", "expected a whole number >= 0, got -1"),
      ("sampling.sobol_indices", "expected true or false, got 1")]),
    ({"parameters": [{"name": "a", "path": PATH, "distribution": UNI}], "sampling": {"samples": 2, "sobol_indices": True}},
     [("sampling.sobol_indices", "Sobol indices need at least two parameters")]),
    ({"parameters": [{"name": "a", "path": PATH, "values": [1]}, {"name": "b", "path": PATH, "grid":
                     {"low": 0, "high": 1, "num": 2}}, {"name": "c", "path": PATH, "distribution": UNI}],
      "sampling": {"samples": 2, "sobol_indices": True}},
     [("sampling.sobol_indices", "Sobol indices need every parameter given by a distribution (grid or list: a, b)")]),
    ({"metrics": {}}, [("metrics", "expected a mapping of metric names to {summary: PATH} or {expr: EXPRESSION}")]),
    ({"metrics": {"a b": {"summary": "time.stop"}, 3: {"summary": "time.stop"}}},
     [("metrics['a b']", f"a metric's name must be {RULE}; got 'a b'"),
      ("metrics[3]", f"a metric's name must be {RULE}; got 3")]),
    ({"parameters": [{"name": "depth", "path": PATH, "values": [1]}]},
     [("metrics.depth", "'depth' is the name of a parameter already (both are columns of the table)")]),
    ({"name": "-x"}, [("name", f"the study's name must be {RULE}; got '-x'")]),
    ({"set": {"scenario.stop_time": -1}}, [("scenario", "the base scenario with the study's settings is invalid: "
                                                        f"{SC65}: stop_time: stop_time (-1 s) must be after start_time "
                                                        "(0 s)")]),
])
def test_bad_top_level_fields(over, problems):
    assert _problems(_doc(**over)) == problems


def test_a_study_file_named_badly_by_default():
    with pytest.raises(StudyFileError) as ei:
        _read(_doc(), source="dir/-s.yaml")
    assert ei.value.problems == [("name", f"the study's name (default: the file's stem) must be {RULE}; got '-s'")]


def test_too_many_runs_are_refused_before_the_design():
    probs = _problems(_doc(parameters=[{"name": "a", "path": PATH, "distribution": UNI},
                                       {"name": "b", "path": PATH, "distribution": UNI}],
                           sampling={"samples": 2501, "sobol_indices": True}))
    assert probs == [("sampling.samples", "2501 samples x 4 (Saltelli's design: d + 2 runs a sample) make 1e+04 runs; "
                                          "a study has at most 10000")]
    st = _read(_doc(parameters=[{"name": "a", "path": PATH, "distribution": UNI}], sampling={"samples": 5}))
    assert len(st.runs) == 5 and st.method == "random"


@pytest.mark.parametrize("over,problems", [
    ({"scenario": 3}, [("scenario", "expected the path of a scenario file, got 3")]),
    ({"scenario": "nope.yaml"}, "cannot be read"),
    ({"metrics": None}, [("metrics", "missing required key")]),
    ({"scenario": None}, [("scenario", "missing required key")]),
])
def test_the_base_scenario_must_be_readable(over, problems):
    probs = _problems(_doc(**over))
    if isinstance(problems, str):
        assert [f for f, _ in probs] == ["scenario"] and probs[0][1].startswith("'nope.yaml' cannot be read: ")
    else:
        assert probs == problems


def test_a_scenario_without_a_system(tmp_path):
    sc = tmp_path / "sc.yaml"
    sc.write_text("stop_time: 1\n")
    assert _problems(_doc(scenario=str(sc))) == [
        ("scenario", f"{str(sc)!r} cannot be read: {sc.resolve()}: system: expected the path of a system file")]
    with pytest.raises(StudyFileError) as ei:
        spec.read_study([1], "s.yaml", tmp_path)
    assert ei.value.problems == [("", "expected a mapping with keys ['algorithm', 'approach', 'corrections', "
                                      "'description', 'format', 'keep_runs', 'metrics', 'name', 'parameters', "
                                      "'sampling', 'scenario', 'seed_paths', 'set', 'step_size', 'stop_time', "
                                      "'timeout'], got list")]
    assert str(ei.value).startswith("s.yaml: expected a mapping with keys ['algorithm', ")  # the file, then the message


def test_load_study_resolves_the_scenario_from_the_file(tmp_path):
    p = tmp_path / "my_study.yaml"
    p.write_text(yaml.safe_dump(_doc(scenario=os.path.relpath(SC65, tmp_path))))
    st = spec.load_study(str(p))
    assert (st.name, st.source, st.scenario_path) == ("my_study", p, Path(SC65).resolve())
    p.write_text("scenario: [\n")
    with pytest.raises(StudyFileError) as ei:
        spec.load_study(p)
    assert str(ei.value).startswith(f"{p}: ")


def test_the_base_scenario_unreadable_or_without_its_system(tmp_path):
    assert _problems(_doc(scenario="nope.yaml")) == [
        ("scenario", f"'nope.yaml' cannot be read: {ROOT / 'nope.yaml'}: cannot read file: No such file or directory")]
    sc = tmp_path / "sc.yaml"
    sc.write_text("- 1\n")  # not a mapping
    assert _problems(_doc(scenario=str(sc))) == [
        ("scenario", f"{str(sc)!r} cannot be read: {sc.resolve()}: system: expected the path of a system file")]
    sc.write_text("format: uvmms-scenario/1\nsystem: nope_sys.yaml\nstop_time: 1\n")
    assert _problems(_doc(scenario=str(sc))) == [
        ("scenario", f"{str(sc)!r} cannot be read: {tmp_path.resolve() / 'nope_sys.yaml'}: cannot read file: "
                     "No such file or directory")]


def test_the_base_scenario_with_the_settings_shows_up_to_five_of_its_problems():
    bad = {"scenario.stop_time": -1, "scenario.record.interval": -1, "scenario.step_size": -1,
           **{f"scenario.initial_state.vehicle.position[{i}]": "x" for i in range(3)}}
    head = f"the base scenario with the study's settings is invalid: {SC65}: "
    num = "expected a number (or an expression like 'pi/2'), got 'x'"
    assert _problems(_doc(set=bad)) == [
        ("scenario", head + "step_size: expected a positive number, got -1.0"),
        ("scenario", head + "stop_time: stop_time (-1 s) must be after start_time (0 s)"),
        ("scenario", head + "record.interval: expected a positive number, got -1.0"),
        ("scenario", head + f"initial_state.vehicle.position[0]: {num}"),
        ("scenario", head + f"initial_state.vehicle.position[1]: {num}")]


def test_metrics_are_checked_against_a_valid_base_run_only():
    """Another field's problem: no nominal run, so the metrics are not checked (their
    problems would be guesses); the algorithm's choices are the master's."""
    assert _problems(_doc(algorithm="x", metrics={"m": {"summary": "nope.x"}})) == [
        ("algorithm", "expected one of 'jacobi', 'gauss-seidel', 'predictor-corrector', got 'x'")]
    assert _read(_doc(description=12)).description == "12"


def test_the_largest_design_is_run_and_one_more_is_refused_before_anything_else(monkeypatch):
    monkeypatch.setattr(spec, "MAX_RUNS", 6)
    grid = [{"name": "a", "path": PATH, "grid": {"low": 1, "high": 3, "num": 3}},
            {"name": "b", "path": "scenario.vehicle_controller.kd[2]", "values": [1, 2]}]
    assert len(_read(_doc(parameters=grid)).runs) == 6
    monkeypatch.setattr(spec, "MAX_RUNS", 5)
    assert _problems(_doc(parameters=grid, metrics={})) == [
        ("parameters", "the grids and lists make 3 x 2 = 6 runs; a study has at most 5")]  # metrics not read


def test_the_design_size_counts_saltelli_only_for_sobol_and_samples_only_when_given(monkeypatch):
    monkeypatch.setattr(spec, "MAX_RUNS", 6)
    st = _read(_doc(parameters=[{"name": "a", "path": PATH, "distribution": UNI}], sampling={"samples": 6}))
    assert len(st.runs) == 6  # 6 samples, not 6 x (d + 2)
    grid = {"name": "g", "path": "scenario.vehicle_controller.kd[2]", "grid": {"low": 1, "high": 6, "num": 6}}
    assert _problems(_doc(parameters=[grid, {"name": "a", "path": PATH, "distribution": UNI}])) == [
        ("sampling.samples", "parameter(s) a have a distribution: say how many samples to draw")]  # not also a size
    g3 = [{"name": f"g{i}", "path": f"scenario.vehicle_controller.kd[{i}]", "values": [1, 2, 3]} for i in range(2)]
    assert _problems(_doc(parameters=g3 + [{"name": "a", "path": PATH, "distribution": UNI}])) == [
        ("sampling.samples", "parameter(s) a have a distribution: say how many samples to draw"),
        ("parameters", "the grids and lists make 3 x 3 = 9 runs; a study has at most 6")]  # counted as one sample
    assert _problems(_doc(parameters=g3[:1], sampling={"samples": 3})) == [  # and the 3 runs are not x 3
        ("sampling", "no parameter has a distribution to sample (grids and lists are run in full)")]
    assert _problems(_doc(sampling={"sobol_indices": True})) == [
        ("sampling", "no parameter has a distribution to sample (grids and lists are run in full)")]


def test_a_system_refused_with_the_settings_is_named_as_the_base_system():
    """The nominal system is written to a temporary folder under the base file's own name."""
    import re

    (prob,) = _problems(_doc(set={"system.vehicle.body.mass": -1}))
    tmp = r"/\S+/uvmms-study-\w+/paper_uvmms\.yaml"
    assert prob[0] == "scenario" and re.fullmatch(
        re.escape(f"the base scenario with the study's settings is invalid: {SC65}: system: system file '")
        + tmp + re.escape("' is invalid (1 problem(s)): ") + tmp
        + re.escape(": vehicle.body.mass: expected a positive number, got -1.0"), prob[1]), prob
