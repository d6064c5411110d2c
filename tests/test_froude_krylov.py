"""The fluid-acceleration (Froude-Krylov) force and the per-body flow (docs/hydrodynamics.md,
"Fluid acceleration").

Analytic cases, both fluid models:
- a neutrally buoyant body (m = rho V, CoG = CoB) released at the fluid's velocity in a
  uniformly accelerating flow moves with the water: (m + M_A) a = (rho V + M_A) a_f, so
  a = a_f whatever M_A (a sphere, a cylinder at any orientation, a full anisotropic M_A
  about an offset reference frame), and a whole neutral vehicle-arm system keeps its
  joints still (qdd = 0). Without the Froude-Krylov term the paper's model gives
  a/a_f = 1/2 and a Fossen sphere 1/3 (checked here too, so the test can fail);
- a body held fixed in an oscillating flow u = U sin(w t) feels Morison's force
  (rho V + M_A) a_f + 1/2 rho C_D A |u| u: C_M = 2 for a circular cylinder across the
  flow (strip theory m_A = rho V), 1.5 for a sphere; at any orientation the added-mass
  tensor gives the direction.
The bound is the issue's 1e-9 relative; these are exact identities evaluated in double
precision: measured at most 6.7e-15 (forward dynamics), 2.3e-14 over 2 s of RK4 (the
velocity is linear in time, which RK4 integrates exactly) and 2.1e-16 (Morison).
"""
import numpy as np
import pytest

import uvmms_physics as up
from tests.conftest import PAPER_SYSTEM
from uvmms_physics import coarse, flow, spatial

RHO, G = 1000.0, 9.81
A_F = np.array([0.03, -0.02, 0.01])  # m/s^2, world (NED): the 0.03 m/s^2 and more
V_0 = np.array([0.1, 0.05, -0.02])  # m/s, the fluid's velocity at t = 0
TOL = 1e-9


def _system(body: dict, arms=()) -> up.Model:
    d = {"format": "uvmms-system/1", "name": "fk",
         "environment": {"gravity": G, "fluid_density": RHO},
         "vehicle": {"body": body}, "manipulators": list(arms)}
    return up.build_model(up.parse_system(d, "froude_krylov"))


def _neutral(volume, c=(0.0, 0.0, 0.0), **extra) -> dict:
    """A body of mass rho V with CoG = CoB = c (no net weight, no righting moment)."""
    return {"mass": RHO * volume, "inertia": [0.02, 0.03, 0.025], "center_of_gravity": list(c), "volume": volume,
            "center_of_buoyancy": list(c), **extra}


SPHERE_V = 4 / 3 * np.pi * 0.1**3
CYL_V = np.pi * 0.05**2 * 0.6


def _bodies():
    rng = np.random.default_rng(7)
    A = rng.normal(size=(6, 6))
    sc = np.sqrt(np.array([5.0] * 3 + [0.1] * 3))
    full = sc[:, None] * (A @ A.T / 6 + 0.2 * np.eye(6)) * sc[None, :]  # full SPD (kg, kg m, kg m^2), Fossen order
    c = [0.03, -0.02, 0.05]
    return {
        "paper sphere": (_neutral(SPHERE_V, c, added_inertia=[0.001, 0.002, 0.001],
                                  linear_damping=[5.0, 6.0, 7.0], angular_damping=[0.1, 0.1, 0.1]), 0.5),
        "Fossen sphere": (_neutral(SPHERE_V, c, shape={"type": "sphere", "radius": 0.1, "center": c}), 1 / 3),
        **{f"Fossen cylinder rpy {r}": (_neutral(CYL_V, c, shape={"type": "cylinder", "radius": 0.05, "length": 0.6,
                                                                   "center": c, "rpy": list(r)}), None)
           for r in ((0, 0, 0), (0.3, -1.1, 2.0), (1.2, 0.4, -0.7))},
        "Fossen full M_A about an offset frame": (_neutral(0.012, c, hydrodynamics={
            "model": "fossen", "reference_point": [0.1, -0.05, 0.02], "reference_rpy": [0.4, -0.2, 0.9],
            "added_mass": (0.5 * (full + full.T)).tolist(), "linear_damping": [3, 4, 5, 0.1, 0.1, 0.1],
            "quadratic_damping": [10, 12, 14, 0.2, 0.2, 0.2]}), None),
    }


BODIES = _bodies()


