"""The scenario file's ``flow`` keys: bad input is refused with one line naming the file, the
field and what was expected (read through the real scenario reader)."""
import copy
from pathlib import Path

import numpy as np
import pytest
import yaml

from uvmms_control.scenario_reader import parse_scenario
from uvmms_control.scenario_spec import ScenarioFileError

ROOT = Path(__file__).resolve().parents[1]
SRC = str(ROOT / "scenarios" / "flow_case.yaml")
WAVE = {"type": "regular_wave", "height": 1.0, "period": 7.0}
SEA = {"type": "irregular_sea", "spectrum": "jonswap", "significant_height": 1.0, "peak_period": 7.0, "seed": 1}


@pytest.fixture(scope="module")
def base():
    d = yaml.safe_load((ROOT / "scenarios" / "bluerov2_station_keeping.yaml").read_text())
    d.pop("current")
    d["flow"] = {"water_depth": 30.0, "parts": [copy.deepcopy(WAVE)]}
    return d


def with_flow(base, **flow):
    d = copy.deepcopy(base)
    d["flow"].update(flow)
    return d


CASES = [  # (flow keys, field, words the message must hold)
    (dict(water_depth=-3), "flow.water_depth", "positive number (m) or 'deep'"),
    (dict(water_depth="shallow"), "flow.water_depth", "or 'deep'"),
    (dict(stretching="delta"), "flow.stretching", "['wheeler', 'none']"),
    (dict(convective="yes"), "flow.convective", "true or false"),
    (dict(surface="x"), "flow.surface", "expected a number"),
    (dict(parts=[]), "flow.parts", "one or more parts"),
    (dict(parts=[{"type": "tsunami"}]), "flow.parts[0].type", "'regular_wave'"),
    (dict(parts=[dict(WAVE, colour=1)]), "flow.parts[0].colour", "unknown key"),
    (dict(parts=[{"type": "regular_wave", "period": 7.0}]), "flow.parts[0].height", "missing required key"),
    (dict(parts=[dict(WAVE, height=-1)]), "flow.parts[0].height", "positive number"),
    (dict(parts=[dict(WAVE, period=0)]), "flow.parts[0].period", "positive number"),
    (dict(parts=[dict(WAVE, height=12.0, period=3.0)]), "flow.parts[0].height", "breaking wave: H/L"),
    (dict(water_depth=4.0, parts=[dict(WAVE, height=3.5, period=12.0)]), "flow.parts[0].height", "H/h"),
    (dict(water_depth=5.0, parts=[dict(WAVE, height=1.0, period=14.0)]), "flow.parts[0].height", "Ursell number"),
    (dict(parts=[dict(WAVE, direction="north")]), "flow.parts[0].direction", "expected a number"),
    (dict(parts=[{"type": "profile", "depths": [-1.0, 10.0], "velocity": [[0.2, 0], [0.1, 0]]}]),
     "flow.parts[0].depths[0]", "above the surface"),
    (dict(parts=[{"type": "profile", "depths": [0.0, 35.0], "velocity": [[0.2, 0], [0.1, 0]]}]),
     "flow.parts[0].depths[1]", "below the seabed (water_depth 30 m)"),
    (dict(parts=[{"type": "profile", "depths": [5.0, 5.0], "velocity": [[0.2, 0], [0.1, 0]]}]),
     "flow.parts[0].depths[1]", "increase strictly"),
    (dict(parts=[{"type": "profile", "depths": [0.0, 5.0], "velocity": [[0.2, 0]]}]),
     "flow.parts[0].velocity", "list of 2 velocities"),
    (dict(parts=[{"type": "profile", "depths": [0.0, 5.0], "velocity": [[0.2, 0, 0.1], [0.1, 0]]}]),
     "flow.parts[0].velocity[0][2]", "horizontal"),
    (dict(water_depth="deep", parts=[{"type": "power_law", "velocity": [0.3, 0]}]),
     "flow.parts[0].type", "finite water_depth"),
    (dict(parts=[{"type": "power_law", "velocity": [0.3, 0], "exponent": 0}]), "flow.parts[0].exponent", "positive"),
    (dict(parts=[{"type": "power_law", "velocity": [0.3, 0], "reference_depth": 30.0}]),
     "flow.parts[0].reference_depth", "in [0, 30) m"),
    (dict(parts=[{"type": "uniform", "current": {"type": "constant", "velocity": [0.1, 0]}}]),
     "flow.parts[0].current.velocity", "list of 3 numbers"),
    (dict(parts=[dict(SEA, significant_height=0.0)]), "flow.parts[0].significant_height", "no energy"),
    (dict(parts=[dict(SEA, spectrum="bretschneider")]), "flow.parts[0].spectrum", "'pierson_moskowitz'"),
    (dict(parts=[dict(SEA, gamma=9.0)]), "flow.parts[0].gamma", "[1, 7]"),
    (dict(parts=[dict(SEA, spectrum="pierson_moskowitz", gamma=2.0)]), "flow.parts[0].gamma", "no peak enhancement"),
    (dict(parts=[dict(SEA, seed=-1)]), "flow.parts[0].seed", "32 bits"),
    (dict(parts=[dict(SEA, components=0)]), "flow.parts[0].components", "[1, 5000]"),
    (dict(parts=[dict(SEA, frequency_range=[3.0, 1.0])]), "flow.parts[0].frequency_range", "omega_min < omega_max"),
    (dict(parts=[dict(SEA, frequency_range=[3.0, 6.0])]), "flow.parts[0].frequency_range", "of the spectrum's energy"),
    (dict(parts=[dict(SEA, significant_height=4.0, peak_period=4.0)]), "flow.parts[0].significant_height", "steeper"),
    (dict(water_depth=3.0, parts=[dict(SEA, significant_height=2.5, peak_period=7.0)]),
     "flow.parts[0].significant_height", "H/h"),
    (dict(parts=[dict(SEA, spreading=-2)]), "flow.parts[0].spreading", "non-negative"),
]


