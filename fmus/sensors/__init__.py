"""Sensor and estimator units: thin FMU adapters over :mod:`uvmms_sensors`."""