def _at_fluid_velocity(model, rpy, v_f):
    """State at rest relative to the fluid: body twist [0; R^T v_f] at the CoB = origin's
    velocity (omega = 0), attitude rpy."""
    R = spatial.rot_from_rpy(*rpy)
    return coarse.initial_state(model, p=(1.0, -2.0, 5.0), rpy=rpy, nu=np.concatenate([np.zeros(3), R.T @ v_f]))


@pytest.mark.parametrize("name", list(BODIES))
def test_neutral_body_moves_with_a_uniformly_accelerating_flow(name):
    """a = a_f to 1e-9 (the issue's bound) at the start and after 2 s of RK4 with the
    flow sampled at the body by ``coarse.simulate(flow=...)``: the velocity stays the
    fluid's, v_0 + a_f t, and the body does not turn. The pre-fix ratio (no Froude-Krylov
    force) is stated where it is analytic: 1/2 (paper), 1/3 (Fossen sphere)."""
    body, old_ratio = BODIES[name]
    model = _system(body)
    data = up.create_data(model)
    rpy = (0.2, -0.3, 1.0)
    x0 = _at_fluid_velocity(model, rpy, V_0)
    R = spatial.rot_from_rpy(*rpy)
    a0, _ = up.forward_dynamics(model, data, x0[:3], x0[3:7], x0[7:13], [], [], [], np.zeros(6),
                                fluid_velocity=V_0, fluid_acceleration=A_F)
    a_world = R @ a0[3:]  # omega = 0: the spatial acceleration is the classical one
    assert np.linalg.norm(a_world - A_F) <= TOL * np.linalg.norm(A_F), (a_world, A_F)
    assert np.linalg.norm(a0[:3]) <= TOL * np.linalg.norm(A_F)  # no angular acceleration
    if old_ratio is not None:  # the same with a_f's Froude-Krylov part removed: the old ratio
        off = up.forward_dynamics(model, data, x0[:3], x0[3:7], x0[7:13], [], [], [], np.zeros(6),
                                  fluid_velocity=V_0, fluid_acceleration=A_F)[0]
        fk = np.concatenate([np.cross(model.r_b[0], model.m_f[0] * R.T @ A_F), model.m_f[0] * R.T @ A_F])
        M = up.mass_matrix(model, data, x0[3:7], [])
        old = R @ (off - np.linalg.solve(M, fk))[3:]
        assert np.linalg.norm(old - old_ratio * A_F) <= TOL * np.linalg.norm(A_F), (old, old_ratio)
    res = coarse.simulate(model, x0, 2.0, 0.01, record_dt=0.5, flow=flow.UniformFlow(V_0, A_F))
    for t, x in zip(res.t, res.x):
        Rt = spatial.quat_to_rot(x[3:7])
        v_world = Rt @ x[10:13]
        assert np.linalg.norm(v_world - (V_0 + A_F * t)) <= TOL * np.linalg.norm(A_F) * max(t, 1.0), t
        assert np.max(np.abs(x[7:10])) <= TOL * np.linalg.norm(A_F), t  # omega stays 0
        assert np.max(np.abs(Rt - R)) <= TOL, t


def test_neutral_vehicle_and_arm_move_with_the_flow_as_one_body():
    """Vehicle and a 2-link arm, every body neutral (each its own M_A: sphere, cylinder,
    box): in a uniformly accelerating flow the joints stay still (qdd = 0) and every body
    accelerates with the water. Each link gets its flow in its own row of (nb, 3)."""
    arm = {"name": "arm", "attachment": {"position": [0.0, 0.0, 0.1], "rpy": [0, -np.pi / 2, 0]},
           "joints": [{"type": "revolute", "dh": {"alpha": np.pi / 2},
                       "link": _neutral(CYL_V, [0.3, 0, 0], shape={"type": "cylinder", "radius": 0.05, "length": 0.6,
                                                                    "axis": "x", "center": [0.3, 0, 0]})},
                      {"type": "prismatic", "dh": {"a": 0.6},
                       "link": _neutral(0.002, [0.05, 0.01, 0], shape={"type": "box", "size": [0.2, 0.1, 0.1],
                                                                        "center": [0.05, 0.01, 0]})}],
           "end_effector": [0.1, 0, 0]}
    model = _system(_neutral(SPHERE_V, [0, 0, 0.02], shape={"type": "sphere", "radius": 0.1, "center": [0, 0, 0.02]}),
                    [arm])
    data = up.create_data(model)
    rpy, q = (0.1, 0.4, -0.6), np.array([0.7, 0.05])
    x0 = _at_fluid_velocity(model, rpy, V_0)
    per_body_v, per_body_a = np.tile(V_0, (model.nb, 1)), np.tile(A_F, (model.nb, 1))
    a0, qdd = up.forward_dynamics(model, data, x0[:3], x0[3:7], x0[7:13], q, np.zeros(2), np.zeros(2), np.zeros(6),
                                  fluid_velocity=per_body_v, fluid_acceleration=per_body_a)
    R = spatial.rot_from_rpy(*rpy)
    assert np.linalg.norm(R @ a0[3:] - A_F) <= TOL * np.linalg.norm(A_F) and np.linalg.norm(a0[:3]) <= TOL
    assert np.max(np.abs(qdd)) <= TOL * np.linalg.norm(A_F), qdd


