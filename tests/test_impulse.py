"""Capture and release of a payload as impulsive events (``uvmms_physics.impulse``).

Free-floating UVMMS, no gravity, no fluid (g = 0, rho = 0: no weight, buoyancy or
fluid forces; the paper's added inertia I_a is kept, it is part of the wet inertia both
sides use). 200 random captures on 40 random systems (1-2 arms, 1-6 links, revolute and
prismatic joints, random payload inertia, random states): the total spatial momentum
(world) is the same before and after to 1e-12 relative (rounding: measured ~1e-15); the
kinetic energy never increases; the state after equals an independent computation to
1e-10 relative: the merged system's generalised momentum (``merged_last_link``, its own
mass matrix) equals the sum of the parts' (M u- + J^T h_p, with J^T h_p from inverse
dynamics with the payload's momentum as an end-effector wrench, not from the port
Jacobian), and the energy lost equals the closed form
1/2 (v_p - v_C-)^T (I_p^-1 + Phi)^-1 (v_p - v_C-) to 1e-10 relative. A release keeps
momentum and energy to 1e-12 relative.
"""
import numpy as np
import pytest

import uvmms_physics as up
from random_systems import random_body, random_state, random_system
from uvmms_physics import impulse
from uvmms_physics.payload import PayloadUnit, merged_last_link, payload_body


def _conservative(rng, K):
    d = random_system(rng, K, fluid=False)
    d["environment"]["gravity"] = 0.0
    d["environment"]["fluid_density"] = 0.0
    return up.parse_system(d)


def _random_payload(rng):
    return payload_body(random_body(rng, 2.0, 0.08))


def _x(s):
    return np.concatenate([s["p"], s["Q"], s["nu"], s["q"], s["qd"]])


def _rel(a, b):
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / max(np.max(np.abs(b)), 1e-300))


def _cases(n_systems=40, per_system=5):
    rng = np.random.default_rng(2024)
    for _ in range(n_systems):
        K = int(rng.integers(1, 3))
        spec = _conservative(rng, K)
        model = up.build_model(spec)
        arm = int(rng.integers(0, K))
        body = _random_payload(rng)
        port = (np.asarray(spec.arms[arm].end_effector, float), np.zeros(3))
        merged = up.build_model(merged_last_link(spec, arm, body, port))
        I_p = PayloadUnit(spec, body).I
        for _ in range(per_system):
            s = random_state(rng, model)
            x = _x(s)
            pC, RC, _ = impulse.port_pose(model, x, arm, port)
            x_p = np.r_[pC, up.spatial.rot_to_quat(RC), rng.normal(size=6)]  # at the jaw, its own twist
            yield model, merged, arm, port, I_p, x, x_p


