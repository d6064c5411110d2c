"""The seabed's contact on arm links (system file ``manipulators[k].contacts``;
uvmms_environment/link_contact.py, the manipulator FMU and the monolithic reference):
a link pressed on the bottom gives the analytic static normal force, through the FMUs and
the reference alike; a free vehicle whose arm drags on the bottom agrees between the two;
the held link wrench enters the Newton-Euler passes as the same wrench at the end
effector does; the shape's default spheres."""
from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

import uvmms_physics as up
from uvmms_physics import link_contacts as lk

G, RHO = 9.81, 1000.0
M1, R_S, TAU = 2.0, 0.05, 5.0  # kg, m (the link's sphere), N (the prismatic joint's force, down)
K, C = 1.0e4, 200.0  # N/m, N s/m

PRESSED = {  # a prismatic link on a fixed vehicle, its joint pushing it down onto the bottom
    "format": "uvmms-system/1", "name": "pressed_link", "environment": {"gravity": G, "fluid_density": RHO},
    "vehicle": {"fixed": True, "body": {"mass": 10.0, "inertia": [0.2, 0.3, 0.3], "center_of_gravity": [0, 0, 0],
                                         "volume": 0.01}},
    "manipulators": [{"name": "arm", "end_effector": [0, 0, 0.1], "contacts": [{"link": 1}],
                      "joints": [{"type": "prismatic", "link": {
                          "mass": M1, "inertia": [0.01, 0.01, 0.005], "center_of_gravity": [0, 0, 0.1],
                          "shape": {"type": "sphere", "radius": R_S, "center": [0, 0, 0.1]}}}]}]}

DRAGGED = {  # a neutrally buoyant free vehicle, its one-link arm (axis y) pressed down, in a current
    "format": "uvmms-system/1", "name": "dragged_link", "environment": {"gravity": G, "fluid_density": RHO},
    "vehicle": {"body": {"mass": 100.0, "inertia": [5.0, 6.0, 6.0], "center_of_gravity": [0, 0, 0.05],
                         "volume": 0.1, "linear_damping": [50.0, 50.0, 50.0], "angular_damping": [10.0, 10.0, 10.0]}},
    "manipulators": [{"name": "arm", "attachment": {"position": [0.2, 0, 0.1]}, "end_effector": [0.3, 0, 0],
                      "contacts": [{"link": 1}],
                      "joints": [{"type": "revolute", "dh": {"alpha": "-pi/2"}, "link": {
                          "mass": 1.0, "inertia": [1e-3, 8e-3, 8e-3], "center_of_gravity": [0.15, 0, 0],
                          "shape": {"type": "cylinder", "radius": 0.03, "length": 0.3, "axis": "x",
                                    "center": [0.15, 0, 0]}}}]}]}


