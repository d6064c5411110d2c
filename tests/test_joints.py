"""Joint hardware: position stops (unilateral spring-dampers), viscous and smoothed Coulomb
friction on the joint rate, and armature (docs/system-file.md, "Joint limits, friction
and armature"), in the system file, the whole-system kernels and the arm unit."""
import math

import numpy as np
import pytest

import uvmms_physics as up
from uvmms_physics import coarse, kernels
from uvmms_physics.system_file import SystemFileError, spec_to_dict

VEHICLE = {"mass": 10.0, "inertia": [0.2, 0.3, 0.3], "center_of_gravity": [0, 0, 0], "volume": 0.01}


def _link(mass=1.0, cog=(0.1, 0.0, 0.0), I=(0.002, 0.004, 0.004), volume=0.0005, damping=0.0):
    return {"mass": mass, "inertia": list(I), "center_of_gravity": list(cog), "volume": volume,
            "linear_damping": [damping] * 3, "angular_damping": [damping * 0.01] * 3}


def _system(joints, *, fixed=False, gravity=0.0, name="joints_test"):
    return {"format": "uvmms-system/1", "name": name, "environment": {"gravity": gravity},
            "vehicle": {"fixed": fixed, "body": VEHICLE},
            "manipulators": [{"name": "arm", "joints": joints, "end_effector": [0.1, 0, 0]}]}


def _model(d):
    m = up.build_model(up.parse_system(d, "test.yaml"))
    return m, up.create_data(m)


