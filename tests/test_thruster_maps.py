"""The thruster driver's two command maps at their ends, on both sides
(uvmms_physics/thrusters.py, docs/thrusters.md):

    "inverse": c = F^-1(clip(u_d, f_min, f_max))
    "linear":  c = u_d / F(1) for u_d >= 0, u_d / |F(-1)| below

A real thruster is asymmetric (the T200 at 16 V: +51.4 N forward, -39.9 N reverse), so a
map that treats the reverse side with the forward scale still gives a thrust of the right
sign, and a test that only drives forward or only checks signs cannot see it. Here every
thruster's full forward and full reverse demand must reach its own two limits, and the
linear map's reverse side its own scale."""
import numpy as np
import pytest

from uvmms_physics.thrusters import CURVES, ThrustCurve, ThrusterBank, ThrusterModel

# a made-up asymmetric curve: reverse reaches -20 N, forward 45 N, a dead band [-0.1, 0.05]
def _skew():
    return ThrustCurve(np.array([-1.0, -0.5, -0.1, 0.05, 0.6, 1.0]), np.array([-20.0, -8.0, 0.0, 0.0, 30.0, 45.0]),
                       "skew")
# no dead band: the thrust crosses 0 at c = 0 between two points (F(-0.2) = -1, F(0.3) = 1.5)
def _nodead():
    return ThrustCurve(np.array([-1.0, -0.2, 0.3, 1.0]), np.array([-5.0, -1.0, 1.5, 8.0]), "nodead")
# a dead band [-0.1, 0.05] and thrusts below 1 N just past it on both sides
def _fine():
    return ThrustCurve(np.array([-1.0, -0.3, -0.1, 0.05, 0.1, 0.6, 1.0]),
                       np.array([-20.0, -0.6, 0.0, 0.0, 0.5, 30.0, 45.0]), "fine")
CURVE_IDS = ["t200_16v", "skew", "nodead", "fine"]


def _curve(name):
    # made inside the test (not at import), so that a mutant of the curve's code is in it
    return {"t200_16v": CURVES["t200_16v"], "skew": _skew, "nodead": _nodead, "fine": _fine}[name]()


@pytest.mark.parametrize("name", CURVE_IDS)
@pytest.mark.parametrize("command_map", ["inverse", "linear"])
def test_full_forward_and_full_reverse_demands_reach_the_curve_ends(name, command_map):
    """Limits at the curve's ends: the demand F(1) gives c = 1 and the steady thrust F(1),
    the demand F(-1) gives c = -1 and F(-1), and beyond them the command stays at +-1
    (1e-12: interpolation rounding; measured 0)."""
    c = _curve(name)
    assert c.f_max != -c.f_min  # asymmetric
    m = ThrusterModel(c, np.array([0.1, 0.2]), np.full(2, c.f_min), np.full(2, c.f_max), command_map)
    for u, want_c, want_f in ((c.f_max, 1.0, c.f_max), (c.f_min, -1.0, c.f_min),
                              (2 * c.f_max, 1.0, c.f_max), (2 * c.f_min, -1.0, c.f_min)):
        cmd = m.command(np.full(2, u))
        assert np.all(np.abs(cmd - want_c) <= 1e-12), (u, cmd)
        assert np.all(np.abs(m.steady_thrust(cmd) - want_f) <= 1e-12 * abs(want_f)), (u, m.steady_thrust(cmd))


@pytest.mark.parametrize("name", CURVE_IDS)
def test_each_thruster_reaches_its_own_two_limits(name):
    """Per-thruster limits inside the curve's range, different forward and reverse and
    different per thruster: with the inverse map, a demand at a thruster's limit (or beyond
    it) gives that limit as the steady thrust, and the lagged force of the bank settles on
    it (exp(-h/T) per step, exact for a held demand: 10 steps of 2 s at T <= 0.2 s leave
    exp(-100) of the step).
    With the linear map the limits still bound the thrust: a full demand either way gives
    exactly the limit of that side. Tolerance 1e-12 relative (measured 1.8e-16 for the
    steady thrust, 2e-15 for the bank after its lag)."""
    c = _curve(name)
    lo = np.array([0.9 * c.f_min, 0.5 * c.f_min, 0.25 * c.f_min])
    hi = np.array([0.3 * c.f_max, 0.95 * c.f_max, 0.6 * c.f_max])
    tau = np.array([0.05, 0.1, 0.2])
    inv = ThrusterModel(c, tau, lo, hi, "inverse")
    for u, want in ((hi, hi), (lo, lo), (hi * 1.5, hi), (lo * 1.5, lo)):
        f = inv.steady_thrust(inv.command(u))
        assert np.max(np.abs(f - want) / np.abs(want)) <= 1e-12, (u, f, want)
        bank = ThrusterBank(inv)
        for _ in range(10):
            bank.advance(u, 2.0)
        assert np.max(np.abs(bank.f - want) / np.abs(want)) <= 1e-12, (u, bank.f, want)
    lin = ThrusterModel(c, tau, lo, hi, "linear")
    for u, want in ((np.full(3, c.f_max), hi), (np.full(3, c.f_min), lo)):
        assert np.max(np.abs(lin.steady_thrust(lin.command(u)) - want) / np.abs(want)) <= 1e-12