@pytest.mark.parametrize("z,words", [(-1.0, "1 m above the still-water level"), (31.0, "below the seabed")])
def test_the_vehicle_starts_in_the_water(base, z, words):
    d = copy.deepcopy(base)
    d["initial_state"]["vehicle"]["position"] = [0, 0, z]
    with pytest.raises(ScenarioFileError) as exc:
        parse_scenario(d, SRC)
    hit = [ln for ln in str(exc.value).splitlines() if ln.startswith(f"{SRC}: initial_state.vehicle.position: ")]
    assert hit and words in hit[0], str(exc.value)


@pytest.mark.parametrize("keys,field,words", CASES, ids=[f"{c[1]}:{c[2][:18]}" for c in CASES])
def test_bad_flow_is_one_line_naming_file_and_field(base, keys, field, words):
    with pytest.raises(ScenarioFileError) as exc:
        parse_scenario(with_flow(base, **keys), SRC)
    lines = str(exc.value).splitlines()
    hit = [ln for ln in lines if ln.startswith(f"{SRC}: {field}: ")]
    assert hit, lines
    assert words in hit[0], hit[0]


def test_current_and_flow_together_refused(base):
    d = copy.deepcopy(base)
    d["current"] = {"type": "constant", "velocity": [0.1, 0, 0]}
    with pytest.raises(ScenarioFileError, match=r"flow_case\.yaml: flow: a scenario has either 'current' or 'flow'"):
        parse_scenario(d, SRC)


def test_a_table_current_in_the_flow_keeps_the_grid_rule(base):
    cur = {"type": "table", "times": [0.0, 1.005], "velocity": [[0, 0, 0], [0.1, 0, 0]]}
    d = with_flow(base, parts=[{"type": "uniform", "current": cur}])
    with pytest.raises(ScenarioFileError, match=r"flow\.parts\[0\]\.current\.times\[1\]: window edge"):
        parse_scenario(d, SRC)


def test_a_good_flow_reads_and_writes_back(base):
    parts = [{"type": "uniform", "current": {"type": "constant", "velocity": [0.05, 0, 0]}},
             {"type": "power_law", "velocity": [0.3, 0.1], "exponent": "1/7"}, dict(SEA, direction="pi/4")]
    sc = parse_scenario(with_flow(base, parts=parts), SRC)
    spec = sc.flow.to_dict()
    assert spec["parts"][1]["exponent"] == pytest.approx(1 / 7, rel=1e-15)
    from uvmms_environment.flow_spec import make_flow
    again = make_flow(spec, gravity=sc.model.gravity)
    assert (again.waves.phase == sc.flow.waves.phase).all() and len(again.waves) == 200


def test_a_flow_of_one_uniform_current_runs_as_the_current_bit_for_bit():
    """bluerov2_station_keeping's Gauss-Markov current written as flow.parts[0] (uniform): the
    monolithic run (the flow evaluated per body at every control step) equals the run with
    ``current`` exactly (measured: 0 over 0.5 s)."""
    from uvmms_control import run_monolithic

    d = yaml.safe_load((ROOT / "scenarios" / "bluerov2_station_keeping.yaml").read_text())
    d["stop_time"] = 0.5
    a = parse_scenario(copy.deepcopy(d), SRC)
    d["flow"] = {"water_depth": "deep", "parts": [{"type": "uniform", "current": d.pop("current")}]}
    b = parse_scenario(d, SRC)
    assert b.current is None and b.flow is not None
    ra, rb = run_monolithic(a), run_monolithic(b)
    assert np.array_equal(ra.x, rb.x) and np.max(np.abs(ra.x[-1, :3] - ra.x[0, :3])) > 1e-5