MORISON = {  # shape, (C_M across the flow), drag area A (m^2) and C_D of the shape's default
    "cylinder across the flow": ({"type": "cylinder", "radius": 0.05, "length": 0.6, "axis": "x"}, CYL_V, 2.0,
                                 0.1 * 0.6, 1.1),
    "sphere": ({"type": "sphere", "radius": 0.1}, SPHERE_V, 1.5, np.pi * 0.1**2, 0.5),
}


@pytest.mark.parametrize("name", list(MORISON))
def test_fixed_body_in_oscillating_flow_feels_morison_force(name):
    """Held fixed (zero motion: inverse dynamics gives the holding wrench, minus the
    fluid's), in u(t) = U sin(w t) along world y: the fluid's force equals Morison's
    C_M rho V du/dt + 1/2 rho C_D A |u| u to 1e-9 relative at 12 phases over a period
    (C_M = 1 + C_A, C_A = 1 for the strip-theory cylinder across its axis, 1/2 for the
    sphere); and the paper's model (added mass rho V) gives C_M = 2 without drag."""
    shape, V, C_M, area, C_D = MORISON[name]
    U, w, e = 0.4, 2 * np.pi / 3.0, np.array([0.0, 1.0, 0.0])
    models = {"Fossen": (_system(_neutral(V, shape=shape)), C_M, C_D),
              "paper": (_system(_neutral(V)), 2.0, 0.0)}
    for which, (model, cm, cd) in models.items():
        data = up.create_data(model)
        x0 = coarse.initial_state(model, p=(0.0, 0.0, 4.0))
        for t in np.linspace(0.0, 3.0, 12, endpoint=False):
            u, du = U * np.sin(w * t), U * w * np.cos(w * t)
            res = up.inverse_dynamics(model, data, x0[:3], x0[3:7], x0[7:13], [], [], np.zeros(6), [],
                                      fluid_velocity=u * e, fluid_acceleration=du * e)
            force = -res.w0[3:]  # the fluid's force on the body (body axes = world axes here)
            want = (cm * RHO * V * du + 0.5 * RHO * cd * area * abs(u) * u) * e
            assert np.linalg.norm(force - want) <= TOL * np.linalg.norm(want), (which, t, force, want)


def test_fixed_cylinder_at_any_orientation_feels_rho_V_plus_its_added_mass_tensor():
    """A cylinder at a skew attitude, held fixed, zero drag coefficients: the force of an
    oscillating flow is (rho V I + M_A) a_f with M_A the translational added-mass tensor in
    body axes, rho V pi r^2 L across the axis and the spheroid value along it (to 1e-9)."""
    rpy = (0.5, -0.9, 1.7)
    model = _system(_neutral(CYL_V, shape={"type": "cylinder", "radius": 0.05, "length": 0.6, "axis": "z",
                                           "rpy": list(rpy), "drag_coefficient": 0.0,
                                           "axial_drag_coefficient": 0.0}))
    data = up.create_data(model)
    Rs = spatial.rot_from_rpy(*rpy)  # shape axes in body axes; the cylinder's axis is Rs e_z
    m_axial = model.M_A[0][3:, 3:] @ (Rs[:, 2])
    assert np.linalg.norm(np.cross(m_axial, Rs[:, 2])) < 1e-12 * np.linalg.norm(m_axial)  # an eigenvector
    m_cross = RHO * np.pi * 0.05**2 * 0.6
    M_A = Rs @ np.diag([m_cross, m_cross, float(Rs[:, 2] @ m_axial)]) @ Rs.T
    x0 = coarse.initial_state(model, p=(0.0, 0.0, 4.0), rpy=(0.2, 0.1, -0.4))
    R = spatial.quat_to_rot(x0[3:7])
    e = np.array([0.6, -0.8, 0.0])
    for t in (0.0, 0.4, 1.1, 2.3):
        u, du = 0.3 * np.sin(2.0 * t), 0.6 * np.cos(2.0 * t)
        res = up.inverse_dynamics(model, data, x0[:3], x0[3:7], x0[7:13], [], [], np.zeros(6), [],
                                  fluid_velocity=u * e, fluid_acceleration=du * e)
        want = (RHO * CYL_V * np.eye(3) + M_A) @ (R.T @ (du * e))
        assert np.linalg.norm(-res.w0[3:] - want) <= TOL * np.linalg.norm(want), (t, -res.w0[3:], want)