def test_linear_map_scales_each_side_by_its_own_full_thrust():
    """The uncompensated mixer: c = u / F(1) forward, u / |F(-1)| in reverse, so c is odd
    in u only when the curve is symmetric. On the T200 (F(1) = 51.44 N, F(-1) = -39.90 N) a
    30 N reverse demand is c = -0.752 and gives 26.7 N of reverse thrust (the curve there);
    with the forward scale it would be c = -0.583 and 17.9 N. Forward 30 N: c = 0.583.
    Commands to 1e-15, thrusts to 1e-12 N (measured 0: the same operations)."""
    c = CURVES["t200_16v"]()
    m = ThrusterModel(c, np.array([0.1, 0.1]), np.full(2, c.f_min), np.full(2, c.f_max), "linear")
    cmd = m.command(np.array([30.0, -30.0]))
    assert abs(cmd[0] - 30.0 / c.f_max) <= 1e-15 and abs(cmd[1] - (-30.0 / -c.f_min)) <= 1e-15
    assert abs(cmd[1] + 0.752) < 1e-3 and abs(cmd[0] - 0.583) < 1e-3
    f = m.steady_thrust(cmd)
    assert abs(f[1] - float(c.force(-30.0 / -c.f_min))) <= 1e-12 and abs(f[1] + 26.7) < 0.05, f
    assert np.all(np.sign(cmd) == [1, -1]) and m.command(np.zeros(2)).tolist() == [0.0, 0.0]


@pytest.mark.parametrize("name", CURVE_IDS)
def test_inverse_map_is_exact_on_both_sides_of_the_dead_band(name):
    """The inverse driver gives back every demand within the limits, forward and reverse,
    including just past the dead band on each side (1e-12 N relative to the largest
    thrust; measured 1.6e-16), and a zero demand gives c = 0 (inside the dead band)."""
    c = _curve(name)
    m = ThrusterModel(c, np.full(1, 0.1), np.full(1, c.f_min), np.full(1, c.f_max), "inverse")
    f = np.r_[np.linspace(c.f_min, -1e-6, 400), np.linspace(1e-6, c.f_max, 400)]
    got = np.array([m.steady_thrust(m.command([u]))[0] for u in f])
    assert np.max(np.abs(got - f)) <= 1e-12 * max(c.f_max, -c.f_min)
    assert m.command([0.0])[0] == 0.0
    cmd = np.array([m.command([u])[0] for u in f])
    assert np.all(cmd[f < 0] <= c.dead_band[0]) and np.all(cmd[f > 0] >= c.dead_band[1])
    # the smallest |c|: the dead band's edges, or 0 where the curve has none
    lo, hi = {"t200_16v": (-0.07, 0.07), "skew": (-0.1, 0.05), "nodead": (0.0, 0.0), "fine": (-0.1, 0.05)}[name]
    assert c.dead_band == (pytest.approx(lo, abs=1e-15), pytest.approx(hi, abs=1e-15))
    assert abs(m.command([1e-9])[0] - hi) < 1e-6 and abs(m.command([-1e-9])[0] - lo) < 1e-6


def test_a_demand_past_a_thrusters_own_limit_is_commanded_as_that_limit():
    """The inverse driver clips the demand to the thruster's own limits before inverting
    the curve, on both sides: the command (the ESC's signal, recorded as thrust_command)
    for a demand beyond a limit is the command of the limit itself, not a larger one that
    the steady-thrust clip would hide."""
    c = CURVES["t200_16v"]()
    lo, hi = np.array([-15.0, -30.0]), np.array([20.0, 35.0])
    m = ThrusterModel(c, np.array([0.1, 0.1]), lo, hi, "inverse")
    assert np.array_equal(m.command(hi * 1.8), m.command(hi))
    assert np.array_equal(m.command(lo * 1.8), m.command(lo))
    assert np.all(np.abs(c.force(m.command(lo)) - lo) <= 1e-12 * 40)


