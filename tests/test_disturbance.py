"""The disturbance unit kind: a constant wrench on the vehicle (a scenario's
``disturbance: {force, moment, frame}``), through the FMUs (the disturbance FMU hung at a
vehicle port as a massless body) and in the monolithic reference (the same wrench added
to the vehicle's generalised force at each control sample).

Checks: the acceleration it causes at t = 0 is the analytic M^-1 W of the whole wet
system (the vehicle block of the inverse of the joint-space mass matrix, eq. 37's M with
added mass: a wrench on the vehicle moves the vehicle and the arms), in both; the FMUs
and the monolithic run agree over 0.5 s of scenario 6.5 (from a tilted start) with the wrench in the world and
in the vehicle frame; a zero disturbance leaves the run as it is; bad fields are named.
"""
import numpy as np
import pytest
import yaml

from tests.conftest import ROOT
from uvmms_control import ScenarioFileError, parse_scenario, run_monolithic
from uvmms_physics import coarse, create_data, spatial
from uvmms_physics.dynamics import mass_matrix

FORCE, MOMENT = [10.0, -6.0, 4.0], [0.3, -0.2, 0.5]  # N, N.m


def _scenario(stop, disturbance=None):
    """Scenario 6.5 from a tilted, turned start (so that world and vehicle axes differ)."""
    d = yaml.safe_load((ROOT / "scenarios" / "paper_6_5.yaml").read_text())
    d["stop_time"] = stop
    d["initial_state"]["vehicle"]["rpy"] = [0.1, -0.05, 0.3]
    if disturbance is not None:
        d["disturbance"] = disturbance
    return parse_scenario(d, str(ROOT / "scenarios" / "disturbance_test.yaml"))


def _analytic_dnu(sc, frame):
    """M^-1 W at the initial state: the vehicle rows of H^-1 [W; 0] (H: (6+nq)^2 mass matrix)."""
    m = sc.model
    x0 = sc.x0()
    H = mass_matrix(m, create_data(m), x0[3:7], x0[13:13 + m.nq])
    R = spatial.quat_to_rot(x0[3:7])
    f, n = np.array(FORCE), np.array(MOMENT)
    W = np.concatenate([R.T @ n, R.T @ f]) if frame == "world" else np.concatenate([n, f])
    assert np.linalg.norm(R - np.eye(3)) > 0.1  # the world case does turn the wrench
    return np.linalg.solve(H, np.concatenate([W, np.zeros(m.nq)]))[:6]


@pytest.mark.parametrize("frame", ["world", "body"])
def test_monolithic_acceleration_at_start_is_M_inverse_W(frame):
    """The monolithic derivative with and without the wrench differ by M^-1 W in the
    vehicle's twist rate (bound 1e-12 relative: one linear solve of a well-conditioned
    13x13 system, both sides)."""
    from uvmms_control.sampled_controller import SampledController

    sc = _scenario(1.0, {"force": FORCE, "moment": MOMENT, "frame": frame})
    x0 = sc.x0()
    inp = SampledController(sc, step_size=sc.step_size)(sc.start_time, x0.copy())
    assert inp.w_ext is not None
    sim = coarse.CoarseSimulator(sc.model, x0)
    with_w = sim.derivative(x0, inp)[7:13]
    without = sim.derivative(x0, coarse.Inputs(tau=inp.tau, w_thr=inp.w_thr, f_ee=inp.f_ee,
                                               fluid_velocity=inp.fluid_velocity,
                                               fluid_acceleration=inp.fluid_acceleration))[7:13]
    want = _analytic_dnu(sc, frame)
    np.testing.assert_allclose(with_w - without, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())


@pytest.mark.integration
def test_fmus_acceleration_at_start_is_M_inverse_W():
    """The vehicle FMU's nu_dot at t = 0 with the disturbance unit wired, minus without it,
    is M^-1 W (the articulated-body inertia at the vehicle is the Schur complement of H:
    the same number to round-off; bound 1e-10 relative)."""
    from uvmms_cosim.scenario_run import run_scenario_cosim, scenario_system

    sig = [f"vehicle.nu_dot_{i}" for i in range(1, 7)]
    out = {}
    for key, dist in (("with", {"force": FORCE, "moment": MOMENT, "frame": "world"}), ("without", None)):
        sc = _scenario(1.0, dist)
        ss = scenario_system(sc, signals=sig)
        r = run_scenario_cosim(sc, system=ss, stop_time=sc.step_size, record_interval=sc.step_size)
        out[key] = np.array([r.column(s)[0] for s in sig])
    want = _analytic_dnu(sc, "world")
    np.testing.assert_allclose(out["with"] - out["without"], want, rtol=1e-10, atol=1e-10 * np.abs(want).max())


