"""The joint hardware's force laws, point by point and in analytic motions
(docs/system-file.md, "Joint limits, friction and armature"; uvmms_physics.kernels.
joint_passive_forces):

    tau_p = -b qd - tau_c tanh(qd / v_s) + tau_stop,
    upper stop, delta = q - q_up > 0:  tau_stop = min(0, -k delta - c qd)
    lower stop, delta = q_lo - q > 0:  tau_stop = max(0,  k delta - c qd)

A stop only pushes (never towards its limit, on either side, whatever the damper and the
speed), and the Coulomb law's smoothing has the width v_s: the force at qd = v_s is
tanh(1) tau_c. Energy tests (test_joints.py) cannot see a stop that pulls or a friction
of the wrong width: both still dissipate. These read the force from the physics the user
gets: one joint on a fixed base with g = 0, no fluid and no other force, so that
J qdd = tau + tau_p exactly (a single joint has no velocity-product term), with J the
joint's inertia (link + armature), through the public forward dynamics and RK4 steps.
"""
import math

import numpy as np
import pytest

import uvmms_physics as up
from uvmms_physics import coarse, kernels

M_LINK, R_COG, I_ZZ = 2.0, 0.2, 0.01
J_REV = I_ZZ + M_LINK * R_COG ** 2  # kg m^2, revolute about the vertical z
J_PRI = M_LINK  # kg, prismatic along z


def _one_joint(jtype, **hw):
    link = {"mass": M_LINK, "inertia": [0.005, 0.01, I_ZZ], "center_of_gravity": [R_COG, 0, 0], "volume": 0.0,
            "linear_damping": [0.0] * 3, "angular_damping": [0.0] * 3}
    d = {"format": "uvmms-system/1", "name": "hw_laws", "environment": {"gravity": 0.0},
         "vehicle": {"fixed": True, "body": {"mass": 10.0, "inertia": [0.2, 0.3, 0.3],
                                              "center_of_gravity": [0, 0, 0], "volume": 0.01}},
         "manipulators": [{"name": "arm", "joints": [{"type": jtype, "link": link, **hw}],
                           "end_effector": [0.1, 0, 0]}]}
    m = up.build_model(up.parse_system(d, "hw_laws.yaml"))
    return m, up.create_data(m)


def _passive_force(model, data, J, q, qd, tau=0.0):
    """tau_p = J qdd - tau from the forward dynamics at (q, qd)."""
    z = np.zeros(3), np.array([1.0, 0, 0, 0]), np.zeros(6)
    _, qdd = up.forward_dynamics(model, data, *z, [q], [qd], [tau], np.zeros(6))
    return J * qdd[0] - tau


JOINTS = [("revolute", J_REV), ("prismatic", J_PRI)]
# speeds from crawling to fast (rad/s or m/s), both directions; penetrations 0.1 mm .. 5 cm
SPEEDS = [-20.0, -3.0, -0.7, -0.05, -1e-3, 0.0, 1e-3, 0.05, 0.7, 3.0, 20.0]
DEPTHS = [1e-4, 1e-3, 0.01, 0.05]


