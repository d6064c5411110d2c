"""uvmms_sensors: navigation and arm sensors and the state estimator, as a library.

Sensor models (IMU, depth, compass, DVL, USBL, joint encoders, wrist force/torque) with
their rates, latencies and seeded noise, and the estimator that fuses them. Never imports
fmpy or pythonfmu: the sensor FMUs (``fmus/sensors/``), the monolithic reference and the
tests use the same models.
"""
