"""The default sensor suite (``sensors: default`` in a scenario file): a BlueROV2-class
vehicle's navigation sensors, numbers taken from the datasheets of the parts such a
vehicle carries (rounded; SI units; docs/sensors.md lists them):

- IMU: a consumer MEMS 6-axis part (InvenSense ICM-20602 class): gyro noise 4 mdps/sqrt(Hz)
  = 7.0e-5 rad/s/sqrt(Hz), +-2000 dps; accelerometer 100 ug/sqrt(Hz) = 9.8e-4 m/s^2/sqrt(Hz),
  +-16 g; bias instability about 10 deg/h and 0.1 mg (Gauss-Markov, 100 s); at the control rate.
- depth: a 30 bar pressure cell (MS5837-30BA class): 0.2 mbar = 20 Pa resolution and noise, 10 Hz.
- compass: a calibrated magnetometer heading, 0.5 deg noise, 10 Hz.
- DVL: Water Linked A50 class, 4 beams at 22.5 deg, 4 Hz, 2 mm/s per beam, 0.05 - 50 m altitude.
- USBL: Water Linked Underwater GPS class, 1 Hz, 0.2 s latency, 5 cm + 1 % of slant range,
  transceiver 20 m astern of the start at the surface.
"""
from __future__ import annotations

import math

DEFAULT_SENSORS = {
    "imu": {"type": "imu", "frame": "vehicle", "position": [0.0, 0.0, 0.0], "rpy": [0.0, 0.0, 0.0],
            "rate": "control", "latency": 0.0, "seed": 1,
            "gyro": {"noise_density": 7.0e-5, "bias_model": "gauss_markov", "bias_instability": 5.0e-5,
                     "correlation_time": 100.0, "range": math.radians(2000.0)},
            "accel": {"noise_density": 9.8e-4, "bias_model": "gauss_markov", "bias_instability": 1.0e-3,
                      "correlation_time": 100.0, "range": 16 * 9.81}},
    "depth": {"type": "depth", "frame": "vehicle", "position": [0.0, 0.0, 0.0], "rate": 10.0, "latency": 0.0,
              "seed": 2, "noise": 20.0, "resolution": 20.0},
    "compass": {"type": "compass", "frame": "vehicle", "rate": 10.0, "latency": 0.0, "seed": 3,
                "noise": math.radians(0.5)},
    "dvl": {"type": "dvl", "frame": "vehicle", "position": [0.0, 0.0, 0.1], "rate": 4.0, "latency": 0.0, "seed": 4,
            "noise": 2.0e-3, "beam_angle": math.radians(22.5), "min_altitude": 0.05, "max_altitude": 50.0},
    "usbl": {"type": "usbl", "frame": "vehicle", "position": [0.0, 0.0, -0.1], "rate": 1.0, "latency": 0.2,
             "seed": 5, "noise": 0.05, "range_noise": 0.01, "transceiver": [-20.0, 0.0, 0.0]},
}