def test_200_random_captures_conserve_momentum_and_lose_energy():
    worst = {"momentum": 0.0, "merged": 0.0, "loss": 0.0, "merged_energy": 0.0}
    n, least_loss = 0, np.inf
    for model, merged, arm, port, I_p, x, x_p in _cases():
        nq = model.nq
        c = impulse.capture(model, x, arm, port, I_p, x_p)
        E0, h0 = impulse.system_energy_momentum(model, x)
        R_p = up.spatial.quat_to_rot(x_p[3:7])
        h_before = h0 + impulse.body_momentum_world(I_p, x_p[:3], R_p, x_p[7:13])
        # after: the merged model (the payload is part of the last link now), its own code
        E_m, h_after = impulse.system_energy_momentum(merged, c.x)
        worst["momentum"] = max(worst["momentum"], _rel(h_after, h_before))
        worst["merged_energy"] = max(worst["merged_energy"], abs(E_m - c.energy_after) / c.energy_after)
        assert c.energy_after <= c.energy_before * (1 + 1e-14), (c.energy_after, c.energy_before)
        # independent: merged generalised momentum = the parts' (J^T h_p by inverse dynamics)
        d = up.create_data(model)
        M = up.mass_matrix(model, d, x[3:7], x[13:13 + nq])
        Mm = up.mass_matrix(merged, up.create_data(merged), x[3:7], x[13:13 + nq])
        f_ee = np.zeros((model.n_arms, 6))
        f_ee[arm] = impulse.world_to_frame_momentum(h_before - h0, *impulse.port_pose(model, x, arm, port)[:2])
        z6, zq = np.zeros(6), np.zeros(nq)
        r = up.inverse_dynamics(model, d, x[:3], x[3:7], z6, x[13:13 + nq], zq, z6, zq, f_ee=f_ee)
        JTh = np.r_[r.w0, r.tau]  # the generalised force of the wrench f_ee at the end effector
        u_minus = np.r_[x[7:13], x[13 + nq:]]
        u_indep = np.linalg.solve(Mm, M @ u_minus + JTh)
        u_plus = np.r_[c.x[7:13], c.x[13 + nq:]]
        worst["merged"] = max(worst["merged"], _rel(u_plus, u_indep))
        # closed-form energy loss
        J = impulse.port_jacobian(model, x, arm, port)
        Phi = J @ np.linalg.solve(M, J.T)
        v_p = np.linalg.solve(I_p, f_ee[arm])
        dv = v_p - J @ u_minus
        loss = 0.5 * dv @ np.linalg.solve(np.linalg.inv(I_p) + Phi, dv)
        worst["loss"] = max(worst["loss"], abs(loss - c.energy_lost) / max(c.energy_lost, 1e-300))
        least_loss = min(least_loss, c.energy_lost / c.energy_before)
        n += 1
    print(n, worst, least_loss)
    assert n == 200
    assert worst["momentum"] < 1e-12, worst
    assert worst["merged"] < 1e-10, worst
    assert worst["loss"] < 1e-10, worst
    assert worst["merged_energy"] < 1e-12, worst
    assert least_loss > 0.0  # a random relative twist always loses energy


def test_capture_of_a_payload_moving_with_the_jaw_loses_nothing():
    """v_p = v_C: no impulse, no jump, no loss (to rounding)."""
    model, merged, arm, port, I_p, x, x_p = next(_cases(1, 1))
    x_p[7:13] = impulse.port_pose(model, x, arm, port)[2]
    c = impulse.capture(model, x, arm, port, I_p, x_p)
    assert np.max(np.abs(c.impulse)) < 1e-12
    assert np.max(np.abs(c.du)) < 1e-12
    assert abs(c.energy_lost) < 1e-12 * c.energy_before


def test_release_conserves_momentum_and_energy():
    """The merged system at x against the bare system at x plus the free payload leaving
    with C's pose and twist (``release_state``): 1e-12 relative."""
    worst_h = worst_E = 0.0
    for model, merged, arm, port, I_p, x, _ in _cases(10, 2):
        E_m, h_m = impulse.system_energy_momentum(merged, x)
        E0, h0 = impulse.system_energy_momentum(model, x)
        x_p = impulse.release_state(model, x, arm, port)
        R_p = up.spatial.quat_to_rot(x_p[3:7])
        h = h0 + impulse.body_momentum_world(I_p, x_p[:3], R_p, x_p[7:13])
        E = E0 + 0.5 * x_p[7:13] @ I_p @ x_p[7:13]
        worst_h, worst_E = max(worst_h, _rel(h, h_m)), max(worst_E, abs(E - E_m) / E_m)
    print(worst_h, worst_E)
    assert worst_h < 1e-12 and worst_E < 1e-12, (worst_h, worst_E)


@pytest.mark.parametrize("offset", [1e-3, 0.5])
def test_capture_within_an_offset_keeps_the_world_momentum(offset):
    """A payload a little off the carried pose (within the grasp tolerance): it ends at
    the carried pose with the same world momentum (1e-12)."""
    model, merged, arm, port, I_p, x, x_p = next(_cases(1, 1))
    x_p[:3] += offset
    c = impulse.capture(model, x, arm, port, I_p, x_p)
    E0, h0 = impulse.system_energy_momentum(model, x)
    h_before = h0 + impulse.body_momentum_world(I_p, x_p[:3], up.spatial.quat_to_rot(x_p[3:7]), x_p[7:13])
    _, h_after = impulse.system_energy_momentum(merged, c.x)
    assert _rel(h_after, h_before) < 1e-12