@pytest.mark.parametrize("command_map", ["inverse", "linear"])
def test_the_model_round_trips_through_its_dict_form(command_map):
    """to_dict is what the thruster FMU is built from (uvmms_cosim.scenario_run): from_dict
    of it gives the same curve (name, table), time constants, limits and map, hence the
    same commands and thrusts; an entry without name or command_map reads as 'table' and
    'inverse'."""
    lo, hi = np.array([-18.0, -9.0]), np.array([40.0, 22.0])
    m = ThrusterModel(_skew(), np.array([0.07, 0.3]), lo, hi, command_map)
    d = m.to_dict()
    assert d == {"curve": {"name": "skew", "command": _skew().command.tolist(), "thrust": _skew().thrust.tolist()},
                 "time_constant": [0.07, 0.3], "f_min": [-18.0, -9.0], "f_max": [40.0, 22.0],
                 "command_map": command_map}
    back = ThrusterModel.from_dict(d)
    assert back.to_dict() == d
    u = np.array([[-30.0, 5.0], [12.0, -4.0], [50.0, 50.0]])
    for row in u:
        assert np.array_equal(back.command(row), m.command(row))
        assert np.array_equal(back.steady_thrust(back.command(row)), m.steady_thrust(m.command(row)))
    bare = {**d, "curve": {k: v for k, v in d["curve"].items() if k != "name"}}
    del bare["command_map"]
    plain = ThrusterModel.from_dict(bare)
    assert plain.curve.name == "table" and plain.command_map == "inverse"


def test_the_bank_state_saves_restores_and_resets():
    """A rollback: the forces saved after some steps and set again reproduce the same
    continuation bit for bit; reset makes every thruster idle (0 N); a state of the wrong
    size is refused with a message naming the expected count."""
    m = ThrusterModel(_skew(), np.array([0.05, 0.2, 0.1]), np.full(3, -20.0), np.full(3, 45.0))
    bank = ThrusterBank(m)
    u = np.array([30.0, -12.0, 8.0])
    for _ in range(7):
        bank.advance(u, 0.01)
    saved = bank.get_state()
    for _ in range(5):
        bank.advance(-u, 0.01)
    after = bank.get_state()
    bank.set_state(saved)
    assert np.array_equal(bank.get_state(), saved)
    for _ in range(5):
        bank.advance(-u, 0.01)
    assert np.array_equal(bank.get_state(), after)
    bank.reset()
    assert np.array_equal(bank.f, np.zeros(3)) and np.array_equal(bank.outputs(u)[1], np.zeros(3))
    with pytest.raises(ValueError, match=r"ThrusterBank state: expected 3 values, got shape \(2,\)"):
        bank.set_state([1.0, 2.0])


CURVE_CASES = [  # (command, thrust, the problems, exactly)
    ([-1, 1], [-3, 3], []),
    ([-1, 0, 1], [-2, 0, 3], []),
    ([-1], [-2], ["command and thrust must be lists of equal length >= 2, got 1 and 1 values"]),
    ([-1, 0, 1], [-2, 3], ["command and thrust must be lists of equal length >= 2, got 3 and 2 values"]),
    ([-1, np.nan], [-2, 3], ["every command and thrust must be a finite number"]),
    ([-1, 0, 0.5], [-2, 0, 3], ["command must run from -1 (full reverse) to 1 (full forward), got -1 .. 0.5"]),
    ([-0.9, 0, 1], [-2, 0, 3], ["command must run from -1 (full reverse) to 1 (full forward), got -0.9 .. 1"]),
    ([-1, 0, 0.5, 0.4, 1], [-2, 0, 1, 2, 3], ["command must be strictly increasing"]),
    ([-1, 0, 0.5, 0.5, 1], [-2, 0, 1, 2, 3], ["command must be strictly increasing"]),
    ([-1, 0, 0.5, 1], [-2, 0, 1, 1], ["thrust must be strictly increasing outside its dead band (where it is 0)"]),
    ([-1, 0, 1], [-2, 4, 3], ["thrust must not decrease as the command increases"]),
    ([-1, 0, 1], [0, 0, 3], ["thrust must be negative at command -1 and positive at 1, got 0 N and 3 N"]),
    ([-1, 0, 1], [-2, 0, 0], ["thrust must be negative at command -1 and positive at 1, got -2 N and 0 N"]),
    ([-1, -0.5, 0, 1], [-2, -1, -1, 3], ["thrust must be strictly increasing outside its dead band (where it is 0)"]),
    ([-1, 0.5, 1], [-2, 2, 3], ["thrust at command 0 must be 0 (interpolated: 0.666667 N)"]),
]


@pytest.mark.parametrize("command,thrust,want", CURVE_CASES)
def test_a_curve_that_is_not_a_thrust_curve_is_refused_with_its_reason(command, thrust, want):
    from uvmms_physics.thrusters import curve_problems

    assert curve_problems(command, thrust) == want
    if want:
        with pytest.raises(ValueError, match=r"^thrust curve 'c': "):
            ThrustCurve(np.array(command, float), np.array(thrust, float), "c")