def test_a_flow_callable_is_the_inputs_uniform_current_bit_for_bit():
    """The same uniform current given as a ``flow`` callable (sampled at the bodies' CoBs,
    (nb, 3) rows) or as the Inputs' (3,) fluid velocity: identical states, to the bit."""
    model = up.build_model(up.load_system_file(PAPER_SYSTEM))
    x0 = coarse.initial_state(model, q=np.full(model.nq, 0.3))
    tau = np.linspace(-0.5, 0.5, model.nq)

    def ctrl(t, x):
        return coarse.Inputs(tau=tau, w_thr=np.zeros(6), fluid_velocity=V_0 + A_F * t, fluid_acceleration=A_F)

    a = coarse.simulate(model, x0, 0.2, 0.01, ctrl)
    b = coarse.simulate(model, x0, 0.2, 0.01, lambda t, x: coarse.Inputs(tau=tau, w_thr=np.zeros(6)),
                        flow=flow.UniformFlow(V_0, A_F))
    assert np.array_equal(a.x, b.x)


def test_flow_and_fluid_inputs_of_the_wrong_shape_are_refused_in_one_line():
    model = _system(_neutral(SPHERE_V), [])
    data = up.create_data(model)
    x0 = coarse.initial_state(model)
    with pytest.raises(ValueError, match=r"^fluid_velocity: expected shape \(3,\) \(uniform\) or \(1, 3\) "
                                         r"\(one row per body: vehicle\), got \(2, 3\)$"):
        up.forward_dynamics(model, data, x0[:3], x0[3:7], x0[7:13], [], [], [], np.zeros(6),
                            fluid_velocity=np.zeros((2, 3)))

    def bad(t, p):
        return np.zeros((p.shape[0], 2)), np.zeros_like(p)

    with pytest.raises(ValueError, match=r"^flow bad at t = 0 s: v_f must have shape \(1, 3\) \(one row per point\), "
                                         r"got \(1, 2\)$"):
        coarse.simulate(model, x0, 0.1, 0.01, flow=bad)

    def nan(t, p):
        return np.full_like(p, np.nan), np.zeros_like(p)

    with pytest.raises(ValueError, match=r"^flow nan at t = 0 s: v_f is not finite$"):
        coarse.simulate(model, x0, 0.1, 0.01, flow=nan)


def test_body_points_are_the_units_cob_positions():
    """``flow.body_points`` (whole-system kinematics) equals the vehicle unit's and each arm
    unit's own CoB positions at the same state (other code paths), to rounding."""
    from uvmms_physics.units import ArmUnit, VehicleUnit

    spec = up.load_system_file(PAPER_SYSTEM)
    model = up.build_model(spec)
    rng = np.random.default_rng(3)
    q = rng.uniform(-1, 1, model.nq)
    x = coarse.initial_state(model, p=(0.5, -1.0, 3.0), rpy=(0.1, -0.2, 0.7), q=q)
    pts = flow.body_points(model, up.create_data(model), x)
    assert pts.shape == (model.nb, 3) and flow.body_names(model)[0] == "vehicle"
    veh = VehicleUnit(spec, x[:13])
    assert np.max(np.abs(veh.cob_position() - pts[0])) <= 1e-14
    veh.evaluate()
    vA, aA, QA, pA = veh.port_motion()
    for k in range(model.n_arms):
        sl = model.arm_slice(k)
        arm = ArmUnit(spec, k, np.concatenate([q[sl], np.zeros(sl.stop - sl.start)]))
        arm.vA[:], arm.QA[:], arm.pA[:] = vA[k], QA[k], pA[k]
        arm.evaluate()
        lo, hi = int(model.arm_lo[k]), int(model.arm_hi[k])
        assert np.max(np.abs(arm.cob_positions() - pts[lo:hi])) <= 1e-13, k