@pytest.mark.integration
@pytest.mark.parametrize("frame", ["world", "body"])
def test_disturbance_through_fmus_matches_monolithic(frame):
    """Scenario 6.5 for 0.5 s with a 10 N / 0.5 N.m wrench (the vehicle drifts and turns:
    > 2 cm, > 0.05 rad), FMUs (predictor-corrector) against the monolithic run. Bound: the
    project's 1e-3 rad / 1e-3 m, and 1e-4 from the measurement (3.0e-6 rad: the coupling
    error of the macro step with the vehicle moving, second order: 6.7e-7 at half the
    step; 2e-9 without a disturbance, where the vehicle hardly moves). The disturbance
    unit's output is the wrench the monolithic run adds, at every sample."""
    from uvmms_cosim.scenario_run import compare, monolithic_columns, run_scenario_cosim

    sc = _scenario(0.5, {"force": FORCE, "moment": MOMENT, "frame": frame})
    res = run_monolithic(sc, record_interval=sc.step_size)
    co = run_scenario_cosim(sc, record_interval=sc.step_size)
    err = compare(sc, co, monolithic_columns(sc, res))
    print(f"disturbance ({frame} frame), FMUs vs monolithic:", err)
    assert err["joints_rad"] < 1e-3 and err["attitude_rad"] < 1e-3 and err["position_m"] < 1e-3
    assert max(err.values()) < 1e-4, err
    assert np.hypot(res.x[-1, 0], res.x[-1, 1]) > 2e-2 and np.abs(res.rpy[-1] - res.rpy[0]).max() > 5e-2
    w = np.column_stack([co.column(f"disturbance.w_{i}") for i in range(1, 7)])
    from uvmms_physics.disturbance import body_wrench

    mono_w = np.array([body_wrench(FORCE, MOMENT, frame == "world", x[3:7]) for x in res.x])
    # the same wrench, turned by attitudes that differ by at most err["attitude_rad"] per angle (a
    # rotation by d turns a vector v by at most |v| d; three angles: 3 d), to round-off in the vehicle frame
    bound = 3 * np.linalg.norm(FORCE + MOMENT) * err["attitude_rad"] + 1e-12
    np.testing.assert_allclose(w, mono_w, rtol=0, atol=bound)


@pytest.mark.integration
def test_zero_disturbance_changes_nothing():
    """A zero wrench on an extra (massless) vehicle port: the run is the run without it,
    bit for bit (the port adds exact zeros to the vehicle's articulated inertia and bias)."""
    from uvmms_cosim.scenario_run import run_scenario_cosim

    a = run_scenario_cosim(_scenario(0.2, {"force": [0, 0, 0], "moment": [0, 0, 0]}))
    b = run_scenario_cosim(_scenario(0.2))
    for c in b.columns:
        np.testing.assert_array_equal(a.column(c), b.column(c), err_msg=c)


@pytest.mark.parametrize("raw, field, words", [
    ({"force": [1, 2]}, "disturbance.force", "expected 3 finite numbers (N)"),
    ({"moment": [0, 0, "x"]}, "disturbance.moment", "expected 3 finite numbers (N.m)"),
    ({"frame": "ned"}, "disturbance.frame", "expected one of world, body"),
    ({"torque": [0, 0, 1]}, "disturbance.torque", "unknown key"),
])
def test_bad_disturbance_names_the_field(raw, field, words):
    with pytest.raises(ScenarioFileError) as e:
        _scenario(1.0, raw)
    assert field in str(e.value) and words in str(e.value), str(e.value)


DOCS_SCENARIO = "a scenario with a `disturbance` (its disturbance unit)"


def _disturbance_fmu(cache_dir=None):
    from fmus.build import cached_fmu, plant_units
    from uvmms_cosim.disturbance_wiring import NAME, with_disturbance

    sc = _scenario(1.0, {"force": FORCE})
    unit = next(u for u in with_disturbance(plant_units(sc.system_path), sc) if u.name == NAME)
    return cached_fmu(unit, cache_dir)


@pytest.mark.integration
def test_disturbance_fmu_variable_table_is_current(tmp_path):
    """docs/fmus/disturbance/ is what ``write_fmu_docs`` writes for the disturbance FMU
    (generated, never edited by hand), and the FMU validates in fmpy."""
    from fmpy.validation import validate_fmu

    from uvmms.fmu_docs import write_fmu_docs

    fmu = _disturbance_fmu()
    assert validate_fmu(str(fmu)) == []
    for p in write_fmu_docs({"disturbance": fmu}, tmp_path, scenario=DOCS_SCENARIO):
        assert (ROOT / "docs" / "fmus" / "disturbance" / p.name).read_text() == p.read_text(), (
            f"docs/fmus/disturbance/{p.name} is stale: regenerate it (tests/test_disturbance.py, write_docs)")


def write_docs():
    """Regenerate docs/fmus/disturbance/ (``python -c "from tests.test_disturbance import write_docs; write_docs()"``)."""
    from uvmms.fmu_docs import write_fmu_docs

    write_fmu_docs({"disturbance": _disturbance_fmu()}, ROOT / "docs" / "fmus" / "disturbance", scenario=DOCS_SCENARIO)