def _scenario(tmp_path, name, system, body: dict):
    (tmp_path / f"{name}_system.yaml").write_text(yaml.safe_dump(system))
    sc = {"format": "uvmms-scenario/1", "name": name, "system": f"{name}_system.yaml", "start_time": 0.0,
          "step_size": 0.01, "integration_step": 0.001, "vehicle_controller": {"enabled": False},
          "record": {"interval": 0.01}, **body}
    p = tmp_path / f"{name}.yaml"
    p.write_text(yaml.safe_dump(sc))
    from uvmms_control import load_scenario
    return load_scenario(p)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Both cases through the monolithic reference and the FMUs (our master)."""
    from uvmms_control.monolithic import run_monolithic
    from uvmms_cosim.scenario_run import run_scenario_cosim

    tmp = tmp_path_factory.mktemp("link_contact")
    pressed = _scenario(tmp, "pressed", PRESSED, {
        "stop_time": 0.4, "initial_state": {"vehicle": {"position": [0, 0, 10.0]}, "arms": {"arm": {"q": [0.1]}}},
        "arms": {"arm": {"mode": "torque", "reference": {"tau1": TAU}}},
        "seabed": {"depth": 10.25, "contact": {"stiffness": K, "damping": C, "friction": 0.5}}})
    dragged = _scenario(tmp, "dragged", DRAGGED, {
        "stop_time": 0.6, "initial_state": {"vehicle": {"position": [0, 0, 10.0]}, "arms": {"arm": {"q": [-0.28]}}},
        "arms": {"arm": {"mode": "torque", "reference": {"tau1": -1.0}}},
        "current": {"type": "constant", "velocity": [0.1, 0.0, 0.0]},
        "seabed": {"depth": 10.21, "contact": {"stiffness": K, "damping": 100.0, "friction": 0.5,
                                               "slip_velocity": 0.01}}})
    return {name: (sc, run_monolithic(sc), run_scenario_cosim(sc)) for name, sc in
            (("pressed", pressed), ("dragged", dragged))}


def test_a_link_pressed_on_the_seabed_gives_the_static_normal_force(runs):
    """At rest the bottom carries the joint's push and the link's wet weight:
    f_n = tau + (m - rho V) g, V the sphere's volume, at the penetration f_n / k; both to
    1e-6 relative after 0.4 s (the held contact's decay at h = 1 ms: measured 1.3e-8), in
    the reference and the FMU (the base is fixed: the two are the same sampled system,
    measured equal to the bit)."""
    sc, res, co = runs["pressed"]
    want = TAU + (M1 - RHO * 4 / 3 * math.pi * R_S ** 3) * G
    fn_mono = res.info["environment"]["links"]["arm"]["f_n"][:, 0]
    fn_fmu = co.column("arm.f_n_1")
    print(fn_mono[-1] / want - 1, np.max(np.abs(fn_fmu - fn_mono)))
    assert abs(fn_mono[-1] / want - 1) < 1e-6 and abs(fn_fmu[-1] / want - 1) < 1e-6
    delta = 10.0 + res.x[-1, 13] + 0.1 + R_S - 10.25  # the sphere's lowest point below the bottom
    assert abs(delta / (want / K) - 1) < 1e-6
    assert np.max(np.abs(fn_fmu - fn_mono)) < 1e-9 * want
    assert np.max(fn_mono) > 1.1 * want  # it landed (the joint starts with the sphere on the bottom, unloaded)


def test_fmus_match_the_monolithic_reference_with_a_link_dragged_on_the_bottom(runs):
    """A free vehicle in a 0.1 m/s current, its arm's link pressed onto the bottom by the
    joint and dragged along it (friction, slip): the manipulator FMU's contact (from the
    link's pose the vehicle's port gives it) against the reference's (from the whole
    state). Measured over 0.6 s at h = 10 ms: 2.0e-4 m, 5.0e-4 rad attitude, 1.05e-3 rad
    joint, normal force within 0.096 N of 5.35 N; at 5 ms and 2 ms 1.0e-4 / 4.0e-5 m and
    0.046 / 0.018 N: the intermediate approach's first-order coupling error (the vehicle
    sees the arm's (M_a, b) linear over the step, the arm the vehicle's motion; a contact
    of 1e4 N/m on a 1 kg link varies within a step), 70x the same run without the bottom
    (1.4e-5 rad). Bounds 3x the measured ones."""
    from uvmms_cosim.scenario_run import compare, monolithic_columns

    sc, res, co = runs["dragged"]
    err = compare(sc, co, monolithic_columns(sc, res))
    L = res.info["environment"]["links"]["arm"]
    F = np.column_stack([co.column(f"arm.f_n_{i}") for i in (1, 2)])
    S = np.column_stack([co.column(f"arm.slip_{i}") for i in (1, 2)])
    dF, dS = np.max(np.abs(F - L["f_n"])), np.max(np.abs(S - L["slip"]))
    print(err, dF, dS, F.max(), S.max())
    assert F[:, 1].max() > 1.0 and S[:, 1].max() > 1e-3  # the outer sphere touches and slides
    assert err["position_m"] < 6e-4 and err["attitude_rad"] < 1.5e-3 and err["joints_rad"] < 3e-3
    assert dF < 0.3 and dS < 0.03


def test_the_held_link_wrench_is_the_end_effector_wrench_moved_to_the_link(paper_model):
    """A wrench W on the last link at its origin (Data.w_held) gives the accelerations that
    the environment's -f_ee, -n_ee at the end effector give (eq. 30 at l = L), since
    W = [r_ee x (-f) - n; -f]; with n_held = 0 the held wrench is not read at all."""
    m = paper_model
    d = up.create_data(m)
    rng = np.random.default_rng(3)
    p, Q, nu = np.zeros(3), np.array([0.9, 0.1, -0.2, 0.3]) / np.linalg.norm([0.9, 0.1, -0.2, 0.3]), rng.normal(size=6)
    q, qd, tau = rng.normal(size=m.nq), rng.normal(size=m.nq), rng.normal(size=m.nq)
    f_ee = rng.normal(size=(m.n_arms, 6))
    a_ee = up.forward_dynamics(m, d, p, Q, nu, q, qd, tau, np.zeros(6), f_ee)
    a_free = up.forward_dynamics(m, d, p, Q, nu, q, qd, tau, np.zeros(6))
    for k in range(m.n_arms):
        L, r = int(m.arm_hi[k]) - 1, m.r_ee[k]
        d.w_held[L] = np.concatenate([np.cross(r, -f_ee[k, 3:]) - f_ee[k, :3], -f_ee[k, 3:]])
    d.n_held[0] = 1.0
    a_held = up.forward_dynamics(m, d, p, Q, nu, q, qd, tau, np.zeros(6))
    for x, y in zip(a_held, a_ee):
        assert np.allclose(x, y, rtol=0, atol=1e-12 * max(1.0, np.abs(y).max()))
    d.n_held[0] = 0.0  # off: bit for bit the system without it, whatever w_held holds
    for x, y in zip(up.forward_dynamics(m, d, p, Q, nu, q, qd, tau, np.zeros(6)), a_free):
        assert np.array_equal(x, y)


@pytest.mark.parametrize("shape,want_pts,want_r", [
    ({"type": "sphere", "radius": 0.05, "center": [0, 0, 0.1]}, [[0, 0, 0.1]], [0.05]),
    ({"type": "cylinder", "radius": 0.02, "length": 0.15, "axis": "x", "center": [0.075, 0, 0]},
     [[0.02, 0, 0], [0.13, 0, 0]], [0.02, 0.02]),
    ({"type": "cylinder", "radius": 0.05, "length": 0.04, "axis": "z", "center": [0, 0, 0]},
     [[0, 0, 0]], [0.02]),  # a disc: one sphere of half its thickness
])
def test_default_spheres_of_a_shape_lie_inside_it_and_reach_its_ends(shape, want_pts, want_r):
    p, r = lk.shape_spheres(shape)
    assert np.allclose(p, want_pts) and np.allclose(r, want_r)
    assert all(lk.inside_shape(shape, x) for x in p)


def test_a_box_gives_its_corners_and_a_point_outside_is_in_no_body():
    box = {"type": "box", "size": [0.2, 0.1, 0.4], "center": [0.1, 0, 0], "rpy": [0, 0, "pi/2"]}
    p, r = lk.shape_spheres(box)
    assert p.shape == (8, 3) and np.all(r == 0)
    assert np.allclose(np.sort(np.abs(p - [0.1, 0, 0]), axis=0)[-1], [0.05, 0.1, 0.2])  # turned 90 deg about z
    assert all(lk.inside_shape(box, x) for x in p)
    assert not lk.inside_shape(box, [0.16, 0, 0]) and lk.inside_shape(box, [0.14, 0.09, 0.19])


def test_the_summary_gives_the_links_peak_contact_force(runs):
    """The summary's line of an arm with contact spheres: its peak total normal force (the
    landing's), the peak of one sphere and the time in contact, from the record."""
    from uvmms.environment_summary import environment_summary

    sc, _, co = runs["pressed"]
    names = ["time", "arm.f_n_1", "arm.slip_1"]
    data = np.column_stack([co.column(n) for n in names])
    out, lines = environment_summary(names, data, sc)
    fn = co.column("arm.f_n_1")
    s = out["links"]["arm"]
    assert s["peak_normal_force_N"] == fn.max() and s["t_peak"] == co.column("time")[np.argmax(fn)]
    assert s["time_in_contact_s"] == pytest.approx(0.01 * np.sum(fn > 0))
    assert any(ln.lstrip().startswith("arm links") and f"{fn.max():.4g} N" in ln for ln in lines), lines
    from uvmms.environment_plot import environment_figure
    from uvmms.summary_record import Record

    fig = environment_figure(Record(names, ["s", "N", "m/s"], data), sc)  # the vehicle has no contact points here
    ax_f = fig.axes[2]
    assert "on the links" in ax_f.get_title() and np.array_equal(ax_f.lines[0].get_ydata(), fn)
