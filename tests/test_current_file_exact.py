"""The current section's reader (uvmms_physics.current.make_current, docs/scenario-file.md
``current``): every bad value gives exactly its problems, (field path, message), compared
for equality as the other readers' tables do (test_scenario_file_exact.py), so a message
that loses its field, its expectation or the value it got, or a second problem for one
cause, fails; and the edges that are valid (equal bounds, a mean on a bound, one row, the
defaults) read as documented."""
import numpy as np
import pytest

from uvmms_physics.current import CurrentSpecError, make_current

TYPES = "['constant', 'table', 'gauss_markov']"
GM = {"type": "gauss_markov", "std": 0.05, "mu": 0.5, "seed": 3}
NUM = "expected a number (or an expression like 'pi/2'), got"
SEED = "expected a non-negative integer up to 2147483647 (the current FMU's seed is an FMI Integer, 32 bits), got"
CASES = [
    (5, [("current", f"expected a mapping with 'type' one of {TYPES}, got 5")]),
    ({"type": "wave"}, [("current.type", f"expected a mapping with 'type' one of {TYPES}, got 'wave'")]),
    ({"velocity": [0, 0, 0]}, [("current.type", f"expected a mapping with 'type' one of {TYPES}, got None")]),
    ({"type": "constant", "velocity": [1, 2]}, [("current.velocity", "expected a list of 3 numbers, got a list of 2")]),
    ({"type": "table", "times": 3, "velocity": []}, [("current.times", "expected a list of one or more times (s), got 3")]),
    ({"type": "table", "times": [], "velocity": []},
     [("current.times", "expected a list of one or more times (s), got []")]),
    ({"type": "table", "times": [0, 1], "velocity": 7},
     [("current.velocity", "expected a list of 2 velocities [vx, vy, vz] (one per time), got 7")]),
    ({"type": "table", "times": [0, 1], "velocity": [[0, 0, 0]]},
     [("current.velocity", "expected a list of 2 velocities [vx, vy, vz] (one per time), got 1")]),
    ({"type": "table", "times": [0, "x"], "velocity": [[0, 0, 0], [1, 1, 1]]}, [("current.times[1]", f"{NUM} 'x'")]),
    ({"type": "table", "times": [0, 1], "velocity": [[0, 0, 0], [1, 1]]},
     [("current.velocity[1]", "expected a list of 3 numbers, got a list of 2")]),
    ({"type": "table", "times": [0, 2, 1], "velocity": [[0, 0, 0]] * 3},
     [("current.times[2]", "times must increase strictly, got 1 s after 2 s")]),
    ({**GM, "seed": -1}, [("current.seed", f"{SEED} -1")]),
    ({**GM, "seed": True}, [("current.seed", f"{SEED} True")]),
    ({**GM, "seed": 2 ** 31}, [("current.seed", f"{SEED} 2147483648")]),
    ({**GM, "initial": "zero"},
     [("current.initial", "expected 'mean', 'stationary' or a velocity [vx, vy, vz], got 'zero'")]),
    ({**GM, "initial": [1, 2]}, [("current.initial", "expected a list of 3 numbers, got a list of 2")]),
    ({**GM, "min": [0, 0], "max": 1}, [("current.min", "expected a list of 3 numbers, got a list of 2")]),
    ({**GM, "max": [1, 2]}, [("current.max", "expected a list of 3 numbers, got a list of 2")]),
    ({**GM, "mean": [0, 0]}, [("current.mean", "expected a list of 3 numbers, got a list of 2")]),
    ({**GM, "min": 0.2, "max": 0.1},
     [("current.min", "a lower bound exceeds its upper bound (min [0.2, 0.2, 0.2], max [0.1, 0.1, 0.1])")]),
    ({**GM, "mean": [0.5, 0, 0], "max": 0.4}, [("current.mean", "the mean [0.5, 0.0, 0.0] lies outside [min, max]")]),
    ({**GM, "mean": [-0.5, 0, 0], "min": -0.4}, [("current.mean", "the mean [-0.5, 0.0, 0.0] lies outside [min, max]")]),
    ({**GM, "initial": [0.5, 0, 0], "max": 0.4},
     [("current.initial", "the initial velocity [0.5, 0.0, 0.0] lies outside [min, max] "
                          "(min [-inf, -inf, -inf], max [0.4, 0.4, 0.4])")]),
    ({**GM, "initial": [0, 0, -0.3], "min": [-1, -1, -0.2]},
     [("current.initial", "the initial velocity [0.0, 0.0, -0.3] lies outside [min, max] "
                          "(min [-1.0, -1.0, -0.2], max [inf, inf, inf])")]),
    ({**GM, "std": -0.1}, [("current.std", "expected a non-negative number, got -0.1")]),
    ({**GM, "std": [0.1, -0.1, 0]}, [("current.std[1]", "expected a non-negative number, got -0.1")]),
    ({**GM, "mu": [0.1, 0, 1]}, [("current.mu[1]", "expected a positive number, got 0.0")]),
    ({**GM, "mu": "fast"}, [("current.mu", f"{NUM} 'fast'")]),
    ({**GM, "seed": -2, "mu": 0, "initial": "x"},
     [("current.seed", f"{SEED} -2"),
      ("current.initial", "expected 'mean', 'stationary' or a velocity [vx, vy, vz], got 'x'"),
      ("current.mu", "expected a positive number, got 0.0")]),
]


