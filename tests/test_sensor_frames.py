"""Sensors on an arm's links and end effector (frames ``<arm>.link<l>``, ``<arm>.end_effector``):
the IMU sees the link's angular velocity and the specific force at its point, the joints'
motion included; the DVL its point's velocity over ground. Checked against a lever-arm
analytic case (1e-12) and finite differences of the point's pose from the forward
kinematics along a trajectory of the vehicle and every joint (1e-6)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from uvmms_physics import build_model, spatial
from uvmms_physics.model import create_data
from uvmms_physics.system_file import FieldReader, load_system_file
from uvmms_physics.dynamics import forward_kinematics
from uvmms_sensors import kinematics as kin
from uvmms_sensors.config import frames, read_sensors
from uvmms_sensors.models import Motion

ROOT = Path(__file__).resolve().parents[1]
G = 9.81


@pytest.fixture(scope="module")
def model():
    return build_model(load_system_file(ROOT / "systems" / "bluerov2_heavy.yaml"))


def _sensor(model, s):
    rd = FieldReader("frames.yaml")
    (spec,) = read_sensors(rd, {"x": s}, model, 0.01)
    assert not rd.problems, rd.problems
    return spec.model


def _truth(model, sensor, m: Motion):
    return sensor.truth(Motion(**{**m.__dict__, "links": kin.link_motion(model, create_data(model), m)}))


def test_frames_are_every_link_and_the_end_effector(model):
    fr = frames(model)
    assert list(fr) == ["vehicle", "alpha.base"] + [f"alpha.link{l}" for l in range(1, 5)] + ["alpha.end_effector"]
    assert [fr[f"alpha.link{l}"][0] for l in range(1, 5)] == [1, 2, 3, 4]
    b, r, R = fr["alpha.end_effector"]
    assert b == 4 and np.array_equal(r, model.r_ee[0]) and np.array_equal(R, np.eye(3))


@pytest.mark.parametrize("frame, joint", [("alpha.link1", 0), ("alpha.end_effector", 3)])
def test_lever_arm_on_a_spinning_joint(model, frame, joint):
    """The vehicle at rest and level, only joint ``joint`` turning (rate w, acceleration a): an
    IMU at r in the link's frame reads the gyro w e_z (the joint axis is the link's z,
    modified DH) and the specific force a e_z x r + w e_z x (w e_z x r) - R_l^T [0, 0, g],
    to 1e-12."""
    pos, w, a = np.array([0.07, -0.03, 0.05]), 1.7, -0.6
    imu = _sensor(model, {"type": "imu", "frame": frame, "position": pos.tolist()})
    q = np.array([0.3, 1.1, -0.4, 0.8])
    qd, qdd = np.zeros(4), np.zeros(4)
    qd[joint], qdd[joint] = w, a
    m = Motion(p=np.zeros((1, 3)), R=np.eye(3)[None], nu=np.zeros((1, 6)), nu_dot=np.zeros((1, 6)), q=q[None],
               qd=qd[None], qdd=qdd[None])
    y = _truth(model, imu, m)[0]
    r = imu.mount.r
    assert frame != "alpha.end_effector" or np.array_equal(r, model.r_ee[0] + pos)
    k = forward_kinematics(model, create_data(model), np.zeros(3), np.array([1.0, 0, 0, 0]), np.zeros(6), q, qd)
    Rl = k.R[imu.mount.body]
    ez = np.array([0.0, 0.0, 1.0])
    f = a * np.cross(ez, r) + w * np.cross(ez, w * np.cross(ez, r)) - Rl.T @ [0.0, 0.0, G]
    assert np.abs(y[:3] - w * ez).max() <= 1e-12
    assert np.abs(y[3:] - f).max() <= 1e-12
    assert np.linalg.norm(w * np.cross(ez, w * np.cross(ez, r))) > 0.1  # (the lever arm's term is there)


def _trajectory(model, t):
    """A smooth motion of the vehicle (a fixed-axis turn, a constant world acceleration) and
    of every joint (quadratic), at time t: (p, R, nu, nu_dot, q, qd, qdd)."""
    axis = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    th, thd, thdd = 0.2 + 0.9 * t + 0.5 * 0.7 * t ** 2, 0.9 + 0.7 * t, 0.7
    R0 = spatial.rot_from_rpy(0.1, -0.2, 0.4)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    R = R0 @ (np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K)
    V, A = np.array([0.4, -0.2, 0.1]), np.array([0.3, 0.5, -0.8])
    p = np.array([1.0, 2.0, 3.0]) + V * t + 0.5 * A * t ** 2
    pd = V + A * t
    w = thd * axis  # R = R0 exp([axis]x th): R^T dR/dt = [axis]x thd, the body rate thd axis (vehicle axes)
    v = R.T @ pd
    wd = thdd * axis
    vd = R.T @ A - np.cross(w, v)
    q0, qd0, qdd0 = np.array([0.3, 1.1, -0.4, 0.8]), np.array([0.5, -0.9, 1.3, 2.0]), np.array([-0.7, 0.4, 1.1, -1.5])
    return (p, R, np.concatenate([w, v]), np.concatenate([wd, vd]), q0 + qd0 * t + 0.5 * qdd0 * t ** 2,
            qd0 + qdd0 * t, qdd0)


def _pose(model, data, t, body, r):
    p, R, nu, _, q, qd, _ = _trajectory(model, t)
    k = forward_kinematics(model, data, p, spatial.rot_to_quat(R), nu, q, qd)
    return k.p[body] + k.R[body] @ r, k.R[body]


@pytest.mark.parametrize("frame", ["alpha.link2", "alpha.link4", "alpha.end_effector"])
def test_imu_and_dvl_on_a_link_equal_finite_differences(model, frame):
    """Along the trajectory (vehicle turning and accelerating, every joint accelerating), the
    IMU's gyro equals vee(R_s^T dR_s/dt) and its specific force R_s^T (d2x/dt2 - g) of the
    point x(t) = p_l + R_l r from the forward kinematics (central differences, step 1e-4 s:
    truncation ~1e-8 (2.4e-6 at 1e-3 s: rates of 3-4 rad/s), rounding of the second difference
    ~eps |x| / d^2 ~ 1e-7), and the DVL's beams the point's velocity dx/dt
    along them: to 1e-6."""
    data = create_data(model)
    pos, rpy = [0.02, 0.05, -0.04], [0.3, -0.1, 0.7]
    imu = _sensor(model, {"type": "imu", "frame": frame, "position": pos, "rpy": rpy})
    dvl = _sensor(model, {"type": "dvl", "frame": frame, "position": pos, "rpy": rpy})
    b, r, Rvs = imu.mount.body, imu.mount.r, imu.mount.R_vs
    t, d = 0.37, 1e-4
    p, R, nu, nu_dot, q, qd, qdd = _trajectory(model, t)
    m = Motion(p=p[None], R=R[None], nu=nu[None], nu_dot=nu_dot[None], q=q[None], qd=qd[None], qdd=qdd[None])
    y = _truth(model, imu, m)[0]
    beams = _truth(model, dvl, m)[0, :4]
    (x_m, R_m), (x_0, R_0), (x_p, R_p) = (_pose(model, data, t + s, b, r) for s in (-d, 0.0, d))
    Rs = R_0 @ Rvs
    W = Rs.T @ ((R_p - R_m) @ Rvs) / (2 * d)
    gyro = np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]]) / 2
    acc = (x_p - 2 * x_0 + x_m) / d ** 2
    vel = (x_p - x_m) / (2 * d)
    assert np.abs(y[:3] - gyro).max() <= 1e-6
    assert np.abs(y[3:] - Rs.T @ (acc - [0.0, 0.0, G])).max() <= 1e-6
    assert np.abs(beams - dvl.beams @ (Rs.T @ vel)).max() <= 1e-6
    # the joints' motion is in it: the same point with the joints frozen reads otherwise
    frozen = Motion(p=p[None], R=R[None], nu=nu[None], nu_dot=nu_dot[None], q=q[None], qd=0 * qd[None],
                    qdd=0 * qdd[None])
    assert np.abs(_truth(model, imu, frozen)[0] - y).max() > 0.1


def test_vehicle_frames_keep_their_sensors_bit_for_bit(model):
    """A sensor on the vehicle or the mounting frame sits on body 0: its truth is the vehicle
    motion's as before (no links' motion needed, none computed)."""
    imu = _sensor(model, {"type": "imu", "frame": "alpha.base", "position": [0.1, 0.0, 0.0]})
    assert imu.mount.body == 0
    p, R, nu, nu_dot, *_ = _trajectory(model, 0.2)
    m = Motion(p=p[None], R=R[None], nu=nu[None], nu_dot=nu_dot[None])
    assert m.at(0) is m
    w = kin.to_sensor(imu.mount.R_vs, nu[None, :3])
    f = kin.to_sensor(imu.mount.R_vs, kin.specific_force(R[None], nu[None], nu_dot[None], imu.mount.r, G))
    assert np.array_equal(imu.truth(m), np.hstack([w, f]))


@pytest.mark.parametrize("joint", [1, 2, 3, 4])
def test_joint_force_torque_static_is_the_weight_beyond_and_the_load(model, joint):
    """Vehicle and arm at rest, a load f_ee = [n_ee; f_ee] the end effector exerts on the
    environment (last-link axes, eq. 30): a force/torque sensor at joint l (frame
    alpha.link<l>, at r with axes R_vs in it) reads what links l..L exert on link l-1, the
    weight minus buoyancy of those links (at their CoG and CoB) and the environment's
    reaction -f_ee at the end effector, about its point, in its axes: to 1e-12 N (N m),
    computed from the bodies' masses, volumes and poses alone."""
    data = create_data(model)
    pos, rpy = np.array([0.01, -0.02, 0.03]), [0.2, 0.4, -0.3]
    ft = _sensor(model, {"type": "force_torque", "frame": f"alpha.link{joint}", "position": pos.tolist(),
                         "rpy": rpy})
    b = ft.mount.body
    assert b == joint
    q = np.array([0.3, 1.1, -0.4, 0.8])
    p, R = np.array([1.0, -2.0, 5.0]), spatial.rot_from_rpy(0.1, -0.2, 0.4)
    f_ee = np.array([[0.3, -0.1, 0.2, 1.5, -2.0, 4.0]])
    m = Motion(p=p[None], R=R[None], nu=np.zeros((1, 6)), nu_dot=np.zeros((1, 6)), q=q[None], qd=np.zeros((1, 4)),
               qdd=np.zeros((1, 4)))
    m = Motion(**{**m.__dict__, "f_joint": kin.joint_wrenches(model, data, m, f_ee)})
    y = ft.truth(m)[0]
    k = forward_kinematics(model, data, p, spatial.rot_to_quat(R), np.zeros(6), q, np.zeros(4))
    ez, o = np.array([0.0, 0.0, G]), k.p[b]
    F, N = np.zeros(3), np.zeros(3)
    for i in range(b, int(model.arm_hi[0])):
        W, B = model.mass[i] * ez, -model.m_f[i] * ez  # weight at the CoG, buoyancy at the CoB (world)
        F += W + B
        N += np.cross(k.p[i] + k.R[i] @ model.r_g[i] - o, W) + np.cross(k.p[i] + k.R[i] @ model.r_b[i] - o, B)
    L = int(model.arm_hi[0]) - 1
    f_env = -k.R[L] @ f_ee[0, 3:]  # the environment's reaction on the end effector, world
    F += f_env
    N += np.cross(k.p[L] + k.R[L] @ model.r_ee[0] - o, f_env) - k.R[L] @ f_ee[0, :3]
    Rs = k.R[b] @ ft.mount.R_vs
    r_w = k.R[b] @ ft.mount.r
    expect = np.concatenate([Rs.T @ F, Rs.T @ (N - np.cross(r_w, F))])
    assert np.abs(y - expect).max() <= 1e-12
    assert np.abs(F).max() > 0.1


