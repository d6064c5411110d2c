"""Bad sensor and estimator input in a scenario file: each stops with one line naming the
file, the field and what was expected (docs/sensors.md)."""
from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from uvmms_control.scenario_reader import parse_scenario
from uvmms_control.scenario_spec import ScenarioFileError
from uvmms_sensors.defaults import DEFAULT_SENSORS

ROOT = Path(__file__).resolve().parents[1]
SRC = "bad_sensors.yaml"


def _base():
    d = yaml.safe_load((ROOT / "scenarios" / "bluerov2_station_keeping_estimated.yaml").read_text())
    d["system"] = str(ROOT / "systems" / "bluerov2_heavy.yaml")
    d["sensors"] = copy.deepcopy(DEFAULT_SENSORS)
    return d


def _problems(edit):
    d = _base()
    edit(d)
    with pytest.raises(ScenarioFileError) as info:
        parse_scenario(d, SRC, base_dir=ROOT / "scenarios")
    exc = info.value
    for line in str(exc).splitlines():
        assert line.startswith(f"{SRC}: ")
    return exc.problems


def _set(path, value):
    def edit(d):
        node = d
        keys = path.split(".")
        for k in keys[:-1]:
            node = node[k]
        node[keys[-1]] = value
    return edit


def _drop(path):
    def edit(d):
        node = d
        keys = path.split(".")
        for k in keys[:-1]:
            node = node[k]
        del node[keys[-1]]
    return edit


CASES = [
    # (edit, field, words in the message)
    (_set("sensors.dvl.frame", "mast"), "sensors.dvl.frame", ["unknown frame 'mast'", "'alpha.base'", "'vehicle'"]),
    (_set("sensors.depth.noise", -1.0), "sensors.depth.noise", ["non-negative", "-1.0"]),
    (_set("sensors.imu.gyro.noise_density", -7e-5), "sensors.imu.gyro.noise_density", ["non-negative"]),
    (_set("sensors.dvl.rate", 200.0), "sensors.dvl.rate", ["above the control rate 100 Hz"]),
    (_set("sensors.dvl.rate", 3.0), "sensors.dvl.rate", ["whole number of control steps"]),
    (_set("sensors.usbl.latency", 0.215), "sensors.usbl.latency", ["whole number of control steps"]),
    (_set("sensors.usbl.latency", -0.1), "sensors.usbl.latency", ["non-negative"]),
    (_set("sensors.imu.seed", -3), "sensors.imu.seed", ["integer >= 0"]),
    (_set("sensors.imu.seed", 1.5), "sensors.imu.seed", ["integer >= 0"]),
    (_set("sensors.imu.type", "lidar"), "sensors.imu.type", ["unknown sensor type 'lidar'", "'imu'"]),
    (_drop("sensors.imu.type"), "sensors.imu.type", ["unknown sensor type None"]),
    (_set("sensors.depth.colour", "red"), "sensors.depth.colour", ["unknown key"]),
    (_set("sensors.imu.gyro.bias_model", "flicker"), "sensors.imu.gyro.bias_model", ["unknown value 'flicker'"]),
    (_drop("sensors.imu.accel.correlation_time"), "sensors.imu.accel.correlation_time", ["needs correlation_time"]),
    (_set("sensors.imu.accel.correlation_time", 0.0), "sensors.imu.accel.correlation_time", ["positive"]),
    (_set("sensors.imu.gyro.scale_factor", -1.5), "sensors.imu.gyro.scale_factor", ["fraction > -1"]),
    (_set("sensors.imu.accel.range", -2.0), "sensors.imu.accel.range", ["positive"]),
    (_set("sensors.dvl.beam_angle", 2.0), "sensors.dvl.beam_angle", ["(0, pi/2)"]),
    (_set("sensors.dvl.max_altitude", 0.01), "sensors.dvl.max_altitude", ["max_altitude > min_altitude"]),
    (_set("sensors.usbl.transceiver", [1, 2]), "sensors.usbl.transceiver", ["list of 3 numbers"]),
    (_set("sensors.depth.position", "here"), "sensors.depth.position", ["list of 3 numbers"]),
    (_set("sensors.enc", {"type": "encoders", "arm": "gripper"}), "sensors.enc.arm", ["unknown arm 'gripper'",
                                                                                       "['alpha']"]),
    (_set("sensors.ft", {"type": "force_torque", "frame": "vehicle"}), "sensors.ft.frame",
     ["arm's mounting frame", "'alpha.base'"]),
    (_set("sensors", "all"), "sensors", ["expected 'default' or a mapping"]),
    (_set("sensors.gps", {"type": "gnss", "noise": 1.0, "range_noise": 0.01}), "sensors.gps.range_noise",
     ["unknown key"]),
    (_set("sensors.gps", {"type": "gnss", "noise_vertical": -2.0}), "sensors.gps.noise_vertical", ["non-negative"]),
    (_set("estimator", {"imu": "dvl"}), "estimator.imu", ["the name of an IMU", "'dvl'"]),
    (_set("estimator", {"aiding": ["dvl", "sonar"]}), "estimator.aiding[1]", ["unknown sensor 'sonar'"]),
    (_set("estimator", {"tuning": 0}), "estimator.tuning", ["positive"]),
    (_set("estimator", {"initial_std": {"heading": 1}}), "estimator.initial_std.heading", ["unknown key"]),
    (_set("vehicle_controller.feedback", "measured"), "vehicle_controller.feedback",
     ["unknown value 'measured'", "'estimated'"]),
    (_drop("sensors"), "vehicle_controller.feedback", ["needs sensors"]),
]


@pytest.mark.parametrize("edit, field, words", CASES, ids=[c[1] + ":" + c[2][0][:20] for c in CASES])
def test_bad_sensor_input_names_file_and_field(edit, field, words):
    problems = _problems(edit)
    msgs = [m for f, m in problems if f == field]
    assert msgs, f"no problem at {field}: {problems}"
    for w in words:
        assert w in msgs[0], (w, msgs[0])


def test_good_default_suite_parses():
    sc = parse_scenario(_base(), SRC, base_dir=ROOT / "scenarios")
    nav = sc.navigation
    assert [s.name for s in nav.sensors] == list(DEFAULT_SENSORS)
    assert nav.estimator.imu == "imu" and nav.estimator.aiding == ("dvl", "depth", "compass", "usbl")
    assert nav.estimator.feedback