def test_thruster_model_parameters_are_checked_each_with_its_message():
    """Time constants positive, limits f_min <= 0 <= f_max within the curve's range, one
    value per thruster, a known command map: each refused with a message naming it."""
    c = _skew()  # range -20 .. 45 N
    ok = dict(curve=c, time_constant=np.array([0.1, 0.2]), f_min=np.array([-20.0, -5.0]), f_max=np.array([45.0, 1.0]))
    m = ThrusterModel(**ok)
    assert m.n == 2 and m.command_map == "inverse" and m.time_constant.dtype == float
    bad = [({"time_constant": np.array([0.1])}, r"^thrusters: f_min: expected 1 finite numbers"),
           ({"f_max": np.array([45.0, np.nan])}, r"^thrusters: f_max: expected 2 finite numbers"),
           ({"time_constant": np.array([0.1, 0.0])}, r"^thrusters: time_constant must be positive \(s\)"),
           ({"f_min": np.array([-20.5, -5.0])}, r"^thrusters: limits must satisfy -20 <= min <= 0 <= max <= 45 N "
                                                r"\(the curve 'skew'\), got min \[-20.5, -5.0\], max \[45.0, 1.0\]"),
           ({"f_min": np.array([-2.0, 0.5])}, r"limits must satisfy"),
           ({"f_max": np.array([45.5, 1.0])}, r"limits must satisfy"),
           ({"f_max": np.array([45.0, -1.0])}, r"limits must satisfy"),
           ({"command_map": "pwm"}, r"^thrusters: command_map 'pwm': expected one of \['inverse', 'linear'\]")]
    for change, msg in bad:
        with pytest.raises(ValueError, match=msg):
            ThrusterModel(**{**ok, **change})
    assert ThrusterModel(**{**ok, "f_min": np.array([0.0, 0.0]), "f_max": np.array([0.0, 0.0])}).n == 2  # 0 is a limit


def test_a_curve_without_a_dead_band_through_exactly_one_newton():
    """Its dead band is the single point c = 0 (found by interpolating the zero crossing,
    whatever thrust values the table holds, 1 N included)."""
    c = ThrustCurve(np.array([-1.0, -0.2, 0.2, 1.0]), np.array([-5.0, -1.0, 1.0, 8.0]), "one")
    assert c.dead_band == (0.0, 0.0)
    assert c.inverse(np.array([1.0, -1.0])).tolist() == [0.2, -0.2]


def test_a_curve_keeps_its_own_float_copy_and_names_every_problem():
    """A curve made from lists of ints holds float arrays of its own: changing the caller's
    array afterwards does not change the curve. A table with two problems is refused with
    both, '; '-separated, after the curve's name."""
    cmd, thr = np.array([-1, 0, 1]), np.array([-4, 0, 6])
    c = ThrustCurve(cmd, thr, "ints")
    assert c.command.dtype == float and c.thrust.dtype == float
    cmd[1], thr[2] = 0, 99
    assert c.command.tolist() == [-1.0, 0.0, 1.0] and c.thrust.tolist() == [-4.0, 0.0, 6.0] and c.f_max == 6.0
    assert c.to_dict() == {"name": "ints", "command": [-1.0, 0.0, 1.0], "thrust": [-4.0, 0.0, 6.0]}
    with pytest.raises(ValueError) as ei:
        ThrustCurve(np.array([-1.0, 0.0, 0.5]), np.array([-2.0, 0.5, 3.0]), "two")
    assert str(ei.value) == ("thrust curve 'two': command must run from -1 (full reverse) to 1 (full forward), "
                             "got -1 .. 0.5; thrust at command 0 must be 0 (interpolated: 0.5 N)")


def test_parameters_of_other_types_become_float_arrays_and_small_demands_scale_forward():
    """Integer lists and a scalar limit for one thruster are read as float arrays of n; the
    linear map scales a demand below 1 N by the forward full thrust (it is a forward
    demand), and 0 gives a zero command."""
    m = ThrusterModel(_skew(), [1, 2], [-5, -5], [10, 10], "linear")
    assert all(getattr(m, k).dtype == float for k in ("time_constant", "f_min", "f_max"))
    one = ThrusterModel(_skew(), [0.1], -5.0, 10.0)
    assert one.f_min.shape == (1,) and one.f_max.tolist() == [10.0]
    assert m.command([0.5, 0.0]).tolist() == [0.5 / 45.0, 0.0]
    assert m.command([-0.5, 0.0])[0] == -0.5 / 20.0
