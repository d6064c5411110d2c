"""Seabed contact (uvmms_environment/contact.py, seabed.py) against analytic cases: the
static penetration of a resting sphere, dissipation, a box on a slope below and above the
friction angle, and the stiffness a held contact force allows at a step."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from uvmms_environment import contact as ct
from uvmms_environment.seabed import Seabed

G, RHO = 9.81, 1000.0


def _held_drop(model, seabed, m, vol, r, h, n_steps, z0):
    """A sphere of mass m (kg), volume vol (m^3), radius r dropped from rest at depth z0:
    the contact force sampled and held over each step h, the body integrated exactly
    in between (as a unit with a held input)."""
    gp = G * (1 - RHO * vol / m)
    p, v = np.array([0.0, 0.0, z0]), np.zeros(3)
    zs = []
    for _ in range(n_steps):
        f, _, _ = ct.point_forces(model, seabed, p[None], v[None], [r])
        a = f[0] / m + [0.0, 0.0, gp]
        p, v = p + h * v + 0.5 * h * h * a, v + h * a
        zs.append(p[2])
    return np.array(zs), gp


def test_sphere_dropped_on_the_seabed_rests_at_the_static_penetration():
    k, c, m, vol, r = 2.0e4, 150.0, 5.0, 1.0e-3, 0.1
    bed = Seabed(depth=10.0)
    zs, gp = _held_drop(ct.ContactModel(k, c, 0.5), bed, m, vol, r, 0.005, 2000, 9.5)
    assert ct.stable_held(m, k, c, 0.005)
    delta = zs[-1] + r - 10.0
    assert abs(delta / (m * gp / k) - 1) < 1e-6
    assert np.max(zs) <= 10.0 + 1e-9  # it does not tunnel through


def test_a_held_contact_stiffer_than_the_step_allows_diverges():
    """k h < 2 c is the bound (det of the held step's matrix): below it the drop settles,
    above it the penetration's oscillation grows."""
    c, m, h = 150.0, 5.0, 0.005
    kmax = ct.max_stable_stiffness(m, c, h)
    assert abs(kmax / (2 * c / h) - 1) < 1e-4
    bed = Seabed(depth=10.0)
    for k, settles in ((0.5 * kmax, True), (1.2 * kmax, False)):
        zs, gp = _held_drop(ct.ContactModel(k, c, 0.5), bed, m, 1.0e-3, 0.1, h, 3000, 9.85)
        err = np.abs(zs - (10.0 - 0.1 + m * gp / k))
        assert (np.max(err[-200:]) < 1e-6) == settles
        if not settles:
            assert np.max(err[-200:]) > 10 * np.max(err[100:300])


def _rhs_box(model, bed, m, vol, corners):
    gp = G * (1 - RHO * vol / m)

    def rhs(_t, y):
        p, v = y[:3], y[3:]
        f, _, _ = ct.point_forces(model, bed, p + corners, np.broadcast_to(v, corners.shape), np.zeros(len(corners)))
        return [*v, *(f.sum(axis=0) / m + [0.0, 0.0, gp])]
    return rhs, gp


def test_energy_never_increases_with_damping():
    """A sphere bouncing on the bottom with damping and friction (thrown sideways), the
    continuous model integrated tightly: the energy (kinetic + potential of the wet weight
    + the penalty spring's) is non-increasing, and it decreases."""
    k, c, m, vol, r = 2.0e4, 20.0, 5.0, 1.0e-3, 0.1
    model, bed = ct.ContactModel(k, c, 0.4, 1e-3), Seabed(depth=10.0, slope=(0.1, 0.05))
    gp = G * (1 - RHO * vol / m)

    def rhs(_t, y):
        f, _, _ = ct.point_forces(model, bed, y[None, :3], y[None, 3:], [r])
        return [*y[3:], *(f[0] / m + [0.0, 0.0, gp])]

    def energy(y):
        h, _ = bed.height_and_normal(y[None, :3])
        return 0.5 * m * y[3:] @ y[3:] - m * gp * y[2] + 0.5 * k * max(0.0, r - h[0]) ** 2

    sol = solve_ivp(rhs, (0, 1.0), [0, 0, 9.7, 1.0, 0.5, 0], method="DOP853", rtol=1e-11, atol=1e-12)
    e = np.array([energy(y) for y in sol.y.T])
    assert np.all(np.diff(e) <= 1e-9 * abs(e[0]))
    assert e[-1] < e[0] - 1.0


@pytest.mark.parametrize("theta_deg", [15.0, 30.0])
def test_box_on_a_slope_sticks_below_the_friction_angle_and_slides_above(theta_deg):
    """mu = 0.4 (friction angle 21.8 deg); four corner points of a box (no rotation) on a
    plane tilted theta about x. Below: it creeps at the regularisation's
    v_eps s / sqrt(1 - s^2), s = tan(theta) / mu (within 1 %: it stays, to the
    regularisation). Above: it slides with a = g' (sin(theta) - mu cos(theta)) within 1 %."""
    mu, theta = 0.4, math.radians(theta_deg)
    m, vol = 10.0, 2.0e-3
    model = ct.ContactModel(5.0e4, 500.0, mu, 1.0e-3)
    bed = Seabed(depth=10.0, slope=(theta, 0.0))
    down = np.array([0.0, math.cos(theta), math.sin(theta)])  # down the slope
    corners = np.array([sx * 0.2 * np.array([1.0, 0, 0]) + sy * 0.2 * down for sx in (-1, 1) for sy in (-1, 1)])
    rhs, gp = _rhs_box(model, bed, m, vol, corners)
    # start resting on the plane at its static penetration, at rest
    n = np.array([0.0, math.sin(theta), -math.cos(theta)])
    y0 = [0, 0, 10.0, 0, 0, 0]
    y0[:3] = np.array(y0[:3]) + n * (-m * gp * math.cos(theta) / (4 * model.stiffness))
    sol = solve_ivp(rhs, (0, 1.5), y0, method="DOP853", rtol=1e-10, atol=1e-12, dense_output=True)
    v1, v2 = sol.sol(1.0)[3:] @ down, sol.sol(1.5)[3:] @ down
    if math.tan(theta) < mu:
        s = math.tan(theta) / mu
        print('creep', v2 / (model.slip_velocity * s / math.sqrt(1 - s * s)) - 1, (sol.sol(1.5)[:3] - y0[:3]) @ down)
        assert abs(v2 / (model.slip_velocity * s / math.sqrt(1 - s * s)) - 1) < 0.01
        assert abs((sol.sol(1.5)[:3] - y0[:3]) @ down) < 2e-3  # mm: "stays"
    else:
        a = (v2 - v1) / 0.5
        print('slide', a / (gp * (math.sin(theta) - mu * math.cos(theta))) - 1)
        assert abs(a / (gp * (math.sin(theta) - mu * math.cos(theta))) - 1) < 0.01


def test_a_height_map_of_a_plane_is_that_plane_and_its_edges_hold():
    gx, gy = np.linspace(-5, 5, 6), np.linspace(-4, 4, 5)
    plane = Seabed(depth=10.0, slope=(0.1, -0.2))
    zs = np.array([[plane.depth_under(x, y) for y in gy] for x in gx])
    bed = Seabed(depth=0.0, grid_x=tuple(gx), grid_y=tuple(gy), depths=tuple(map(tuple, zs)))
    p = np.array([[0.3, -1.7, 9.0], [4.9, 3.9, 11.0], [-2.2, 0.1, 10.0]])
    h1, n1 = plane.height_and_normal(p)
    h2, n2 = bed.height_and_normal(p)
    assert np.allclose(h1, h2, atol=1e-12) and np.allclose(n1, n2, atol=1e-12)
    h3, n3 = bed.height_and_normal([[9.0, 6.0, 10.0]])  # beyond the map: the corner's depth, flat
    assert abs(h3[0] - (zs[-1, -1] - 10.0)) < 1e-12 and np.allclose(n3, [[0, 0, -1]])