@pytest.mark.parametrize("jtype,J", JOINTS)
def test_a_stop_only_pushes_on_either_side_with_damping_and_at_speed(jtype, J):
    """Upper stop: the force is never positive (towards q_up and beyond), lower stop: never
    negative; both equal the law above, so in contact and moving out faster than k delta / c
    the force is exactly 0 (the damper does not pull), and moving in it is spring plus
    damper. Inside [q_lo, q_up] it is exactly 0. Tolerance 1e-9 relative to the law's
    magnitude plus 1e-12 (the forward dynamics' rounding on J qdd; measured 3e-16)."""
    k, c, lo, hi = 1e4, 200.0, -0.3, 0.4  # a stiff damper: c |qd| > k delta for most cases
    model, data = _one_joint(jtype, limits={"lower": lo, "upper": hi, "stiffness": k, "damping": c})
    pulled_out = {"upper": 0, "lower": 0}
    for delta in DEPTHS:
        for qd in SPEEDS:
            f_up = _passive_force(model, data, J, hi + delta, qd)
            want_up = min(0.0, -k * delta - c * qd)
            assert f_up <= 1e-12, (delta, qd, f_up)  # never towards the upper limit
            assert abs(f_up - want_up) <= 1e-9 * max(1.0, abs(want_up)), (delta, qd, f_up, want_up)
            f_lo = _passive_force(model, data, J, lo - delta, qd)
            want_lo = max(0.0, k * delta - c * qd)
            assert f_lo >= -1e-12, (delta, qd, f_lo)  # never towards the lower limit
            assert abs(f_lo - want_lo) <= 1e-9 * max(1.0, abs(want_lo)), (delta, qd, f_lo, want_lo)
            pulled_out["upper"] += -k * delta - c * qd > 0  # cases where an unclamped damper would pull
            pulled_out["lower"] += k * delta - c * qd < 0
    assert pulled_out["upper"] >= 8 and pulled_out["lower"] >= 8  # the clamp's branch was exercised, both sides
    for q in (lo + 1e-9, 0.0, hi - 1e-9):
        for qd in SPEEDS:
            assert _passive_force(model, data, J, q, qd) == 0.0


def _rebound_speed(J, k, c, v0):
    """The exit speed of an overdamped contact under the law above, hit at speed v0 from
    inside (delta(0) = 0): the linear spring-damper J delta'' = -k delta - c delta' until its
    force reaches 0 (delta'' = 0, at t* = ln(r1^2 / r2^2) / (r2 - r1), r1,2 the roots of
    J r^2 + c r + k), then no force at all (the clamp), so the joint leaves at delta'(t*)."""
    disc = math.sqrt(c * c - 4 * J * k)
    r1, r2 = (-c + disc) / (2 * J), (-c - disc) / (2 * J)
    t = math.log(r1 ** 2 / r2 ** 2) / (r2 - r1)
    return -v0 * (r1 * math.exp(r1 * t) - r2 * math.exp(r2 * t)) / (r1 - r2), t


@pytest.mark.parametrize("side", ["upper", "lower"])
def test_a_joint_rebounds_from_a_stop_with_a_stiff_damper(side):
    """A prismatic joint reaching its stop at v0 = 0.5 m/s, the stop's damper 3 times critical
    (k = 2e3 N/m, c = 3 * 2 sqrt(k J) = 379 N s/m), leaves it again at the analytic exit
    speed (_rebound_speed: 0.01188 m/s, the clamp reached 39 ms into the contact) and keeps
    that speed outside (no force there): after 0.3 s it is back inside the range. A stop
    whose damper pulled would hold the joint against its limit (exit speed 0). RK4 at
    0.1 ms: the kink at the clamp costs O(h): measured error 3.8e-5 m/s at 0.1 ms (3.8e-4
    at 1 ms), bound 2e-4 m/s."""
    k, J, v0, q_stop = 2e3, J_PRI, 0.5, 0.01
    c = 3 * 2 * math.sqrt(k * J)
    model, data = _one_joint("prismatic", limits={"lower": -q_stop, "upper": q_stop, "stiffness": k, "damping": c})
    s = 1.0 if side == "upper" else -1.0
    x = coarse.initial_state(model, q=[s * q_stop], qd=[s * v0])  # at the stop, moving into it
    w0, fee, z3 = np.zeros(6), np.zeros((1, 6)), np.zeros((model.nb, 3))
    kernels.rk4_steps_t(model.kernel, data.kernel, x, 1e-4, 3000, np.zeros(1), w0, fee, z3, z3)  # 0.3 s
    want, t_clamp = _rebound_speed(J, k, c, v0)
    assert abs(want - 0.01188) < 1e-5 and abs(t_clamp - 0.0394) < 1e-4
    assert abs(x[13]) < q_stop, x[13]  # back inside the range
    assert abs(-s * x[14] - want) <= 2e-4, (x[14], want)


