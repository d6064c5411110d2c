"""The navigation FMU (fmus/sensors/navigation.py) against the monolithic reference: same
seeds, same sensor outputs and estimate to the coupling tolerance; two FMU runs bit-equal.
1 s of the BlueROV2 station-keeping scenario on the estimate (real FMUs, real fmpy)."""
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
                           "force": {"noise_density": 0.05, "bias": 0.1}, "torque": {"noise_density": 5e-3}}}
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
        tol = {"imu": 1e-4, "ft": 1e-3}.get(name.split(".")[0], 1e-5)
        assert np.abs(a - b).max() <= tol, name
        assert np.abs(b).max() > 0 or name.startswith("dvl.altitude"), name  # (each measured something)
    for j, col in enumerate(("p_hat_1", "p_hat_2", "p_hat_3")):
        assert np.abs(co.column(f"navigation.{col}") - nav["estimate"][:, j]).max() <= 1e-5
    # the USBL's fix at t = 0.2 s (latency 0.2 s) is out in both, at the same row
    u = co.column("navigation.usbl_valid")
    assert u[19] == 0 and u[20] == 1 and np.array_equal(u, nav["measurements"][:, nav["measurement_names"].index(
        "usbl.valid")])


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