def test_joint_force_torque_of_the_end_joint_changes_by_the_load(model):
    """At the last joint, the reading with a load minus the reading without is the
    environment's reaction -f_ee carried from the end effector to the sensor (1e-12), and a
    moving arm's reading differs from the static one (the links' inertia is in it)."""
    data = create_data(model)
    ft = _sensor(model, {"type": "force_torque", "frame": "alpha.link4"})
    p, R, nu, nu_dot, q, qd, qdd = _trajectory(model, 0.3)
    f_ee = np.array([[0.3, -0.1, 0.2, 1.5, -2.0, 4.0]])
    base = Motion(p=p[None], R=R[None], nu=nu[None], nu_dot=nu_dot[None], q=q[None], qd=qd[None], qdd=qdd[None])
    y = [ft.truth(Motion(**{**base.__dict__, "f_joint": kin.joint_wrenches(model, data, base, fe)}))[0]
         for fe in (None, f_ee)]
    r_ee = model.r_ee[0]
    expect = np.concatenate([-f_ee[0, 3:], -f_ee[0, :3] - np.cross(r_ee, f_ee[0, 3:])])
    assert np.abs((y[1] - y[0]) - expect).max() <= 1e-12
    still = Motion(p=p[None], R=R[None], nu=np.zeros((1, 6)), nu_dot=np.zeros((1, 6)), q=q[None], qd=0 * qd[None],
                   qdd=0 * qdd[None])
    y_still = ft.truth(Motion(**{**still.__dict__, "f_joint": kin.joint_wrenches(model, data, still)}))[0]
    assert np.abs(y[0] - y_still).max() > 1e-3
