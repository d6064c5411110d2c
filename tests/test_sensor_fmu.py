"""The navigation FMU (fmus/sensors/navigation.py) against the monolithic reference: same
seeds, same sensor outputs and estimate to the coupling tolerance; two FMU runs bit-equal.
1 s of the BlueROV2 station-keeping scenario on the estimate; 0.5 s of it with the arm on its
joint estimate (its encoders' q_hat, qd_hat) (real FMUs, real fmpy)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("fmpy")

from uvmms_control.monolithic import run_monolithic  # noqa: E402
from uvmms_control.scenario_reader import load_scenario  # noqa: E402
from uvmms_cosim.scenario_run import run_scenario_cosim  # noqa: E402

pytestmark = [pytest.mark.integration]
ROOT = Path(__file__).resolve().parents[1]


def _scenario(stop: float):
    """The estimated station keeping with joint encoders and a wrist force/torque sensor added."""
    import yaml

    from uvmms_control.scenario_reader import parse_scenario
    from uvmms_sensors.defaults import DEFAULT_SENSORS

    d = yaml.safe_load((ROOT / "scenarios" / "bluerov2_station_keeping_estimated.yaml").read_text())
    d["stop_time"] = stop
    d["sensors"] = {**DEFAULT_SENSORS,
                    "enc": {"type": "encoders", "arm": "alpha", "noise": 1e-4, "resolution": "2*pi/4096", "seed": 11},
                    "ft": {"type": "force_torque", "frame": "alpha.base", "position": [0.0, 0.0, 0.02], "seed": 12,
                           "force": {"noise_density": 0.05, "bias": 0.1}, "torque": {"noise_density": 5e-3}},
                    "imu_l3": {"type": "imu", "frame": "alpha.link3", "position": [0.05, 0.01, 0.0], "seed": 13,
                               "gyro": {"noise_density": 7e-5}, "accel": {"noise_density": 9.8e-4}},
                    "dvl_ee": {"type": "dvl", "frame": "alpha.end_effector", "rate": 10, "seed": 14,
                               "noise": 2e-3},
                    "ft_j2": {"type": "force_torque", "frame": "alpha.link2", "seed": 15,
                              "force": {"noise_density": 0.05}, "torque": {"noise_density": 5e-3}}}
    return parse_scenario(d, str(ROOT / "scenarios" / "bluerov2_station_keeping_estimated.yaml"))


@pytest.fixture(scope="module")
def runs():
    sc = _scenario(1.0)
    return sc, run_scenario_cosim(sc), run_scenario_cosim(sc), run_monolithic(sc)


def test_fmu_equals_monolithic_to_the_coupling_tolerance(runs):
    """Every measurement and the estimate through the FMUs equal the monolithic reference's
    within 1e-5 in their units (the true motion differs by the coupling: the vehicle's
    position by about 3e-7 m over this second), with the very same noise: the sensors'
    errors are bit-equal draws, so the outputs differ by the motion's difference only. The
    IMU within 1e-4 (measured 2.5e-5 over 2 s; its specific force carries the coupled nu_dot: the articulated
    exchange's acceleration vs the monolithic one's), the wrist force/torque sensor within 1e-3 N
    (N m) (measured 7e-4 N on 6.5 N over 2 s: the arm's reaction is the coupled quantity itself). The joint encoders' quantised
    readings are equal but where the true q lies within the coupling error of a step edge."""
    sc, co, _, mono = runs
    nav = mono.info["navigation"]
    assert len(co.column("navigation.imu_accel_z")) == len(nav["t"]) == 101
    for i, name in enumerate(nav["measurement_names"]):
        a, b = co.column("navigation." + name.replace(".", "_")), nav["measurements"][:, i]
        if name.startswith("enc."):  # at most a count off, in at most 2 of the 101 samples (measured: 1 in 201 over 2 s)
            off = a != b
            assert off.sum() <= 2 and np.all(np.abs(a - b)[off] <= 2 * np.pi / 4096 * (1 + 1e-9)), name
            continue
        # the link's IMU and the end effector's DVL carry the coupled joint motion (qd differs by 1.2e-4 rad/s between
        # the approaches over this second): measured 1.4e-4 rad/s, 1.0e-3 m/s2 and 2.5e-5 m/s; the force/torque sensor
        # at joint 2 the coupled wrench through it (the arm unit's F_2 vs the monolithic inverse dynamics with the
        # applied inputs): measured 7.7e-4 N on 4.6 N, 5.4e-5 N m
        tol = {"imu": 1e-4, "ft": 1e-3, "imu_l3": 3e-3, "dvl_ee": 1e-4, "ft_j2": 1e-3}.get(name.split(".")[0], 1e-5)
        assert np.abs(a - b).max() <= tol, name
        assert np.abs(b).max() > 0 or name.endswith(".altitude"), name  # (each measured something)
    for j, col in enumerate(("p_hat_1", "p_hat_2", "p_hat_3")):
        assert np.abs(co.column(f"navigation.{col}") - nav["estimate"][:, j]).max() <= 1e-5
    # the USBL's fix at t = 0.2 s (latency 0.2 s) is out in both, at the same row
    u = co.column("navigation.usbl_valid")
    assert u[19] == 0 and u[20] == 1 and np.array_equal(u, nav["measurements"][:, nav["measurement_names"].index(
        "usbl.valid")])


def test_link_sensor_differs_by_the_coupling_only(runs):
    """The end effector's DVL through the FMUs minus the monolithic one's equals the
    difference of its true beam velocities computed from each run's own recorded state
    (vehicle pose and twist, the arm's q and qd; ``kinematics.link_motion``) to 1e-9 m/s:
    same noise draws, and the FMU run's link sensor sees its own run's joints (the arm
    unit's q, qd wired to the navigation unit)."""
    from uvmms_physics import spatial
    from uvmms_physics.layout import SL_NU, SL_P, SL_Q, sl_q, sl_qd
    from uvmms_physics.model import create_data
    from uvmms_sensors import kinematics as kin
    from uvmms_sensors.models import Motion

    sc, co, _, mono = runs
    nav, m = mono.info["navigation"], sc.model
    dvl = next(s.model for s in sc.navigation.sensors if s.name == "dvl_ee")
    data = create_data(m)
    rows = np.arange(0, 101, 10)  # its samples (10 Hz, latency 0)
    x = mono.x[rows]
    R_co = np.array([spatial.rot_from_rpy(*(co.column(f"vehicle.{a}")[i] for a in ("roll", "pitch", "yaw")))
                     for i in rows])
    col = lambda pre, n: np.column_stack([co.column(f"{pre}_{j}")[rows] for j in range(1, n + 1)])  # noqa: E731
    truth = []
    for R, p, nu, q, qd in ((kin.rot_from_quat(x[:, SL_Q]), x[:, SL_P], x[:, SL_NU], x[:, sl_q(m.nq)],
                             x[:, sl_qd(m.nq)]),
                            (R_co, col("vehicle.p", 3), col("vehicle.nu", 6), col("alpha.q", 4), col("alpha.qd", 4))):
        mo = Motion(p=p, R=R, nu=nu, nu_dot=None, q=q, qd=qd)
        truth.append(dvl.truth(Motion(**{**mo.__dict__, "links": kin.link_motion(m, data, mo)}))[:, :4])
    i0 = nav["measurement_names"].index("dvl_ee.beam_1")
    y_mono = nav["measurements"][rows, i0:i0 + 4]
    y_co = np.column_stack([co.column(f"navigation.dvl_ee_beam_{b}")[rows] for b in range(1, 5)])
    assert np.abs((truth[1] - truth[0]).max()) > 1e-6  # (the coupling moved it)
    assert np.abs((y_co - y_mono) - (truth[1] - truth[0])).max() <= 1e-9


def test_fmu_runs_bit_equal(runs):
    """Two runs through the FMUs with the same seeds: every navigation column bit-equal."""
    _, a, b, _ = runs
    cols = [c for c in a.columns if c.startswith("navigation.")]
    assert len(cols) > 40
    for c in cols:
        assert np.array_equal(a.column(c), b.column(c)), c


def test_monolithic_runs_bit_equal(runs):
    """The monolithic reference again with the same seeds: measurements, estimate and the
    vehicle's path bit-equal."""
    sc, _, _, a = runs
    b = run_monolithic(sc)
    na, nb = a.info["navigation"], b.info["navigation"]
    assert np.array_equal(na["measurements"], nb["measurements"]) and np.array_equal(na["estimate"], nb["estimate"])
    assert np.array_equal(a.x, b.x)


def test_summary_reports_estimation_beside_tracking(runs):
    """The monolithic record (the co-simulation's column names) carries the estimate and every
    measurement, as the FMU run's record does; the summary's estimation section equals the
    error computed from the run's own arrays (both approaches), and the printed summary
    shows it between the vehicle and the joint tracking."""
    from uvmms.summary import format_summary, summarize
    from uvmms_cosim.scenario_run import monolithic_record

    sc, co, _, mono = runs
    cols, units, data = monolithic_record(sc, mono)
    nav_cols = [c for c in cols if c.startswith("navigation.")]
    assert nav_cols == [c for c in co.columns if c.startswith("navigation.")]
    assert units[cols.index("navigation.depth_pressure")] == "N/m2"
    for record, x in (((cols, units, data), mono.info["navigation"]["estimate"][:, 0] - mono.x[:, 0]),
                      ((co.columns, co.units, co.data),
                       co.column("navigation.p_hat_1") - co.column("vehicle.p_1"))):
        est = summarize(*record, sc)["estimation"]
        assert est["error"]["x"]["rms"] == pytest.approx(np.sqrt(np.mean(x ** 2)), rel=1e-12)
        assert est["error"]["x"]["max"] == pytest.approx(np.abs(x).max(), rel=1e-12)
    text = format_summary(summarize(cols, units, data, sc))
    assert text.index("Vehicle tracking") < text.index("Estimation error") < text.index("Joint tracking")


# -- the adapter in this process (no build) ------------------------------------------------------
@pytest.fixture(scope="module")
def nav_spec():
    from uvmms_cosim.sensor_wiring import with_navigation

    sc = load_scenario(ROOT / "scenarios" / "bluerov2_station_keeping_estimated.yaml")
    return with_navigation([], sc)[0]


def _slave(spec, **start):
    from tests.inprocess_slave import InProcessSlave

    s = InProcessSlave(spec)
    s.set_start_values(start)
    s.initialize(0.0)
    return s


def test_adapter_bad_parameters_and_inputs_name_unit_field_and_time(nav_spec):
    """A negative seed, a communication step other than the sensors' grid and a zero
    quaternion input each fail with one line naming the unit, the time and the variable."""
    s = _slave(nav_spec, seed_usbl=-2)
    assert s.errors() == ["navigation at t = 0 s: parameter seed_usbl: expected a non-negative integer, got -2"]
    s = _slave(nav_spec)
    assert not s.do_step(0.0, 0.02)
    assert s.errors()[-1].startswith("navigation at t = 0 s: communication step 0.02 s differs from parameter "
                                     "step_size 0.01 s")
    s = _slave(nav_spec)
    s.set([f"Q_{i}" for i in range(1, 5)], [0, 0, 0, 0])
    assert not s.do_step(0.0, 0.01)
    assert "navigation at t = 0 s: " in s.errors()[-1] and "Q" in s.errors()[-1]


def test_adapter_state_roundtrip(nav_spec):
    """FMU state saved, stepped on, restored: the same steps again give bit-equal outputs (the
    random streams, the latency queues and the filter are in the state)."""
    s = _slave(nav_spec)
    names = ["p_hat_1", "p_hat_2", "usbl_x", "imu_accel_z", "dvl_v_x", "std_x"]

    def run(k0, n):
        out = []
        for k in range(k0, k0 + n):
            s.set(["p_1", "nu_4", "nu_dot_4"], [0.01 * k, 0.1, 0.2])
            out.append(s.get(names))
            assert s.do_step(0.01 * k, 0.01)
        return np.array(out)

    run(0, 10)
    st = s.slave._get_fmu_state()
    a = run(10, 130)
    assert s.slave._set_fmu_state(st) is not False
    b = run(10, 130)
    assert np.array_equal(a, b) and np.abs(a[:, 2]).max() > 0


DOCS_SCENARIO = ("scenarios/bluerov2_station_keeping_estimated.yaml with joint encoders and a wrist force/torque "
                 "sensor added (tests/test_sensor_fmu.py)")


def _nav_fmu():
    from fmus.build import cached_fmu
    from uvmms_cosim.sensor_wiring import with_navigation

    return cached_fmu(with_navigation([], _scenario(1.0))[0])  # (the fixture's: the stop time is no build data)


def test_navigation_fmu_validates_and_its_table_is_current(runs, tmp_path):
    """The navigation FMU validates in fmpy, and docs/fmus/navigation/ is what ``write_fmu_docs``
    writes for it (generated, never edited by hand)."""
    from fmpy.validation import validate_fmu

    from uvmms.fmu_docs import write_fmu_docs

    fmu = _nav_fmu()
    assert validate_fmu(str(fmu)) == []
    for p in write_fmu_docs({"navigation": fmu}, tmp_path, scenario=DOCS_SCENARIO):
        assert (ROOT / "docs" / "fmus" / "navigation" / p.name).read_text() == p.read_text(), (
            f"docs/fmus/navigation/{p.name} is stale: regenerate it (tests/test_sensor_fmu.py, write_docs)")


def write_docs():
    """Regenerate docs/fmus/navigation/ (``python -c "from tests.test_sensor_fmu import write_docs; write_docs()"``)."""
    from uvmms.fmu_docs import write_fmu_docs

    write_fmu_docs({"navigation": _nav_fmu()}, ROOT / "docs" / "fmus" / "navigation", scenario=DOCS_SCENARIO)


def _arm_scenario(stop: float):
    """The station keeping (vehicle on the exact state) with the arm's PID on q_hat, qd_hat of
    its joint encoders (noise 2e-4 rad, unquantised: a quantised reading in the loop flips a
    count where the two approaches' q straddle a step edge, and the runs then part by more than
    the coupling's difference), the arm's q1 stepped at 0.1 s."""
    import yaml

    from uvmms_control.scenario_reader import parse_scenario

    path = ROOT / "scenarios" / "bluerov2_station_keeping.yaml"
    d = yaml.safe_load(path.read_text())
    d["stop_time"] = stop
    d["arms"]["alpha"]["reference"] = {"q1": {"type": "step", "value": 0.3, "start": 0.1}, "q2": 0, "q3": 0, "q4": 0}
    d["sensors"] = {"enc": {"type": "encoders", "arm": "alpha", "noise": 2e-4, "seed": 16}}
    d["arms"]["alpha"]["feedback"] = "estimated"
    return parse_scenario(d, str(path))


@pytest.fixture(scope="module")
def arm_runs():
    sc = _arm_scenario(0.5)
    return sc, run_scenario_cosim(sc), run_scenario_cosim(sc), run_monolithic(sc)


def test_arm_on_its_joint_estimate_fmu_equals_monolithic(arm_runs):
    """The arm's controller reads the navigation unit's q_hat, qd_hat (uvmms_sensors/
    joint_estimator.py) through the FMUs as in the monolithic reference, to the coupling's
    difference: on the exact joints this run's q differs between the approaches by 1.7e-5 rad
    and qd by 1.9e-4 rad/s (the 0.3 rad step); on the estimate by 2.2e-5 rad and 3.6e-4 rad/s
    (the noisy torques), q_hat by 2.2e-5 rad and qd_hat by 2.8e-4 rad/s (measured): bounds
    5e-5 rad and 1e-3 rad/s. The estimate is not the exact joints (the encoders' noise is in it:
    the controller read it); two FMU runs bit-equal, the monolithic again too."""
    sc, co, co2, mono = arm_runs
    nav = mono.info["navigation"]
    names = nav["joint_names"]
    assert names == [f"{v}_alpha_{l}" for v in ("q_hat", "qd_hat") for l in range(1, 5)]
    for i, n in enumerate(names):
        assert np.abs(co.column(f"navigation.{n}") - nav["joints"][:, i]).max() <= (5e-5 if i < 4 else 1e-3), n
    q_mono = mono.q(sc.model)
    assert np.abs(q_mono[-1, 0] - 0.3) < 0.05  # (it moved to the step)
    for l in range(4):
        assert np.abs(co.column(f"alpha.q_{l + 1}") - q_mono[:, l]).max() <= 5e-5
        assert np.abs(nav["joints"][:, l] - q_mono[:, l]).max() > 1e-4  # (noise in the estimate)
    for c in [c for c in co.columns if c.startswith(("navigation.", "alpha."))]:
        assert np.array_equal(co.column(c), co2.column(c)), c
    again = run_monolithic(sc)
    assert np.array_equal(again.x, mono.x) and np.array_equal(again.info["navigation"]["joints"], nav["joints"])
