"""The hand check's joint and thrust rows (uvmms validate) against analytic cases."""
import math

import numpy as np
import pytest

import uvmms_physics as up
from uvmms_physics.hand_check import format_hand_check, hand_check, thrust_capacity

G = 9.81


def _pendulum(fixed=True, rho=1000.0, volume=0.1e-3, effort=None):
    """A fixed vehicle with one link whose joint axis is horizontal (alpha = pi/2 turns z1
    to -y of A): at q = 0 the link points along x1, horizontal."""
    joint = {"type": "revolute", "dh": {"alpha": "pi/2"},
             "link": {"mass": 0.5, "inertia": [1e-4, 2e-3, 2e-3], "center_of_gravity": [0.2, 0, 0], "volume": volume}}
    if effort is not None:
        joint["effort_limit"] = effort
    return up.parse_system({"format": "uvmms-system/1", "environment": {"fluid_density": rho},
                            "vehicle": {"fixed": fixed, "body": {"mass": 10.0, "inertia": [0.2, 0.3, 0.3],
                                                                 "center_of_gravity": [0, 0, 0], "volume": 0.0}},
                            "manipulators": [{"name": "arm", "end_effector": [0.3, 0, 0], "joints": [joint]}]})


def test_static_torque_of_a_horizontal_link_and_its_effort_limit():
    """tau = (m - rho V) g r holds a horizontal link; above the effort limit it is flagged."""
    spec = _pendulum(effort=1.0)
    (jc,) = hand_check(spec).joints
    want = (0.5 - 1000 * 0.1e-3) * G * 0.2  # 0.785 N m
    assert abs(jc.tau_static) == pytest.approx(want, rel=1e-12)
    assert "above the effort limit" not in format_hand_check(hand_check(spec))
    assert "above the effort limit" in format_hand_check(hand_check(_pendulum(effort=0.7)))


def test_effective_inertia_and_the_pendulums_period():
    """A link hanging from a fixed vehicle: J = I_zz + m r^2 (+ the paper's added mass rho V
    r^2, acting at the CoG), its period 2 pi sqrt(J / ((m - rho V) g r)). The hanging state is
    q = 0 with the link along x1 turned down: alpha = 0 on a horizontal axis needs the
    attachment turned, so the pendulum is rolled with rpy."""
    from uvmms_physics import spatial
    # A's x axis down (+z of the vehicle), its z axis (the joint) along the vehicle's x
    rpy = spatial.rpy_from_rot(np.array([[0.0, 0, 1], [0, -1, 0], [1, 0, 0]])).tolist()
    spec = up.parse_system({"format": "uvmms-system/1", "environment": {"fluid_density": 1000.0},
                            "vehicle": {"fixed": True, "body": {"mass": 10.0, "inertia": [0.2, 0.3, 0.3],
                                                                "center_of_gravity": [0, 0, 0], "volume": 0.0}},
                            "manipulators": [{"name": "arm", "end_effector": [0.3, 0, 0],
                                              "attachment": {"rpy": rpy},
                                              "joints": [{"type": "revolute", "link": {
                                                  "mass": 0.5, "inertia": [1e-4, 2e-3, 2e-3],
                                                  "center_of_gravity": [0.2, 0, 0], "volume": 0.1e-3}}]}]})
    (jc,) = hand_check(spec).joints
    J = 2e-3 + (0.5 + 0.1) * 0.2 ** 2
    assert jc.J_locked == pytest.approx(J, rel=1e-9) and jc.J_free == pytest.approx(J, rel=1e-9)
    K = (0.5 - 0.1) * G * 0.2
    assert jc.stiffness == pytest.approx(K, rel=1e-6)  # central differences: 1e-6
    assert jc.period == pytest.approx(2 * math.pi * math.sqrt(J / K), rel=1e-6)


def test_thrust_capacity_of_the_minimal_example():
    """docs/system-file.md's minimal example: two surge thrusters at y = -+0.1 m and two
    vertical ones at x = -+0.15 m, -40..50 N each. A pure surge force needs u1 = u2 (no yaw
    moment): -80..100 N; the same for heave; a pure yaw moment 0.1 (u2 - u1) with u1 + u2 = 0:
    -4..4 N m; no sway or roll at all."""
    T = np.array([[1, 1, 0, 0], [0, 0, 0, 0], [0, 0, 1, 1], [0, 0, 0, 0], [0, 0, -0.15, 0.15], [-0.1, 0.1, 0, 0]])
    cap = thrust_capacity(T, np.full(4, -40.0), np.full(4, 50.0))
    assert cap[0] == pytest.approx((-80.0, 100.0), abs=1e-9)
    assert cap[2] == pytest.approx((-80.0, 100.0), abs=1e-9)
    assert cap[5] == pytest.approx((-8.0, 8.0), abs=1e-9)  # u2 = -u1 within -40..40: 0.1 * 2 * 40
    assert cap[1] == (0.0, 0.0) and cap[3] == (0.0, 0.0)
    assert thrust_capacity(T, np.full(4, -np.inf), np.full(4, 50.0))[0] == (-math.inf, math.inf)
    assert thrust_capacity(np.zeros((6, 0)), np.zeros(0), np.zeros(0)) is None