def _run(model, data, x, dt, n, tau, every=1):
    """RK4 steps of the whole system (kernels.rk4_steps_t); the state every `every` steps."""
    w0, fee, z3 = np.zeros(6), np.zeros((model.n_arms, 6)), np.zeros((model.nb, 3))
    out = [x.copy()]
    for _ in range(n // every):
        kernels.rk4_steps_t(model.kernel, data.kernel, x, dt, every, tau, w0, fee, z3, z3)
        out.append(x.copy())
    return np.array(out)


# ----------------------------------------------------------------------------- system file


def _bad(joint_extra, field, words):
    d = _system([{"type": "prismatic", "link": _link(), **joint_extra}])
    with pytest.raises(SystemFileError) as exc:
        up.parse_system(d, "boom.yaml")
    msg = str(exc.value)
    assert f"boom.yaml: manipulators[0].joints[0].{field}: " in msg, msg
    assert len(msg.splitlines()) == 1, msg  # one problem, one line
    assert all(w in msg for w in words), msg


def test_bad_joint_hardware_is_named():
    _bad({"limits": {"lower": 0.0, "upper": 1.0, "stiffness": -5.0}}, "limits.stiffness", ["positive"])
    _bad({"limits": {"lower": 1.0, "upper": 1.0, "stiffness": 5.0}}, "limits", ["lower < upper"])
    _bad({"limits": {"stiffness": 5.0}}, "limits", ["lower, upper or both"])
    _bad({"limits": {"upper": 1.0, "stiffness": 5.0, "damping": -1}}, "limits.damping", ["non-negative"])
    _bad({"limits": {"upper": 1.0}}, "limits.stiffness", ["missing"])
    _bad({"limits": {"upper": 1.0, "stiffness": 5.0, "spring": 2}}, "limits.spring", ["unknown key"])
    _bad({"friction": {"viscous": -0.1}}, "friction.viscous", ["non-negative"])
    _bad({"friction": {"coulomb": 2.0}}, "friction.smoothing_velocity", ["missing", "v_s"])
    _bad({"friction": {"coulomb": 2.0, "smoothing_velocity": 0}}, "friction.smoothing_velocity", ["positive"])
    _bad({"armature": -0.01}, "armature", ["non-negative"])
    _bad({"armature": "heavy"}, "armature", ["expected a number"])


def test_joint_hardware_round_trips_through_the_file_format():
    joint = {"type": "prismatic", "link": _link(), "armature": 0.3,
             "limits": {"upper": 0.5, "stiffness": 1e4, "damping": 20.0},
             "friction": {"viscous": 0.2, "coulomb": 1.5, "smoothing_velocity": 0.01}}
    spec = up.parse_system(_system([joint]), "t.yaml")
    j = spec.arms[0].joints[0]
    assert (j.lower, j.upper, j.stop_stiffness, j.stop_damping) == (-math.inf, 0.5, 1e4, 20.0)
    assert (j.viscous, j.coulomb, j.smoothing_velocity, j.armature) == (0.2, 1.5, 0.01, 0.3)
    again = up.parse_system(spec_to_dict(spec), "t.yaml").arms[0].joints[0]
    assert all(getattr(again, f) == getattr(j, f) for f in ("lower", "upper", "stop_stiffness", "stop_damping",
                                                            "viscous", "coulomb", "smoothing_velocity", "armature"))
    bare = up.parse_system(_system([{"type": "prismatic", "link": _link()}]), "t.yaml")
    assert "limits" not in spec_to_dict(bare)["manipulators"][0]["joints"][0]  # absent stays absent


# ----------------------------------------------------------------------------- stops


def test_open_loop_boom_stays_inside_its_stops():
    """The issue's open-loop prismatic boom (a revolute shoulder, then the boom) on a free
    vehicle, pushed outward by a constant F = 50 N from rest at q = 0 towards the stop at
    q_up = 0.5 m (k = 1e5 N/m, c = 100 N s/m). Gravity off; fluid damping on.

    Bound on the overshoot delta: F is the only input and the damping and the stop's
    damper only dissipate, so at the deepest point F (q_up + delta - q0) >= 1/2 k delta^2:
        delta <= F/k + sqrt((F/k)^2 + 2 F (q_up - q0) / k) = 0.02287 m.
    Measured 0.0180 m (the fluid damping and the stop's damper take the rest). It then
    settles to F/k = 0.5 mm past the stop: measured 2.2e-7 m from it after 4 s (bound
    1e-6 m: what is left of the transient of the boom on the drifting vehicle).
    Without the stop the same push takes the boom to 93 m (asserted: past 10 m)."""
    F, k, c, q_up = 50.0, 1e5, 100.0, 0.5
    boom = {"type": "prismatic", "dh": {"alpha": "pi/2"}, "link": _link(mass=1.5, damping=2.0),
            "limits": {"lower": 0.0, "upper": q_up, "stiffness": k, "damping": c}}
    shoulder = {"type": "revolute", "link": _link(damping=2.0)}
    model, data = _model(_system([shoulder, boom]))
    x0 = coarse.initial_state(model)
    tau = np.array([0.0, F])
    xs = _run(model, data, x0.copy(), 1e-3, 4000, tau)
    q = xs[:, 13 + 1]
    bound = F / k + math.sqrt((F / k) ** 2 + 2 * F * q_up / k)
    assert q.max() - q_up <= bound, (q.max() - q_up, bound)
    assert q.max() - q_up > 0.5 * bound  # it did hit the stop hard
    assert q.min() >= -1e-12  # never went back through the lower stop
    assert abs(q[-1] - q_up - F / k) <= 1e-6, q[-1] - q_up
    free, dfree = _model(_system([shoulder, {k_: v for k_, v in boom.items() if k_ != "limits"}]))
    assert _run(free, dfree, coarse.initial_state(free), 1e-3, 4000, tau, every=4000)[-1, 14] > 10.0


def test_stops_and_friction_dissipate():
    """Free vehicle, three joints, every joint with stops, viscous and Coulomb friction and
    armature; gravity, buoyancy (g = 0), fluid damping and inputs off, initial rates that
    drive the joints into their stops. Total energy E = T (armature included) + sum
    1/2 k delta^2 must never increase. RK4 does not preserve the sign of dE exactly, so a
    rise of 1e-9 E0 per 1 ms step (RK4's local error, far below the dissipation) is
    allowed; measured: E falls at every step, by at least 2.7e-6 J (E0 = 2.31 J), and
    to 0.70 J after 3 s (asserted: below half)."""
    hw = {"friction": {"viscous": 0.05, "coulomb": 0.05, "smoothing_velocity": 0.05}, "armature": 0.01}
    joints = [
        {"type": "revolute", "link": _link(), "limits": {"lower": -0.3, "upper": 0.3, "stiffness": 200.0,
                                                         "damping": 0.5}, **hw},
        {"type": "prismatic", "dh": {"alpha": "pi/2"}, "link": _link(mass=0.8),
         "limits": {"lower": -0.1, "upper": 0.1, "stiffness": 2000.0, "damping": 5.0}, **hw},
        {"type": "revolute", "dh": {"a": 0.1}, "link": _link(mass=0.5),
         "limits": {"lower": -0.5, "upper": 0.5, "stiffness": 100.0}, **hw},
    ]
    model, data = _model(_system(joints))
    x = coarse.initial_state(model, nu=[0.1, -0.2, 0.05, 0.1, 0.0, -0.1], q=[0.2, 0.05, -0.4], qd=[2.0, -1.0, -3.0])
    xs = _run(model, data, x, 1e-3, 3000, np.zeros(3))
    k = np.array([j["limits"]["stiffness"] for j in joints])
    lo, up_ = np.array([j["limits"]["lower"] for j in joints]), np.array([j["limits"]["upper"] for j in joints])

    def energy(s):
        q = s[13:16]
        delta = np.maximum(q - up_, 0.0) + np.maximum(lo - q, 0.0)
        T = up.kinetic_energy(model, data, s[:3], s[3:7], s[7:13], q, s[16:19])
        return T + 0.5 * float(k @ delta ** 2)

    E = np.array([energy(s) for s in xs])
    q = xs[:, 13:16]
    assert np.any(q > up_ + 1e-3) and np.any(q < lo - 1e-3)  # the stops were hit from both sides
    assert np.max(np.diff(E)) <= 1e-9 * E[0], np.max(np.diff(E))
    assert E[-1] < 0.5 * E[0]


# ----------------------------------------------------------------------------- friction, armature


def _one_joint(**hw):
    """Fixed base; one revolute joint about the vertical z, link CoG 0.2 m out: the joint's
    inertia is I_zz + m r^2 (volume 0: no added mass; g = 0)."""
    link = _link(mass=2.0, cog=(0.2, 0.0, 0.0), I=(0.005, 0.01, 0.01), volume=0.0)
    return _model(_system([{"type": "revolute", "link": link, **hw}], fixed=True))


J_LINK = 0.01 + 2.0 * 0.2 ** 2  # kg m^2


def test_viscous_friction_gives_the_exponential_decay():
    """qd(t) = qd0 exp(-b t / J), J = link + armature = 0.09 + 0.05 kg m^2, b = 0.3 N m s/rad,
    over 2 s at RK4 1 ms: RK4's relative error for this linear ODE is ~ n (lambda h)^5 / 120
    ~ 1e-12; measured 7.5e-13 (qd, relative) and 5e-14 rad (q), bounds 1e-11 and 5e-13."""
    b, arm, qd0 = 0.3, 0.05, 1.7
    model, data = _one_joint(friction={"viscous": b}, armature=arm)
    xs = _run(model, data, coarse.initial_state(model, qd=[qd0]), 1e-3, 2000, np.zeros(1), every=100)
    t = np.arange(len(xs)) * 0.1
    J = J_LINK + arm
    want_qd = qd0 * np.exp(-b * t / J)
    want_q = qd0 * J / b * (1 - np.exp(-b * t / J))
    assert np.max(np.abs(xs[:, 14] / want_qd - 1)) <= 1e-11
    assert np.max(np.abs(xs[:, 13] - want_q)) <= 5e-13
    assert xs[-1, 14] < 0.02 * qd0  # it decayed


def test_armature_adds_to_the_joint_inertia():
    """The effective inertia of a 1-DOF fixed-base joint is link + armature, both in the
    mass matrix and in forward dynamics (qdd = tau / J); to 1e-12 (rounding; measured exactly 0)."""
    arm = 0.05
    model, data = _one_joint(armature=arm)
    z = np.zeros(3), np.array([1.0, 0, 0, 0]), np.zeros(6)
    M = up.mass_matrix(model, data, z[1], np.array([0.3]))
    assert abs(M[6, 6] - (J_LINK + arm)) <= 1e-12
    _, qdd = up.forward_dynamics(model, data, *z, [0.3], [0.0], [0.7], np.zeros(6))
    assert abs(qdd[0] - 0.7 / (J_LINK + arm)) <= 1e-12


def test_forward_and_inverse_round_trip_with_joint_hardware():
    """ABA then RNEA (and back) on a free vehicle whose joints sit past their stops, move
    (friction) and have armature: tau and qdd recovered to 2e-13 (measured 5.8e-15, 2.1e-14
    (w0) and 1.1e-14: rounding)."""
    rng = np.random.default_rng(3)
    hw = {"friction": {"viscous": 0.4, "coulomb": 0.3, "smoothing_velocity": 0.1}, "armature": 0.07}
    lim = {"lower": -0.2, "upper": 0.2, "stiffness": 500.0, "damping": 3.0}
    joints = [{"type": "revolute", "link": _link(damping=1.0), "limits": lim, **hw},
              {"type": "prismatic", "dh": {"alpha": "pi/2"}, "link": _link(damping=1.0), "limits": lim, **hw},
              {"type": "revolute", "dh": {"a": 0.1}, "link": _link(damping=1.0), "limits": lim, **hw}]
    model, data = _model(_system(joints, gravity=9.81))
    p, Q = np.array([0.1, 0.2, 0.3]), np.array([0.9, 0.1, -0.2, 0.3]) / np.linalg.norm([0.9, 0.1, -0.2, 0.3])
    nu = rng.normal(size=6) * 0.3
    q, qd = np.array([0.25, -0.23, 0.1]), np.array([0.5, 0.2, -0.4])  # two joints in contact
    tau = rng.normal(size=3)
    a0, qdd = up.forward_dynamics(model, data, p, Q, nu, q, qd, tau, np.zeros(6))
    assert np.any(np.abs(data.tau_p) > 5.0)  # the stops push
    inv = up.inverse_dynamics(model, data, p, Q, nu, q, qd, a0, qdd)
    assert np.max(np.abs(inv.tau - tau)) <= 2e-13 * max(1.0, np.abs(tau).max())
    assert np.max(np.abs(inv.w0)) <= 2e-13  # a free vehicle needs no wrench
    qdd2 = rng.normal(size=3)
    inv2 = up.inverse_dynamics(model, data, p, Q, nu, q, qd, a0, qdd2)
    _, qdd3 = up.forward_dynamics(model, data, p, Q, nu, q, qd, inv2.tau, inv2.w0)
    assert np.max(np.abs(qdd3 - qdd2)) <= 2e-13 * max(1.0, np.abs(qdd2).max())


def test_arm_unit_runs_the_same_joint_hardware():
    """The arm unit (manipulator FMU's physics) and the whole system on a fixed base agree:
    the same kernels (arm passes) with the stops, friction and armature; to 1e-15 after
    1 s at 1 ms (measured exactly 0: the two run the same arithmetic on the same ODE)."""
    from uvmms_physics.units import ArmUnit

    hw = {"friction": {"viscous": 0.1, "coulomb": 0.2, "smoothing_velocity": 0.05}, "armature": 0.02,
          "limits": {"lower": -0.1, "upper": 0.1, "stiffness": 300.0, "damping": 1.0}}
    joints = [{"type": "revolute", "link": _link(damping=1.0), **hw},
              {"type": "prismatic", "dh": {"alpha": "pi/2"}, "link": _link(damping=1.0), **hw}]
    d = _system(joints, fixed=True, gravity=9.81)
    model, data = _model(d)
    unit = ArmUnit(up.parse_system(d, "t.yaml"), 0, np.array([0.0, 0.05, 1.0, -0.5]), n_substeps=10)
    unit.tau[:] = [0.3, 2.0]
    for _ in range(100):
        unit.step(0.01)
    x = coarse.initial_state(model, q=[0.0, 0.05], qd=[1.0, -0.5])
    xs = _run(model, data, x, 1e-3, 1000, np.array([0.3, 2.0]), every=1000)
    assert np.max(np.abs(unit.x - xs[-1, 13:])) <= 1e-15
    assert xs[-1, 14] > 0.1  # the boom went past its stop (0.1 m) and is held there


# ----------------------------------------------------------------------------- manipulator FMU


@pytest.mark.integration
def test_manipulator_fmu_with_joint_hardware_equals_the_arm_unit(paper_fmus):
    """The paper's arm3 FMU (the session's build) with stops, friction and armature set
    through its FMI parameters reproduces the library's ArmUnit with the same values in
    the system file, to 1e-9 (the FMU runs the same kernels on the same numbers; measured
    0), while joints 2 and 3 go past their stops (so an FMU that ignored the parameters
    would not match); and a bad value is reported under its FMI name."""
    import yaml

    from orchestrator.fmu import FmuInstance, UnitFailure
    from tests.conftest import PAPER_SYSTEM
    from tests.test_fmu_units import _base_motion, start_arm3
    from uvmms_physics.units import ArmUnit

    params = {"q_up_2": 0.1, "k_stop_2": 50.0, "c_stop_2": 0.5, "q_lo_3": -0.2, "k_stop_3": 30.0,
              "b_visc_1": 0.02, "tau_c_3": 0.01, "v_s_3": 0.05, "armature_1": 0.003, "armature_2": 0.002}
    d = yaml.safe_load(PAPER_SYSTEM.read_text())
    arm = next(a for a in d["manipulators"] if a["name"] == "arm3")
    arm["joints"][0].update(friction={"viscous": 0.02}, armature=0.003)
    arm["joints"][1].update(limits={"upper": 0.1, "stiffness": 50.0, "damping": 0.5}, armature=0.002)
    arm["joints"][2].update(limits={"lower": -0.2, "stiffness": 30.0},
                            friction={"coulomb": 0.01, "smoothing_velocity": 0.05})
    x0 = np.array([0.1, 0.05, -0.1, 0.5, 0.8, -0.6])  # joints 2 and 3 run into their stops
    ref = ArmUnit(up.parse_system(d, "paper+hw"), "arm3", x0, n_substeps=5)
    fmu = FmuInstance("arm3", paper_fmus["arm3"])
    try:
        inp = start_arm3(fmu, {**params, "q0_1": 0.1, "q0_2": 0.05, "q0_3": -0.1,
                               "qd0_1": 0.5, "qd0_2": 0.8, "qd0_3": -0.6}, 1.0)
        out = fmu.transfer(["q_1", "q_2", "q_3", "qd_1", "qd_2", "qd_3", "qdd_1", "qdd_2", "qdd_3"]
                           + [f"w_{i}" for i in range(1, 7)])
        H, worst, q_hi, q_lo = 0.01, 0.0, -np.inf, np.inf
        for n in range(100):
            vA, aA, QA = _base_motion(n * H)
            tau = np.array([0.01, 0.05, -0.02])
            inp.values[:] = np.concatenate([vA, aA, QA, tau])
            fmu.set(inp)
            ref.vA[:], ref.aA[:], ref.QA[:], ref.tau[:] = vA, aA, QA, tau
            ref.evaluate()
            want = np.concatenate([ref.q, ref.qd, ref.qdd, ref.reaction()])
            worst = max(worst, np.max(np.abs(fmu.get(out) - want)) / max(1.0, np.max(np.abs(want))))
            q_hi, q_lo = max(q_hi, ref.q[1]), min(q_lo, ref.q[2])
            fmu.do_step(n * H, H)
            ref.step(H)
        assert worst <= 1e-15, worst  # measured exactly 0: the FMU runs the same kernels
        assert q_hi > 0.1 and q_lo < -0.2, (q_hi, q_lo)  # both stops were reached
    finally:
        fmu.close()
    bad = FmuInstance("arm3", paper_fmus["arm3"])
    try:
        bad.set_start_values({"q_up_2": 0.1, "k_stop_2": -5.0})
        bad.setup(0.0, 1.0)
        with pytest.raises(UnitFailure, match="k_stop_2"):
            bad.enter_init()
            bad.exit_init()
    finally:
        bad.close()


def test_fmu_parameters_carry_the_file_values_both_ways():
    """A system file's stops, friction and armature become the manipulator FMU's start
    values and are read back unchanged (no FMU built: the parameter mapping alone)."""
    from fmus.manipulator.slave import joint_hardware_from_params, joint_hardware_params

    joints = [{"type": "prismatic", "armature": 0.3, "limits": {"upper": 0.5, "stiffness": 1e4, "damping": 20.0},
               "friction": {"viscous": 0.2, "coulomb": 1.5, "smoothing_velocity": 0.01}},
              {"type": "revolute", "limits": {"lower": -1.0, "upper": 2.0, "stiffness": 30.0}},
              {"type": "revolute"}]
    for l, j in enumerate(joints, 1):
        p = {name: val for name, _, _, val in joint_hardware_params(l, j)}
        hw, _ = joint_hardware_from_params(l, p)
        want = {k: v for k, v in j.items() if k != "type"}
        if "limits" in want:
            want["limits"] = {"damping": 0.0, **want["limits"]}
        assert hw == want, (l, hw)
    units = {u for _, u, _, _ in joint_hardware_params(1, joints[0])}
    assert units == {"m", "N/m", "N.s/m", "N", "m/s", "kg"}  # the prismatic joint's SI units
