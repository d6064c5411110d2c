"""A run's sensor outputs as ROS 2 sensor messages: each IMU of the scenario as
sensor_msgs/Imu and each depth (pressure) sensor as sensor_msgs/FluidPressure, from the
recorded measurements (``navigation.<sensor>_<value>``: with their noise, bias, rate and
latency), one message per sample, stamped at the sample's time.

The sample behind a row: a sensor of rate f (every n = 1 / (f h) control ticks) and latency
m ticks shows at tick k the sample of tick n j, j = floor((k - m) / n) (k >= m; before it: no
measurement yet, no message). An IMU (as a force/torque sensor) samples the acceleration
over the step from its tick (docs/sensors.md), so its sample of tick n j shows from tick
n j + m + 1 on. A message is written at the first row that shows a new sample: header
stamp = the sample's time t0 + n j h, log time = the row's (when the measurement was out).
A record interval coarser than the sensor's period skips samples (only what the CSV holds
is exported).

Frames: each sensor has its own frame ``<sensor>`` (its axes: the scenario's ``position``
and ``rpy`` on the body it is fixed on), a child of ``vehicle`` or of ``<arm>_link<l>``,
published once on /tf_static.

The sensors' types, rates and latencies come from the scenario file that ``metadata.json``
names (checked against its sha256 at the run); the values from the CSV.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .messages import BASE, MissingSignal

KINDS = ("imu", "depth")  # sensors with a standard ROS 2 message here


@dataclass
class SensorTopic:
    name: str
    kind: str
    topic: str
    msgtype: str
    cols: list  # the CSV columns of its values, in the model's output order
    every: int
    delay: int  # ticks from the sample to the row that first shows it
    parent: str  # its TF parent frame
    r: np.ndarray  # (3,) m, in the parent
    R: np.ndarray  # (3,3) sensor axes to the parent's
    variances: np.ndarray  # white-noise variance per sample of each value (units^2)


def scenario_sensors(meta: dict, meta_path: Path, err):
    """(scenario, its sensors with a message type) of a run; ``err(msg)`` raises. None
    when the scenario has no sensors."""
    from uvmms.results import sha256
    from uvmms_control.scenario_reader import ScenarioFileError, load_scenario

    path = meta.get("scenario")
    if not path or not Path(path).is_file():
        err(f"{meta_path}: field 'scenario': {path!r} is not a file (the run records sensor outputs: their "
            "rates and latencies come from its scenario file)")
    if meta.get("scenario_sha256") and sha256(path) != meta["scenario_sha256"]:
        err(f"{meta_path}: field 'scenario': {path} changed since the run (sha256 differs); the sensor messages "
            "need the run's sensor rates and latencies")
    try:
        sc = load_scenario(path)
    except ScenarioFileError as exc:
        err(f"{meta_path}: field 'scenario': {exc}")
    nav = sc.navigation
    return sc, [s for s in (nav.sensors if nav is not None else ()) if s.model.kind in KINDS]


def layout(columns: list[str], scenario, sensors) -> list[SensorTopic]:
    """The topic of each IMU and depth sensor; MissingSignal when its columns are not in the CSV."""
    at = {c: i for i, c in enumerate(columns)}
    out = []
    m = scenario.model
    for s in sensors:
        names = [f"navigation.{s.name}_{o}" for o in s.model.outputs]
        missing = [n for n in names if n not in at]
        if missing:
            raise MissingSignal(f"signals.csv has no column {missing[0]!r} (sensor {s.name!r} of the scenario)")
        mo, T = s.model.mount, s.timing.period
        body = int(mo.body)
        if body == 0:
            parent = BASE
        else:
            k = int(m.arm_of[body])
            parent = f"{m.spec.arms[k].name}_link{body - int(m.arm_lo[k]) + 1}"
        if s.model.kind == "imu":
            g, a = s.model.gyro, s.model.accel
            var = np.array([g.noise_density ** 2 / T + g.resolution ** 2 / 12] * 3
                           + [a.noise_density ** 2 / T + a.resolution ** 2 / 12] * 3)
            topic, mt, delay = f"/sensors/{s.name}/imu", "sensor_msgs/msg/Imu", s.timing.delay + 1
        else:
            e = s.model.pressure
            var = np.array([e.noise_density ** 2 / T + e.resolution ** 2 / 12, math.nan])
            topic, mt, delay = f"/sensors/{s.name}/pressure", "sensor_msgs/msg/FluidPressure", s.timing.delay
        out.append(SensorTopic(s.name, s.model.kind, topic, mt, [at[n] for n in names], s.timing.every, delay,
                               parent, np.asarray(mo.r, float), np.asarray(mo.R_vs, float), var))
    return out


class SensorMessages:
    """Builds the sensor messages of one row (``messages(row)`` -> [(topic, message)])."""

    def __init__(self, topics: list[SensorTopic], rows_builder, t0: float, step_size: float):
        self.topics, self.b, self.t0, self.h = topics, rows_builder, float(t0), float(step_size)
        self.last = {s.name: None for s in topics}

    def static_transforms(self, t):
        return [self.b.transform(t, s.parent, s.name, s.R, s.r) for s in self.topics]

    def messages(self, row: np.ndarray) -> list[tuple[str, object]]:
        T, out = self.b.T, []
        k = int(round((float(row[0]) - self.t0) / self.h))
        for s in self.topics:
            if k < s.delay:
                continue
            j = (k - s.delay) // s.every  # the sample shown at this row
            if j == self.last[s.name]:
                continue
            self.last[s.name] = j
            hdr = self.b.header(self.t0 + j * s.every * self.h, s.name)
            y = row[s.cols]
            if s.kind == "imu":
                not_given = np.zeros(9)
                not_given[0] = -1.0
                out.append((s.topic, T["sensor_msgs/msg/Imu"](
                    header=hdr, orientation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
                    orientation_covariance=not_given, angular_velocity=self.b.vec(y[:3]),
                    angular_velocity_covariance=np.diag(s.variances[:3]).ravel(),
                    linear_acceleration=self.b.vec(y[3:6]),
                    linear_acceleration_covariance=np.diag(s.variances[3:6]).ravel())))
            else:
                out.append((s.topic, T["sensor_msgs/msg/FluidPressure"](header=hdr, fluid_pressure=float(y[0]),
                                                                       variance=float(s.variances[0]))))
        return out
