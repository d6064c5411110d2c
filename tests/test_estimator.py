"""The error-state Kalman filter on the BlueROV2 station-keeping scenario with the default
sensors, closing the vehicle's loop on its estimate (monolithic reference;
scenarios/bluerov2_station_keeping_estimated.yaml, docs/sensors.md)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.stats import chi2

from uvmms_control.monolithic import run_monolithic
from uvmms_control.scenario_reader import load_scenario

pytestmark = pytest.mark.slow  # (a 30 s closed-loop run: about 4 s)
ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "bluerov2_station_keeping_estimated.yaml"


@pytest.fixture(scope="module")
def run():
    sc = load_scenario(SCENARIO)
    return sc, run_monolithic(sc)


def _bounds(dof, n, p=0.95):
    """Two-sided p interval of the mean of n independent chi-square(dof) values."""
    lo, hi = chi2.ppf([(1 - p) / 2, (1 + p) / 2], dof * n)
    return lo / n, hi / n


def test_estimation_error_and_consistency(run):
    """Over the 30 s run (arm moving, Gauss-Markov current): the position error's RMS is below
    0.15 m per horizontal axis (2.5 times the RMS over the ensemble below, 0.06 m; the USBL
    alone gives 0.21 m per fix at 20 m) and 0.01 m in depth (0.0006 m over the ensemble).
    Consistency in one run: each aiding sensor's innovations (white for a consistent filter)
    have their mean NIS inside the two-sided 99 % chi-square(m n)/n bounds."""
    sc, res = run
    nav = res.info["navigation"]
    est, true = nav["estimate"], nav["true"]
    e = est[:, 0:3] - true[:, 0:3]
    rms = np.sqrt((e ** 2).mean(axis=0))
    assert rms[0] < 0.15 and rms[1] < 0.15 and rms[2] < 0.01, rms
    for name, nis in nav["nis"].items():
        dof = {"dvl": 3, "usbl": 3, "depth": 1, "compass": 1}[name]
        lo, hi = _bounds(dof, len(nis), 0.99)
        assert lo <= nis.mean() <= hi, (name, nis.mean(), lo, hi)


MEMBERS = 8  # replays of the filter over the run's truth (0.25 s each); the script runs 20 (and closed loops)


def test_nees_inside_the_95_percent_bounds(run):
    """Bar-Shalom's ensemble NEES test (uvmms_sensors/consistency.py) over the whole 30 s run:
    the filter replayed over the run's recorded truth by 8 members (every seed moved by 1000 per
    member; member 0 is the run itself and reproduces its estimate bit for bit). The position
    NEES e^T P^-1 e (3 dof, the full 3x3 covariance block) averaged over the members at every
    tick lies inside the two-sided 95 % interval chi2(3 M) / M = [1.55, 4.92] at 90 % of the
    ticks at least (95 % expected; the ticks are correlated, so the share scatters: 100 % here),
    and its mean over the run inside that interval too (3.20 here; 3 expected). So do the
    velocity's and the attitude's (3.09 at 97 %, 3.47 at 95 %) and the joint NEES of all nine
    (position, velocity, attitude; chi2(9 M) / M = [6.30, 12.17]: 9.59 at 99.6 %), the
    cross-covariances included. The position error's RMS over the members: below 0.1 m
    horizontally and 2 mm in depth (0.06 m, 0.6 mm here).
    ``python scripts/check_estimator_nees.py``: 20 members, and closed loops."""
    from uvmms_sensors import consistency

    sc, res = run
    nav = res.info["navigation"]
    runs = consistency.ensemble(sc.navigation, sc.x0(), sc.step_size, consistency.truth_motion(nav), MEMBERS)
    assert np.array_equal(runs[0]["estimate"], nav["estimate"])  # the replay is the run's filter
    for block in (slice(0, 3), slice(3, 6), slice(6, 9), slice(0, 9)):
        E = consistency.ensemble_nees(runs, block)
        assert (E.lo, E.hi) == pytest.approx(_bounds(E.dof, MEMBERS, 0.95), rel=1e-12)
        assert E.inside >= 0.90, (block, E.inside, E.lo, E.hi)
        assert E.lo <= E.mean <= E.hi, (block, E.mean, E.lo, E.hi)
    assert E.rms[0] < 0.1 and E.rms[1] < 0.1 and E.rms[2] < 0.002, E.rms


def test_holds_station_on_the_estimate(run):
    """Closing the vehicle PD on the estimate, the vehicle stays within 0.03 m (its excursion
    on the exact state: 0.019 m horizontal, 0.029 m in depth) plus 3 times the filter's
    largest position standard deviation of the origin per axis (0.24 m horizontally here),
    and within 3 deg in attitude."""
    sc, res = run
    nav = res.info["navigation"]
    assert nav["feedback"] is True
    p = res.x[:, 0:3]
    bound = 0.03 + 3 * nav["estimate"][10:, 12:15].max(axis=0)  # (after the first 0.1 s)
    assert np.all(np.abs(p).max(axis=0) < bound), (np.abs(p).max(axis=0), bound)
    assert np.degrees(np.abs(res.rpy).max()) < 3.0



def test_imu_sees_the_flow_field_the_simulator_applies():
    """With a flow field (a uniform 0.3 m/s current accelerating at 0.05 m/s^2: it drags the
    vehicle) and an ideal IMU at O_0, the accelerometer's sample of tick k is the specific force
    of the dynamics' nu_dot at x(t_k) with the inputs applied over [t_k, t_k+1]: the recorded
    tau and thruster wrench, and the field's velocity at t_k (built here from the field, apart
    from the wrapper), to 1e-9 m/s^2; without the field's velocity it would be off by the drag
    (more than 0.05 m/s^2 here)."""
    import yaml

    from uvmms_control.scenario_reader import parse_scenario
    from uvmms_physics import coarse
    from uvmms_physics.flow import UniformFlow
    from uvmms_sensors.kinematics import rot_from_quat, specific_force

    d = yaml.safe_load(SCENARIO.read_text())
    d["stop_time"] = 0.5
    d.pop("current")
    d["sensors"] = {"imu": {"type": "imu", "seed": 1}, "dvl": {"type": "dvl", "rate": 10, "noise": 2e-3, "seed": 2}}
    d["vehicle_controller"]["feedback"] = "true"
    sc = parse_scenario(d, str(SCENARIO))
    v0, a = np.array([0.3, 0.0, 0.0]), np.array([0.05, 0.0, 0.0])
    res = run_monolithic(sc, flow=UniformFlow(v0=v0, a=a))
    nav = res.info["navigation"]
    acc = nav["measurements"][1:, [nav["measurement_names"].index(f"imu.accel_{c}") for c in "xyz"]]  # ticks 0..
    sim = coarse.CoarseSimulator(sc.model, sc.x0())
    g = sc.model.spec.environment.gravity
    errs, drag = [], []
    for k in range(len(acc)):
        x, t = res.x[k], res.t[k]
        for with_field, out in ((True, errs), (False, drag)):
            inp = coarse.Inputs(tau=res.tau[k], w_thr=res.w_thr[k], fluid_velocity=v0 + a * t if with_field else None,
                                fluid_acceleration=a if with_field else None)
            nu_dot = sim.derivative(x, inp)[7:13]
            f = specific_force(rot_from_quat(x[None, 3:7]), x[None, 7:13], nu_dot[None], np.zeros(3), g)[0]
            out.append(np.abs(acc[k] - f).max())
    assert max(errs) <= 1e-9 and min(drag) > 0.05, (max(errs), min(drag))