@pytest.mark.parametrize("jtype,J", JOINTS)
def test_coulomb_smoothing_has_the_stated_width(jtype, J):
    """b = 0, tau_c = 2.5, v_s = 0.04: the friction force is -tau_c tanh(qd / v_s), odd in
    qd; at qd = v_s it is tanh(1) tau_c = 0.7616 tau_c against the motion, at 3 v_s
    tanh(3) tau_c, and far beyond v_s it is the full Coulomb level. Tolerance 1e-12
    relative (rounding; measured 0 to 2e-16)."""
    tc, vs = 2.5, 0.04
    model, data = _one_joint(jtype, friction={"coulomb": tc, "smoothing_velocity": vs})
    for mult, want in ((1.0, math.tanh(1.0)), (3.0, math.tanh(3.0)), (0.25, math.tanh(0.25)), (1e3, 1.0)):
        for sgn in (1.0, -1.0):
            f = _passive_force(model, data, J, 0.1, sgn * mult * vs)
            assert abs(f - (-sgn * tc * want)) <= 1e-12 * tc, (mult, sgn, f, -sgn * tc * want)
    assert _passive_force(model, data, J, 0.1, 0.0) == 0.0


def test_viscous_and_coulomb_friction_add_and_oppose_the_motion():
    """b qd and the Coulomb term add, each against the motion, for either direction; the
    joint force tau passes through unchanged (tau_p = J qdd - tau)."""
    b, tc, vs = 0.7, 1.2, 0.1
    model, data = _one_joint("revolute", friction={"viscous": b, "coulomb": tc, "smoothing_velocity": vs})
    for qd in (-2.0, -0.1, 0.03, 0.1, 5.0):
        for tau in (0.0, 3.0, -1.5):
            f = _passive_force(model, data, J_REV, -0.2, qd, tau)
            want = -b * qd - tc * math.tanh(qd / vs)
            assert abs(f - want) <= 1e-12 * max(1.0, abs(want)), (qd, tau, f, want)


def test_a_braked_joint_stops_in_the_coulomb_time():
    """Coulomb friction alone (tau_c = 0.9 N m, v_s = 0.05 rad/s) on the revolute joint turning
    at qd0 = 4 rad/s: while |qd| >> v_s the deceleration is tau_c / J = 10 rad/s^2, so
    qd(t) = qd0 - tau_c t / J (at qd >= 2 rad/s, tanh(qd / v_s) = 1 in double precision), and
    the joint stops near t = J qd0 / tau_c = 0.4 s, then decays within v_s with the time
    constant J v_s / tau_c = 5 ms. RK4 at 1 ms on a linear ramp is exact up to rounding:
    measured 0 at 0.2 s, bound 1e-10 rad/s; at 1 s it turns at less than 1e-6 rad/s
    (measured 0). A smoothing of the wrong width (tanh(qd v_s): a viscous b = tau_c v_s)
    would leave it turning at 2.4 rad/s."""
    tc, vs, qd0 = 0.9, 0.05, 4.0
    model, data = _one_joint("revolute", friction={"coulomb": tc, "smoothing_velocity": vs})
    x = coarse.initial_state(model, qd=[qd0])
    w0, fee, z3 = np.zeros(6), np.zeros((1, 6)), np.zeros((model.nb, 3))
    kernels.rk4_steps_t(model.kernel, data.kernel, x, 1e-3, 200, np.zeros(1), w0, fee, z3, z3)
    assert abs(x[14] - (qd0 - tc * 0.2 / J_REV)) <= 1e-10, x[14]
    kernels.rk4_steps_t(model.kernel, data.kernel, x, 1e-3, 800, np.zeros(1), w0, fee, z3, z3)
    assert abs(x[14]) < 1e-6, x[14]