@pytest.mark.parametrize("spec,want", CASES, ids=[str(i) for i in range(len(CASES))])
def test_each_bad_current_gives_exactly_its_problems(spec, want):
    with pytest.raises(CurrentSpecError) as ei:
        make_current(spec)
    assert ei.value.problems == want


def test_the_field_paths_follow_the_section_path():
    with pytest.raises(CurrentSpecError) as ei:
        make_current({**GM, "std": [0.1, -0.1, 0], "max": [1, 2]}, "units.current")
    assert [f for f, _ in ei.value.problems] == ["units.current.max", "units.current.std[1]"]
    with pytest.raises(CurrentSpecError) as ei:
        make_current({"type": "table", "times": [0, "x"], "velocity": [[0, 0, 0], [1, 1]]}, "c")
    assert [f for f, _ in ei.value.problems] == ["c.times[1]", "c.velocity[1]"]
    with pytest.raises(CurrentSpecError) as ei:
        make_current({"type": "constant", "velocity": [0, 0]}, "c")
    assert [f for f, _ in ei.value.problems] == ["c.velocity"]


def test_the_valid_edges_and_defaults():
    """Equal bounds (a pinned component), a mean on a bound, a table of one row (a constant
    current), a standard deviation of 0 (a constant current), and the defaults: mean 0,
    initial 'mean', no bounds."""
    m = make_current(GM)
    assert m.mean.tolist() == [0.0, 0.0, 0.0] and m.initial == "mean"
    assert np.all(m.v_min == -np.inf) and np.all(m.v_max == np.inf) and m.std.tolist() == [0.05] * 3
    pinned = make_current({**GM, "min": 0.1, "max": 0.1, "mean": [0.1] * 3})
    assert pinned.v_min.tolist() == pinned.v_max.tolist() == [0.1] * 3
    assert make_current({**GM, "mean": [0.4, 0, 0], "max": 0.4}).v_max.tolist() == [0.4] * 3
    assert make_current({**GM, "mean": [-0.4, 0, 0], "min": -0.4}).v_min.tolist() == [-0.4] * 3
    assert make_current({**GM, "std": 0}).std.tolist() == [0.0] * 3
    on_max = make_current({**GM, "initial": [0.4, 0, 0], "max": 0.4})  # an initial velocity on either bound is inside
    on_min = make_current({**GM, "initial": [0, 0, -0.2], "min": [-1, -1, -0.2]})
    assert on_max.initial.tolist() == [0.4, 0, 0] and on_min.initial.tolist() == [0, 0, -0.2]
    assert make_current({**GM, "seed": 2 ** 31 - 1}).seed == 2 ** 31 - 1 and make_current({**GM, "seed": 0}).seed == 0
    one = make_current({"type": "table", "times": [1.0], "velocity": [[0.1, 0.2, 0.3]]})
    assert one.times.tolist() == [1.0] and one.velocities.shape == (1, 3)
    assert one.velocity_at(0.0).tolist() == one.velocity_at(5.0).tolist() == [0.1, 0.2, 0.3]
    assert make_current({"type": "constant", "velocity": [0.1, 0, -0.2]}).velocity_at(3.0).tolist() == [0.1, 0, -0.2]
