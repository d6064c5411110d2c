"""The tether attached to any frame of the system file (``tether.attachment.frame``: the
frames the sensors sit in, ``uvmms_sensors.config.frames``): the point resolved on its
body, the monolithic reference's generalized forces of the cable's force at a point of a
link against the point's Jacobian by finite differences, and the FMUs (the tether unit at
a port C of the arm's unit) against the monolithic reference."""
from __future__ import annotations

import copy
import dataclasses

import numpy as np
import pytest
import yaml

from tests.conftest import ROOT
from uvmms_control import load_scenario

BASE = ROOT / "scenarios" / "bluerov2_tether_seabed.yaml"


def _scenario(tmp_path, frame, position, **top):
    d = copy.deepcopy(yaml.safe_load(BASE.read_text()))
    d["system"] = str(ROOT / "systems" / "bluerov2_heavy.yaml")
    d["tether"]["attachment"] = {"frame": frame, "position": [float(v) for v in position]}
    d.update(top)
    p = tmp_path / f"tether_{frame.replace('.', '_')}.yaml"
    p.write_text(yaml.safe_dump(d))
    return load_scenario(p)


def _point(model, body, r, p, Q, q):
    from uvmms_physics.dynamics import forward_kinematics
    from uvmms_physics.model import create_data

    d = create_data(model)
    forward_kinematics(model, d, p, Q, np.zeros(6), q, np.zeros(model.nq))
    return d.pw[body] + d.Rw[body] @ r


def test_the_attachment_frames_are_the_sensors_frames(tmp_path):
    """vehicle, <arm>.base, <arm>.link<l>, <arm>.end_effector: the point on the frame's body
    (vehicle axes from O_0, or the link's axes from O_l) exactly as the sensors resolve it,
    and the start point is the forward kinematics' at the starting joint positions."""
    from uvmms_environment.scenario_keys import attachment_start
    from uvmms_physics.spatial import quat_from_rpy
    from uvmms_sensors.config import frames

    pos = np.array([0.01, -0.02, -0.03])
    for frame in ("vehicle", "alpha.base", "alpha.link2", "alpha.link4", "alpha.end_effector"):
        sc = _scenario(tmp_path, frame, pos)
        body, r0, R0 = frames(sc.model)[frame]
        te = sc.tether
        assert (te.frame, te.body) == (frame, body)
        assert np.array_equal(te.r_body, r0 + R0 @ pos)
        s = sc.initial_state
        ref = _point(sc.model, body, np.asarray(te.r_body), np.asarray(s.position, float), quat_from_rpy(*s.rpy),
                     np.asarray(s.q, float))
        assert np.allclose(attachment_start(sc), ref, atol=1e-12, rtol=0)
    assert _scenario(tmp_path, "vehicle", [-0.2, 0.0, -0.1]).tether.r_body == (-0.2, 0.0, -0.1)  # exactly as written


def test_a_link_attachment_acts_through_the_points_jacobian(tmp_path):
    """The monolithic reference's tether on link 3 of the arm: its wrench at O_0 and its
    joint torques are J_P^T F, the generalized forces of the force F at the point P: each
    the derivative of P . F along one coordinate (the vehicle's position and its rotation
    about each of its axes, and every joint), by central differences, to 1e-7 relative."""
    from uvmms_control.environment_step import EnvironmentStep
    from uvmms_physics.spatial import quat_from_rpy, quat_to_rot, rot_to_quat

    sc = _scenario(tmp_path, "alpha.link3", [0.02, 0.01, -0.03])
    m, te = sc.model, sc.tether
    env = EnvironmentStep(sc, sc.step_size)
    x = sc.x0()
    x[13:13 + m.nq] += [0.3, -0.2, 0.4, 0.1]  # a pose away from the start, a moving system
    x[7:13] = [0.05, -0.02, 0.1, 0.2, -0.1, 0.05]
    w, _ = env(0, 0.0, x, np.zeros(3))
    F = env.tether.force_world
    assert np.linalg.norm(F) > 0.5
    p, Q, q = x[0:3], x[3:7], x[13:13 + m.nq]
    r = np.asarray(te.r_body)
    P = lambda p_, Q_, q_: _point(m, te.body, r, p_, Q_, q_) @ F  # noqa: E731
    eps = 1e-6
    R = np.asarray(env._kin.Rw[0])
    g = np.zeros(6 + m.nq)
    for k in range(3):
        e = np.zeros(3)
        e[k] = eps
        turn = lambda s: rot_to_quat(R @ quat_to_rot(quat_from_rpy(*(s * e))))  # noqa: E731  about own axis k
        g[k] = (P(p, turn(1), q) - P(p, turn(-1), q)) / (2 * eps)
        g[3 + k] = (P(p + R @ e, Q, q) - P(p - R @ e, Q, q)) / (2 * eps)
    for i in range(m.nq):
        e = np.zeros(m.nq)
        e[i] = eps
        g[6 + i] = (P(p, Q, q + e) - P(p, Q, q - e)) / (2 * eps)
    got = np.concatenate([w, env.joint_torque])
    assert np.all(env.joint_torque[te.body:] == 0.0) and np.any(env.joint_torque != 0)  # joints 1..3 only
    assert np.max(np.abs(got - g)) < 1e-7 * np.max(np.abs(g))


@pytest.mark.integration
def test_fmus_with_the_tether_on_a_link_match_the_monolithic_reference(tmp_path):
    """The tether on the arm's last link (the FMUs: the tether unit at a port C of the arm's
    unit, its wrench held in link axes; the reference: J_P^T F at t_k held), 0.5 s of the
    scenario with the arm reaching: measured 1.2e-5 m, 3.8e-5 rad attitude, 1.4e-4 rad
    joints. The difference is first order in the step (the two holds differ by the link's
    turn over a step: 1.6e-4 rad joints over 2 s at 10 ms, 7.8e-5 at 5 ms). Bounds about 3x
    (2.6x the attitude's): the reference without the joint torques is 2.2e-2 rad off, with
    them 10 % too large 2.0e-3 rad (joints) and 1.2e-4 rad (attitude)."""
    from uvmms_control.monolithic import run_monolithic
    from uvmms_cosim.scenario_run import compare, monolithic_columns, run_scenario_cosim

    sc = dataclasses.replace(_scenario(tmp_path, "alpha.link4", [0.0, 0.0, 0.0]), stop_time=0.5)
    res, co = run_monolithic(sc), run_scenario_cosim(sc)
    err = compare(sc, co, monolithic_columns(sc, res))
    T = co.column("tether.T_vehicle")
    print(err, np.max(np.abs(res.info["environment"]["tether"]["T_vehicle"] - T)))
    assert err["position_m"] < 4e-5 and err["attitude_rad"] < 1e-4 and err["joints_rad"] < 4e-4
    assert np.min(T) > 0.5
