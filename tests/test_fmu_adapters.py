"""The plant FMUs' adapters (fmus/common/slave.py, fmus/vehicle/slave.py,
fmus/manipulator/slave.py) driven in this process (tests/inprocess_slave.py, as pythonfmu's
binary drives them) against the physics library's units, step by step.

What an adapter is for: move the FMI values into the unit and its outputs out, every one
to the right place (the thruster wrench's [F; M] rows to the unit's [n; f], the 21
upper-triangle inputs into a symmetric M_a, the rates only into the step), evaluate
lazily (an input change makes the next read recompute; a change of aA alone only the
partial evaluation, which must equal the full one), keep and restore its state exactly,
and turn every bad value into a logged error naming the unit, the variable and the time,
never an exception through the C layer.

Bound: the adapter builds its unit from the FMI parameters (floats through the system-file
parser), the reference from the system file; the same numbers, the same kernels, the same
order of operations: measured max deviation 0 over these runs; bound 1e-14 relative (the
bound of the built FMUs in tests/test_fmu_units.py, where the parameters also pass through
16-digit XML start values). The built FMUs are tested through fmpy there; these tests
exist so that the mutation run, which cannot reach code inside a built FMU, reaches the
adapters, and they take well under a second."""
import numpy as np
import pytest

import uvmms_physics as up
from fmus.build import plant_units
from tests.conftest import PAPER_SYSTEM
from tests.inprocess_slave import InProcessSlave
from uvmms_physics import spatial
from uvmms_physics.units import ArmUnit, VehicleUnit

TOL = 1e-14
H = 0.01
SYM6 = [f"{i}{j}" for i in range(1, 7) for j in range(i, 7)]

# the arm's refusal of an attitude that is no unit quaternion: the input, what it is, where it comes from
BAD_QA_01 = ("input QA_1..QA_4 (the attitude of the attachment frame A) has norm 0.223607, not a unit quaternion: "
             "[0.1, 0.0, 0.0, 0.2]; it should come from the vehicle's (or the parent link's) QA<k>_* output")
BAD_QA_05 = ("input QA_1..QA_4 (the attitude of the attachment frame A) has norm 0.5, not a unit quaternion: "
             "[0.5, 0.0, 0.0, 0.0]; it should come from the vehicle's (or the parent link's) QA<k>_* output")


@pytest.fixture(scope="module")
def units():
    spec = up.load_system_file(PAPER_SYSTEM)
    return spec, {u.name: u for u in plant_units(PAPER_SYSTEM, n_substeps=2)}


def _close(got, want, what):
    scale = max(1.0, float(np.max(np.abs(want))))
    assert np.max(np.abs(np.asarray(got) - np.asarray(want))) <= TOL * scale, (what, got, want)


def _sym(upper):
    M = np.zeros((6, 6))
    M[np.triu_indices(6)] = upper
    return M + np.triu(M, 1).T


def _vehicle_pair(units, coupling=0):
    spec, us = units
    x0 = np.concatenate([[0.1, -0.2, 0.3], spatial.quat_from_rpy(0.05, -0.02, 0.3), [0.01, 0, 0.02, 0.1, 0, -0.05]])
    ref = VehicleUnit(spec, x0, n_substeps=3, coupling=("articulated", "wrench")[coupling])
    s = InProcessSlave(us["vehicle"])
    s.set_start_values({"p0_1": 0.1, "p0_2": -0.2, "p0_3": 0.3, "rpy0_1": 0.05, "rpy0_2": -0.02, "rpy0_3": 0.3,
                        "nu0_1": 0.01, "nu0_3": 0.02, "nu0_4": 0.1, "nu0_6": -0.05, "n_substeps": 3,
                        "coupling": coupling})
    s.initialize()
    return ref, s


VEHICLE_OUT = (["p_1", "p_2", "p_3", "Q_1", "Q_2", "Q_3", "Q_4", "roll", "pitch", "yaw"]
               + [f"nu_{i}" for i in range(1, 7)] + [f"nu_dot_{i}" for i in range(1, 7)]
               + [f"w_thr_{i}" for i in range(1, 7)]
               + [f"{g}_{k}_{i}" for k in range(1, 5) for g, n in (("vA", 6), ("aA", 6), ("QA", 4), ("pA", 3))
                  for i in range(1, n + 1)])


def _vehicle_want(ref, wt):
    vA, aA, QA, pA = ref.port_motion()
    ports = np.concatenate([np.concatenate([vA[k], aA[k], QA[k], pA[k]]) for k in range(4)])
    return np.concatenate([ref.x[0:3], ref.x[3:7], ref.rpy(), ref.x[7:13], ref.nu_dot, wt, ports])


@pytest.mark.parametrize("coupling", [0, 1], ids=["articulated", "wrench"])
def test_vehicle_adapter_is_the_vehicle_unit(units, coupling):
    """Every output of the vehicle adapter equals the library's VehicleUnit driven with
    the same thruster forces, port inputs (M_a and b, or the reaction wrenches w, each with
    its rate over the step) and fluid motion, over 12 steps; a change of the thruster
    forces alone between two reads (the partial evaluation) as well."""
    spec, _ = units
    ref, s = _vehicle_pair(units, coupling)
    rng = np.random.default_rng(1)
    A = [rng.normal(size=(6, 6)) * 0.05 for _ in range(4)]
    Mas = [a @ a.T for a in A]
    Tm = spec.vehicle.thruster_matrix
    for n in range(12):
        t = n * H
        u = 5 * np.sin(t + np.arange(8))
        bs = [np.sin(t * (k + 1) + 0.3) * np.array([0.01, 0.02, -0.01, 0.3, -0.2, 1.0]) for k in range(4)]
        ws = [np.cos(t * (k + 2)) * np.array([0.02, -0.01, 0.03, 0.5, 0.4, -0.8]) for k in range(4)]
        rates = [np.array([0.1, -0.2, 0.05, 1.0, 2.0, -1.5]) * (k + 1) for k in range(4)]
        Ma_rate = [0.01 * (k + 1) * np.eye(6) for k in range(4)]
        v_f, a_f = [0.1 * np.sin(t), -0.05, 0.02], [0.0, 0.01, -0.02 * np.cos(t)]
        names = [f"u_{j}" for j in range(1, 9)] + ["v_f_1", "v_f_2", "v_f_3", "a_f_1", "a_f_2", "a_f_3"]
        vals = list(u) + list(v_f) + list(a_f)
        for k in range(1, 5):
            names += [f"Ma_{k}_{ij}" for ij in SYM6] + [f"b_{k}_{i}" for i in range(1, 7)]
            names += [f"w_{k}_{i}" for i in range(1, 7)]
            names += [f"Ma_{k}_{ij}_rate" for ij in SYM6] + [f"b_{k}_{i}_rate" for i in range(1, 7)]
            names += [f"w_{k}_{i}_rate" for i in range(1, 7)]
            vals += list(Mas[k - 1][np.triu_indices(6)]) + list(bs[k - 1]) + list(ws[k - 1])
            vals += list(Ma_rate[k - 1][np.triu_indices(6)]) + list(rates[k - 1]) + list(-rates[k - 1])
        s.set(names, vals)
        wt = Tm @ u
        ref.w_thr[:] = np.concatenate([wt[3:], wt[:3]])
        ref.v_f[:], ref.a_f[:] = v_f, a_f
        ref.Ma[:], ref.b[:], ref.w[:] = np.array(Mas), np.array(bs), np.array(ws)
        ref.evaluate()
        _close(s.get(VEHICLE_OUT), _vehicle_want(ref, ref.w_thr), ("full", n))
        u2 = u + 3.0  # the partial evaluation: thruster forces alone changed
        s.set([f"u_{j}" for j in range(1, 9)], u2)
        wt2 = Tm @ u2
        ref.w_thr[:] = np.concatenate([wt2[3:], wt2[:3]])
        ref.evaluate()
        _close(s.get(VEHICLE_OUT), _vehicle_want(ref, ref.w_thr), ("partial", n))
        assert s.do_step(t, H)
        ref.Ma_rate[:], ref.b_rate[:], ref.w_rate[:] = np.array(Ma_rate), np.array(rates), -np.array(rates)
        ref.step(H)
    ref.evaluate()
    assert np.linalg.norm(ref.x[7:13] - [0.01, 0, 0.02, 0.1, 0, -0.05]) > 1e-3  # it moved
    _close(s.get(VEHICLE_OUT[:16]), _vehicle_want(ref, ref.w_thr)[:16], "after the last step")


ARM_OUT = (["q_1", "q_2", "q_3", "qd_1", "qd_2", "qd_3", "qdd_1", "qdd_2", "qdd_3"]
           + [f"Ma_{ij}" for ij in SYM6] + [f"b_{i}" for i in range(1, 7)] + [f"w_{i}" for i in range(1, 7)])
ARM_MON = ["p_ee_1", "p_ee_2", "p_ee_3", "Q_ee_1", "Q_ee_2", "Q_ee_3", "Q_ee_4"] + \
    [f"F_{l}_{i}" for l in range(1, 4) for i in range(1, 7)] + [f"p_b_{l}_{i}" for l in range(1, 4) for i in (1, 2, 3)]
ARM_FLOW = [f"{f}_{l}_{i}" for f in ("v_f", "a_f") for l in (1, 2, 3) for i in (1, 2, 3)]  # per link
ARM_IN = ([f"vA_{i}" for i in range(1, 7)] + [f"aA_{i}" for i in range(1, 7)] + [f"QA_{i}" for i in range(1, 5)]
          + [f"pA_{i}" for i in range(1, 4)] + ["tau_1", "tau_2", "tau_3"] + [f"f_ee_{i}" for i in range(1, 7)]
          + ARM_FLOW + [f"vA_{i}_rate" for i in range(1, 7)] + [f"aA_{i}_rate" for i in range(1, 7)]
          + [f"QA_{i}_rate" for i in range(1, 5)])


def _arm_want(ref):
    p_ee, R_ee = ref.end_effector()
    out = np.concatenate([ref.q, ref.qd, ref.qdd, ref.Ma[np.triu_indices(6)], ref.b, ref.reaction()])
    return out, np.concatenate([p_ee, spatial.rot_to_quat(R_ee), ref.joint_wrenches().ravel(),
                                ref.cob_positions().ravel()])


def _arm_pair(units, name="arm3"):
    spec, us = units
    ref = ArmUnit(spec, name, np.array([0.1, -0.3, 0.4, 0.5, 0.0, -0.2]), n_substeps=3)
    s = InProcessSlave(us[name])
    s.set_start_values({"q0_1": 0.1, "q0_2": -0.3, "q0_3": 0.4, "qd0_1": 0.5, "qd0_3": -0.2, "n_substeps": 3})
    s.initialize()
    return ref, s


def test_manipulator_adapter_is_the_arm_unit(units):
    """Every output of the manipulator adapter (joint state and acceleration, M_a's upper
    triangle, b, the reaction w, and the monitors: end effector and joint wrenches) equals
    the library's ArmUnit with the same base motion (and its rates over the step), joint
    torques, end-effector wrench and fluid motion (each link its own), over 12 steps; after a change of aA
    alone (the partial evaluation: the forward pass only) as well."""
    ref, s = _arm_pair(units)
    w = 2 * np.pi / 3
    for n in range(12):
        t = n * H
        vA = np.array([0.2 * np.sin(w * t), -0.1 * np.cos(w * t), 0.3 * np.sin(2 * w * t), 0.1, -0.05 * t, 0.02])
        aA = np.array([0.2 * w * np.cos(w * t), 0.1 * w * np.sin(w * t), 0.6 * w * np.cos(2 * w * t), 0, -0.05, 0])
        QA = spatial.quat_from_rpy(0.2 * np.sin(w * t), 0.1, 0.3 * t)
        pA = np.array([0.1, -0.2 * t, 0.3])
        tau = np.array([0.01 * np.sin(t), 0.05, -0.02 * t])
        f_ee = np.array([0.01, -0.02, 0.0, 0.5 * np.cos(t), 0.2, -0.3])
        v_f = np.array([[0.1, 0.0, -0.05 * t], [0.0, 0.1 * t, 0.02], [-0.1, 0.03, 0.0]])  # (link, xyz)
        a_f = np.array([[0.0, 0.02, 0.0], [0.01, 0.0, -0.03], [0.0, -0.02, 0.04 * np.cos(t)]])
        vA_r, aA_r, QA_r = np.linspace(-0.3, 0.3, 6), np.linspace(0.2, -0.4, 6), np.array([0.0, 0.05, -0.02, 0.01])
        s.set(ARM_IN, np.concatenate([vA, aA, QA, pA, tau, f_ee, v_f.ravel(), a_f.ravel(), vA_r, aA_r, QA_r]))
        ref.vA[:], ref.aA[:], ref.QA[:], ref.pA[:], ref.tau[:], ref.f_ee[:] = vA, aA, QA, pA, tau, f_ee
        ref.v_f[:], ref.a_f[:] = v_f, a_f
        ref.evaluate()
        out, mon = _arm_want(ref)
        _close(s.get(ARM_OUT), out, ("full", n))
        _close(s.get(ARM_MON), mon, ("monitors", n))
        aA2 = aA + np.array([0.3, -0.2, 0.5, 1.0, -0.4, 0.2])
        s.set([f"aA_{i}" for i in range(1, 7)], aA2)
        ref.aA[:] = aA2
        ref.evaluate()
        out2, mon2 = _arm_want(ref)
        assert np.max(np.abs(out2[6:9] - out[6:9])) > 1e-3  # qdd moved with aA
        _close(s.get(ARM_OUT), out2, ("partial", n))
        _close(s.get(ARM_MON), mon2, ("monitors after aA", n))
        assert s.do_step(t, H)
        ref.vA_rate[:], ref.aA_rate[:], ref.QA_rate[:] = vA_r, aA_r, QA_r
        ref.step(H)
    assert np.max(np.abs(ref.x[:3] - [0.1, -0.3, 0.4])) > 1e-3  # the arm moved
    s.set(ARM_IN[:19], np.concatenate([ref.vA, ref.aA, ref.QA, ref.pA]))
    ref.evaluate()
    _close(s.get(ARM_OUT[:6]), np.concatenate([ref.q, ref.qd]), "after the last step")


def test_state_saved_restored_and_serialised_exactly(units):
    """fmi2GetFMUstate / SetFMUstate and the serialised form: steps redone from a restored
    state (in memory, or through bytes) give bit-identical outputs; a buffer of another
    unit or a changed byte is refused (logged, the instance untouched)."""
    for name, outs in (("vehicle", VEHICLE_OUT), ("arm1", ARM_OUT)):
        s = InProcessSlave(units[1][name])
        s.initialize()
        tau = [f"u_{j}" for j in range(1, 9)] if name == "vehicle" else ["tau_1", "tau_2", "tau_3"]
        s.set(tau, np.linspace(-2, 3, len(tau)))
        assert s.do_step(0.0, H)
        state = s.slave._get_fmu_state()
        blob = s.slave._fmu_state_to_bytes(state)
        runs = []
        for restore in (None, state, s.slave._fmu_state_from_bytes(blob)):
            if restore is not None:
                assert s.slave._set_fmu_state(restore)
            for k in range(1, 4):
                assert s.do_step(k * H, H)
            runs.append(s.get(outs))
        assert np.array_equal(runs[0], runs[1]) and np.array_equal(runs[0], runs[2]), name
        bad = bytearray(blob)
        bad[len(bad) // 2] ^= 0xFF
        with pytest.raises(ValueError, match="fmi2DeSerializeFMUstate: .*checksum"):
            s.slave._fmu_state_from_bytes(bytes(bad))
        before = s.get(outs)
        with pytest.raises(ValueError, match="not taken from this FMU"):
            s.slave._set_fmu_state({"fp": "another", "time": 0.0})
        assert np.array_equal(s.get(outs), before)
        assert s.errors() and "fmi2SetFMUstate" in s.errors()[-1] and "not taken from this FMU" in s.errors()[-1]
    other = InProcessSlave(units[1]["arm2"])
    with pytest.raises(ValueError, match="another FMU"):  # arm1's state
        other.slave._fmu_state_from_bytes(blob)


def test_bad_values_are_logged_errors_naming_unit_variable_and_time(units):
    """Each failure is fmi2Discard (do_step returns False) or a failed initialisation,
    with one logged error naming the instance, the time and the variable; after an
    error the unit refuses to step again, saying why."""
    _, us = units
    s = InProcessSlave(us["arm1"], "arm1")
    assert not s.do_step(0.0, H)  # before initialisation
    assert s.errors()[-1].startswith("arm1 at t = 0 s: doStep called before initialization succeeded")
    s = InProcessSlave(us["arm1"], "arm1")
    s.initialize()
    assert s.do_step(0.0, H)
    s.set(["tau_2"], [np.nan])
    assert not s.do_step(H, H)
    assert s.errors() == ["arm1 at t = 0.01 s: input tau_2 is not finite (NaN or inf)"]
    assert not s.do_step(2 * H, H)
    assert s.errors()[-1] == f"arm1: cannot step after an error: {s.errors()[0]}"

    s = InProcessSlave(us["arm1"], "arm1")
    s.initialize()
    s.set(["tau_1", "tau_3"], [1e308, 1e308])  # finite, though their sum overflows: not a bad input
    with np.errstate(over="ignore", invalid="ignore"):
        s.do_step(0.0, H)  # (the state then diverges: reported as such, not as the inputs)
    assert not [e for e in s.errors() if "(NaN or inf)" in e], s.errors()

    s = InProcessSlave(us["arm1"], "arm1")
    s.initialize()
    s.set(["QA_1", "QA_2", "QA_3", "QA_4"], [0.1, 0.0, 0.0, 0.2])
    assert not s.do_step(0.0, H)
    assert s.errors() == ["arm1 at t = 0 s: " + BAD_QA_01]
    # an attitude a host never set (every connector started at 0, as fmpy's simulate_ssp does):
    # named with that cause and what to connect
    s = InProcessSlave(us["arm1"], "arm1")
    s.initialize()
    s.set(["QA_1", "QA_2", "QA_3", "QA_4"], [0.0, 0.0, 0.0, 0.0])
    assert not s.do_step(0.0, H)
    (err,) = s.errors()
    assert err.startswith("arm1 at t = 0 s: input QA_1..QA_4 (the attitude of the attachment frame A) is (0, 0, 0, 0)")
    assert "the host never set it" in err and "simulate_ssp" in err and "QA<k>_* output" in err

    for unit, values, expected in (
            ("arm2", {"m_2": -0.5}, "parameter m_2"),
            ("arm2", {"n_substeps": 0}, "parameter n_substeps: expected >= 1, got 0"),
            ("vehicle", {"n_substeps": 0}, "parameter n_substeps: expected >= 1, got 0"),
            ("vehicle", {"coupling": 2}, "parameter coupling: expected 0 (articulated) or 1 (wrench), got 2")):
        s = InProcessSlave(us[unit], unit)
        s.set_start_values(values)
        s.initialize()
        s.get(["p_1" if unit == "vehicle" else "q_1"])  # a failed build is not taken as ready: no evaluation
        assert len(s.errors()) == 1 and s.errors()[0].startswith(f"{unit} at t = 0 s: {expected}") \
            and "\n" not in s.errors()[0], (values, s.errors())
        assert not s.do_step(0.0, H)


def test_outputs_in_initialization_mode_follow_the_parameters(units):
    """Outputs read in initialization mode (the InitialUnknowns) come from the parameters
    set so far; a parameter set after such a read rebuilds the unit, at the next read and
    at exit initialization mode, and the run starts from the new value."""
    _, us = units
    s = InProcessSlave(us["arm1"])
    s.slave.setup_experiment(0.0, None, None)
    s.slave.enter_initialization_mode()
    assert np.array_equal(s.get(["q_1", "q_2"]), [0.0, 0.0])
    s.set_start_values({"q0_1": 0.25})
    assert s.get(["q_1"])[0] == 0.25
    s.set(["q0_2"], [-0.5])  # a parameter through fmi2SetReal
    s.slave.exit_initialization_mode()
    assert np.array_equal(s.get(["q_1", "q_2"]), [0.25, -0.5])
    assert s.errors() == []


def test_steps_are_put_on_the_masters_grid(units):
    """A step size an ulp off the first one, and a time a rounding off t0 + n h0, are
    taken as on the grid (the state after the step is bit-identical to that of the exact
    step); a step size that differs by more than 1e-9 of it is taken as it is."""
    _, us = units
    runs = []
    for dt in (0.0, 3e-18, 1e-6):
        s = InProcessSlave(us["arm1"])
        s.initialize()
        s.set(["tau_1", "tau_2"], [0.5, -0.3])
        assert s.do_step(0.0, H)
        assert s.do_step(H + dt * 0.5, H * (1 + dt))
        runs.append((s.get(["q_1", "q_2", "qd_1", "qd_2"]), s.slave._time))
    assert np.array_equal(runs[0][0], runs[1][0]) and runs[0][1] == runs[1][1] == 2 * H
    assert not np.array_equal(runs[0][0], runs[2][0]) and runs[2][1] != 2 * H


def test_units_refuse_bad_settings_naming_the_setting(units):
    """The library's units (uvmms_physics.units) say which setting is wrong and what was
    expected; a state that stops being finite is reported, not carried on."""
    spec, _ = units
    with pytest.raises(ValueError, match=r"^Unknown coupling 'naive'\. Must be one of \['articulated', 'wrench'\]\.$"):
        VehicleUnit(spec, coupling="naive")
    for make in (lambda: VehicleUnit(spec, n_substeps=0), lambda: ArmUnit(spec, 0, n_substeps=0)):
        with pytest.raises(ValueError, match=r"^n_substeps must be >= 1, got 0$"):
            make()
    with pytest.raises(ValueError, match=r"^Unknown arm 'arm9'\. Must be one of \['arm1', 'arm2', 'arm3', 'arm4'\]\.$"):
        ArmUnit(spec, "arm9")
    for link in (0, 4):
        with pytest.raises(ValueError, match=rf"^port on link {link}: expected a link 1\.\.3$"):
            ArmUnit(spec, 0, ports=[(link, np.zeros(3), np.zeros(3))])
    from uvmms_physics.units import LinkUnit
    for link in (-1, 3):
        with pytest.raises(ValueError, match=rf"^link {link}: expected 0\.\.2$"):
            LinkUnit(spec, "arm1", link)
    assert VehicleUnit(spec, n_substeps=1).n_substeps == 1 and ArmUnit(spec, "arm2", n_substeps=1).n_substeps == 1
    arm = ArmUnit(spec, "arm1")
    arm.tau[:] = np.nan
    with pytest.raises(FloatingPointError, match=r"^arm1 state is not finite$"):
        arm.step(H)
    veh = VehicleUnit(spec)
    veh.w_thr[:] = np.inf
    with pytest.raises(FloatingPointError, match=r"^vehicle state or coupling inputs are not finite \(diverged\)$"):
        veh.step(H)


def test_the_adapters_tables_give_each_variable_the_unit_its_meaning_says(units):
    """The tables the adapters build (in this process) against the units of
    tests/test_fmu_units_semantic.py's rules, from each variable's meaning: the built FMUs
    are checked there, but come from a cache the mutation run does not rebuild."""
    from tests.test_fmu_units_semantic import expected_unit

    _, us = units
    spec = up.load_system_file(PAPER_SYSTEM)
    bad = []
    for name, u in us.items():
        joints = [] if name == "vehicle" else [j.type for j in next(a for a in spec.arms if a.name == name).joints]
        for v in InProcessSlave(u).slave.tab.vars:
            if v.causality in ("input", "output") and expected_unit(v.name, joints) != (v.unit or "1"):
                bad.append(f"{name}.{v.name}: {v.unit!r}, expected {expected_unit(v.name, joints)!r}")
    assert not bad, bad


HOOKS = ("compute_outputs", "compute_outputs_partial", "compute_state_outputs", "compute_monitors", "initialize")


def _counted(s):
    """The adapter's compute hooks, each wrapped to count its calls (the real methods run)."""
    calls = dict.fromkeys(HOOKS, 0)
    for name in HOOKS:
        real = getattr(s.slave, name)

        def wrapped(real=real, name=name):
            calls[name] += 1
            return real()
        setattr(s.slave, name, wrapped)
    return calls


def _delta(calls, before):
    return {k: v - before[k] for k, v in calls.items() if v != before[k]}


def test_outputs_are_evaluated_once_per_change_and_only_what_is_read(units):
    """The lazy evaluation fmus/common/slave.py promises, counted on the manipulator
    adapter: an output read after an input change evaluates once, a second read not at
    all; joint positions and rates (outputs of the state alone) need no evaluation after
    an input change and only compute_state_outputs after a step or a state restore; a
    change of aA alone is the partial evaluation; the monitors (end effector, joint
    wrenches) are computed only when read, once per change. Each read's values are those
    of a fresh adapter given the same history (the counts save work, never change values)."""
    _, us = units
    s = InProcessSlave(us["arm1"])
    calls = _counted(s)
    s.initialize()
    assert calls["initialize"] == 1
    q, qdd, mon = ["q_1", "qd_2"], ["qdd_1", "b_3", "w_6"], ["p_ee_1", "F_2_4"]
    steps = [
        ("first read", None, qdd, {"compute_outputs": 1}),
        ("read again", None, qdd + q, {}),
        ("tau changed, state read", ("tau", [0.2, -0.1, 0.05]), q, {}),
        ("parameters read", None, ["g", "q0_1"], {}),
        ("then an acceleration read", None, qdd, {"compute_outputs": 1}),
        ("aA alone", ("aA", [0.1, 0.2, -0.3, 0.5, 0.0, 1.0]), qdd, {"compute_outputs_partial": 1}),
        ("read again", None, qdd, {}),
        ("monitors", None, mon, {"compute_monitors": 1}),
        ("monitors again", None, mon, {}),
        ("tau changed, monitors read", ("tau", [0.1, 0.0, 0.0]), mon, {"compute_outputs": 1, "compute_monitors": 1}),
        ("step", "step", q, {"compute_state_outputs": 1}),
        ("state read again", None, q, {}),
        ("acceleration after the step", None, qdd, {"compute_outputs": 1}),
        ("restored state", "restore", q, {"compute_state_outputs": 1}),
        ("acceleration after the restore", None, qdd, {"compute_outputs": 1}),
        ("partial after a step", "step", [], {}),
        ("aA alone after a step", ("aA", [0.0, 0.1, 0.0, 0.0, 0.2, 0.0]), qdd, {"compute_outputs": 1}),
    ]
    saved = None
    t = 0.0
    for what, action, reads, want in steps:
        before = dict(calls)
        if action == "step":
            saved = s.slave._get_fmu_state()
            assert s.do_step(t, H)
            t += H
        elif action == "restore":
            assert s.slave._set_fmu_state(saved)
        elif action is not None:
            s.set([f"{action[0]}_{i}" for i in range(1, len(action[1]) + 1)], action[1])
        got = s.get(reads) if reads else None
        assert _delta(calls, before) == want, (what, _delta(calls, before))
        if reads:
            fresh = InProcessSlave(us["arm1"])
            fresh.initialize()
            fresh.slave._set_fmu_state(s.slave._get_fmu_state())
            fresh.set(ARM_INPUTS, s.get(ARM_INPUTS))
            assert np.array_equal(got, fresh.get(reads)), what


ARM_INPUTS = ([f"vA_{i}" for i in range(1, 7)] + [f"aA_{i}" for i in range(1, 7)] + [f"QA_{i}" for i in range(1, 5)]
              + [f"pA_{i}" for i in range(1, 4)] + ["tau_1", "tau_2", "tau_3"] + [f"f_ee_{i}" for i in range(1, 7)]
              + ARM_FLOW)


def test_vehicle_state_outputs_after_a_step_need_no_evaluation(units):
    """The vehicle adapter (every input group partial, STATE_OUTPUTS): after a step the
    pose and twist outputs come from compute_state_outputs alone, an input change then
    costs one evaluation at the next read of an acceleration, none at a read of the pose."""
    _, us = units
    s = InProcessSlave(us["vehicle"])
    calls = _counted(s)
    s.initialize()
    pose, acc = ["p_1", "Q_1", "roll", "nu_4", "pA_2_3"], ["nu_dot_3", "aA_1_2", "w_thr_4"]
    s.get(acc)
    before = dict(calls)
    s.set(["u_1", "u_2"], [3.0, -2.0])
    s.get(pose)
    assert _delta(calls, before) == {}
    s.get(acc)
    assert _delta(calls, before) == {"compute_outputs_partial": 1, "compute_outputs": 1}  # (the vehicle's partial is the full)
    before = dict(calls)
    assert s.do_step(0.0, H)
    s.get(pose)
    s.get(pose)
    assert _delta(calls, before) == {"compute_state_outputs": 1}
    s.set(["u_3"], [1.0])
    s.get(pose)
    assert _delta(calls, before) == {"compute_state_outputs": 1}
    s.get(acc)
    assert _delta(calls, before) == {"compute_state_outputs": 1, "compute_outputs": 1}


def test_an_integer_parameter_set_in_initialization_mode_rebuilds_the_unit(units):
    """fmi2SetInteger of a parameter after an output read in initialization mode (the
    coupling: articulated -> wrench) rebuilds the unit before the next read: the vehicle's
    acceleration is then the wrench coupling's (the arms' reaction w counts, their M_a
    does not), the library's VehicleUnit in that coupling; exit initialization mode does not
    build it again, and nothing is built before initialization mode. Bound 1e-14 relative
    (the same kernels; measured 0)."""
    spec, us = units
    s = InProcessSlave(us["vehicle"])
    calls = _counted(s)
    s.slave.setup_experiment(0.0, None, None)
    s.get(["nu_dot_1"])  # before initialization mode: the start values, nothing built
    assert calls["initialize"] == 0
    s.slave.enter_initialization_mode()
    M = 2.0 * np.eye(6)
    w = np.array([0.1, -0.2, 0.3, 5.0, -4.0, 3.0])
    s.set([f"Ma_1_{ij}" for ij in SYM6] + [f"w_1_{i}" for i in range(1, 7)], list(M[np.triu_indices(6)]) + list(w))
    acc = [f"nu_dot_{i}" for i in range(1, 7)]
    articulated = s.get(acc)
    vr = s.vr["coupling"]
    s.slave.set_integer([vr], [1])
    wrench = s.get(acc)
    s.slave.exit_initialization_mode()
    assert calls["initialize"] == 2
    ref = VehicleUnit(spec, coupling="wrench", n_substeps=2)
    ref.Ma[0], ref.w[0] = M, w
    ref.evaluate()
    assert np.max(np.abs(wrench - ref.nu_dot)) <= 1e-14 * max(1.0, np.max(np.abs(ref.nu_dot)))
    assert np.max(np.abs(wrench - articulated)) > 1e-3
    assert s.get(acc) == pytest.approx(list(wrench), abs=0, rel=0)


def test_steps_are_put_on_the_grid_of_their_start_time(units):
    """The master's grid is t_start + n h0 (t_start from fmi2SetupExperiment): a time a
    rounding off it is taken as on it; the time after a step is the next grid point,
    exactly, and the step size an ulp off h0 is h0 (bit-identical states)."""
    _, us = units
    t0 = 7.3
    runs = []
    for off in (False, True):
        s = InProcessSlave(us["arm1"])
        s.initialize(start_time=t0)
        s.set(["tau_1", "tau_2"], [0.5, -0.3])
        assert s.do_step(t0, H)
        assert s.slave._time == t0 + 1 * H
        t1, h1 = (np.nextafter(t0 + H, 10.0), H * (1 + 4e-16)) if off else (t0 + H, H)  # an ulp off, both
        assert h1 != H or not off
        assert s.do_step(t1, h1)
        assert s.slave._time == t0 + 2 * H, s.slave._time
        runs.append(s.get(["q_1", "q_2", "qd_1", "qd_2"]))
    assert np.array_equal(runs[0], runs[1])


def test_failures_are_one_line_errors_and_a_failed_evaluation_is_tried_again(units):
    """An output read whose evaluation fails (a base attitude that is not a quaternion)
    logs one error line naming the unit, the time and the input, and is not taken as
    done: the next read tries again (and says so again); a good input then gives the
    outputs. Inputs that are not finite are named, up to six of them. An exception of a
    kind the adapter does not expect is logged with its type and the traceback. A value
    reference that is not a Real is refused naming the unit (the binary makes it an
    fmi2Error)."""
    _, us = units
    s = InProcessSlave(us["arm1"], "arm1")
    s.initialize()
    s.set(["QA_1", "QA_4"], [0.1, 0.2])
    s.get(["qdd_1"])
    s.get(["qdd_1"])
    assert s.errors() == ["arm1 at t = 0 s: " + BAD_QA_01] * 2
    s.set(["QA_1", "QA_4"], [0.5, 0.0])  # |QA|^2 = 0.25 exactly: still refused
    s.get(["qdd_1"])
    assert s.errors()[-1] == "arm1 at t = 0 s: " + BAD_QA_05
    q = InProcessSlave(us["arm1"], "arm1")
    q.initialize()
    q.set(["QA_1"], [0.5])
    assert not q.do_step(0.0, H)  # the adapter's own check before a step: |QA|^2 = 0.25 is refused too
    assert q.errors() == ["arm1 at t = 0 s: " + BAD_QA_05]
    s.set(["QA_1", "QA_4"], [1.0, 0.0])
    ref = InProcessSlave(us["arm1"])
    ref.initialize()
    assert np.array_equal(s.get(["qdd_1", "b_2"]), ref.get(["qdd_1", "b_2"]))

    s = InProcessSlave(us["arm1"], "arm1")
    s.initialize()
    names = ["tau_1", "tau_3", "f_ee_1", "f_ee_2", "f_ee_3", "f_ee_4", "f_ee_5", "f_ee_6"]
    s.set(names, [np.nan, np.inf, np.nan, np.nan, -np.inf, np.nan, np.nan, np.nan])
    assert not s.do_step(0.0, H)
    assert s.errors() == ["arm1 at t = 0 s: input tau_1, tau_3, f_ee_1, f_ee_2, f_ee_3, f_ee_4 is not finite (NaN or inf)"]

    for name in ("tau_2", "aA_2"):  # read before a step: the full and the partial evaluation
        s = InProcessSlave(us["arm1"], "arm1")
        s.initialize()
        s.get(["qdd_1"])
        s.set([name], [np.nan])
        s.get(["qdd_1"])
        assert s.errors() == ["arm1 at t = 0 s: joint acceleration is not finite (diverging coupling?)"], name
    s = InProcessSlave(us["arm1"], "arm1")
    s.initialize()
    s.set(["tau_1", "tau_3"], [1e308, 1e308])
    with np.errstate(all="ignore"):
        assert not s.do_step(0.0, H)
    assert s.errors() == ["arm1 at t = 0 s: arm1 state is not finite"]  # the unit's name reaches its message

    s = InProcessSlave(us["arm1"], "arm1")
    s.initialize()
    try:
        raise RuntimeError("boom")
    except RuntimeError as exc:
        s.slave._report(exc)
    (msg,) = s.errors()
    assert msg.startswith("arm1 at t = 0 s: RuntimeError('boom')\nTraceback (most recent call last):") and \
        msg.rstrip().endswith("RuntimeError: boom"), msg
    vr_int = s.vr["n_substeps"]
    with pytest.raises(TypeError, match=rf"^arm1: value reference is not a Real in \({s.vr['tau_1']}, {vr_int}\)$"):
        s.slave.get_real([s.vr["tau_1"], vr_int])


def test_a_state_of_another_unit_is_refused_and_a_restored_state_keeps_its_time(units):
    """fmi2SetFMUstate with the state of another kind of unit (the vehicle's given to an
    arm) changes nothing and logs why, naming the unit; a restored state brings its time
    back; a state read back from bytes serialises to the same bytes; what is not a
    buffer at all is refused as well."""
    _, us = units
    veh = InProcessSlave(us["vehicle"])
    veh.initialize()
    arm = InProcessSlave(us["arm1"], "arm1")
    arm.initialize()
    arm.set(["tau_1"], [0.3])
    assert arm.do_step(0.0, H)
    saved = arm.slave._get_fmu_state()
    blob = arm.slave._fmu_state_to_bytes(saved)
    assert arm.slave._fmu_state_to_bytes(arm.slave._fmu_state_from_bytes(blob)) == blob
    before = arm.get(["q_1", "qd_1", "qdd_1"])
    with pytest.raises(ValueError, match="not taken from this FMU"):  # fmi2Error through the binary
        arm.slave._set_fmu_state(veh.slave._get_fmu_state())
    (msg,) = arm.errors()
    assert msg.startswith("arm1 at t = 0.01 s: ") and "\n" not in msg, msg
    assert np.array_equal(arm.get(["q_1", "qd_1", "qdd_1"]), before)
    arm2 = InProcessSlave(us["arm1"], "arm1")
    arm2.initialize()
    assert arm2.do_step(0.0, H) and arm2.do_step(H, H)
    assert arm2.slave._set_fmu_state(saved) and arm2.slave._time == H
    with pytest.raises(ValueError, match=r"^\w+: fmi2DeSerializeFMUstate: .{10,}"):
        arm2.slave._fmu_state_from_bytes("not bytes")


def test_variable_step_sizes_keep_the_first_steps_grid(units):
    """After a step of another size (the master may vary it), times are still put on the
    grid t_start + n h0 of the first step size: a step of 0.02 from a time an ulp after
    0.01 ends on 0.03 exactly, the next from an ulp after 0.03 on 0.04; a time 1e-9 s off the grid (1e-7 of the step, more
    than the 1e-9 of it taken as rounding) is taken as it is."""
    _, us = units
    s = InProcessSlave(us["arm1"])
    s.initialize()
    assert s.do_step(0.0, 0.01) and s.do_step(np.nextafter(0.01, 1.0), 0.02)
    assert s.slave._time == 0.03
    assert s.do_step(np.nextafter(0.03, 1.0), 0.01)
    assert s.slave._time == 0.04
    assert s.do_step(0.04 + 1e-9, 0.01)
    assert s.slave._time == 0.05 + 1e-9


@pytest.mark.parametrize("kind", ["link", "carrier"])
def test_the_ports_of_an_arm_adapter_are_the_units(units, kind):
    """The port frames of the manipulator adapter (a link unit of the refined approach,
    arm1_link1, its port at its own frame; and an arm carrying a tool at a port on its last
    link, off its frame and turned): the child's M_a and b (upper triangle, with rates
    over the step) go into the unit, the port's twist, acceleration, attitude and origin
    come out, equal to the library's ArmUnit with the same port, over 6 steps. Bound as
    above (1e-14 relative; measured 0)."""
    from fmus.build import UnitSpec, refined_units
    from uvmms_physics.units import ArmUnit, link_spec

    spec, us = units
    if kind == "link":
        u = next(x for x in refined_units(PAPER_SYSTEM, n_substeps=2) if x.name == "arm1_link1")
        sub = link_spec(spec, 0, 0)
        ref = ArmUnit(sub, 0, np.zeros(2), n_substeps=2, ports=[(1, np.zeros(3), np.zeros(3))])
        tau = ["tau_1"]
    else:
        pos, rpy = [0.05, -0.02, 0.1], [0.1, -0.2, 0.3]
        d = dict(us["arm1"].defaults, ports=[{"link": 3, "position": pos, "rpy": rpy}])
        u = UnitSpec("manipulator", "arm1", d)
        sub = spec
        ref = ArmUnit(spec, 0, np.zeros(6), n_substeps=2, ports=[(3, np.array(pos), np.array(rpy))])
        tau = ["tau_1", "tau_2", "tau_3"]
    s = InProcessSlave(u)
    s.initialize()
    rng = np.random.default_rng(8)
    A = rng.normal(size=(6, 6)) * 0.3
    outs = ["q_1", "qd_1", "qdd_1", "b_1", "b_6", "w_2"] + [f"{g}_1_{i}" for g, n in (("vC", 6), ("aC", 6), ("QC", 4), ("pC", 3))
                                                        for i in range(1, n + 1)]
    for n in range(6):
        Ma = A @ A.T + np.eye(6) * (1 + 0.1 * n)
        b = rng.normal(size=6)
        Ma_r, b_r = np.eye(6) * 0.5, rng.normal(size=6)
        vA, aA, pA = rng.normal(size=6) * 0.3, rng.normal(size=6), rng.normal(size=3)
        QA = spatial.quat_from_rpy(*rng.normal(size=3))
        t = rng.normal(size=len(tau))
        names = ([f"MaC_1_{ij}" for ij in SYM6] + [f"bC_1_{i}" for i in range(1, 7)]
                 + [f"MaC_1_{ij}_rate" for ij in SYM6] + [f"bC_1_{i}_rate" for i in range(1, 7)]
                 + [f"vA_{i}" for i in range(1, 7)] + [f"aA_{i}" for i in range(1, 7)]
                 + [f"QA_{i}" for i in range(1, 5)] + [f"pA_{i}" for i in range(1, 4)] + tau)
        s.set(names, np.concatenate([Ma[np.triu_indices(6)], b, Ma_r[np.triu_indices(6)], b_r, vA, aA, QA, pA, t]))
        ref.Ma_c[0], ref.b_c[0], ref.vA[:], ref.aA[:], ref.QA[:], ref.pA[:], ref.tau[:] = Ma, b, vA, aA, QA, pA, t
        ref.evaluate()
        vC, aC, QC, pC = ref.port_motion()
        want = np.concatenate([ref.x[:1], ref.x[ref.L:ref.L + 1], ref.qdd[:1], ref.b[[0, 5]], ref.reaction()[1:2],
                               vC[0], aC[0], QC[0], pC[0]])
        got = s.get(outs)
        assert np.max(np.abs(got - want)) <= 1e-14 * max(1.0, np.max(np.abs(want))), (kind, n, got - want)
        assert s.do_step(n * H, H)
        ref.Ma_c_rate[0], ref.b_c_rate[0] = Ma_r, b_r
        ref.step(H)
    assert np.max(np.abs(ref.x)) > 1e-3


def test_vehicle_adapter_settings_ports_and_bad_parameters(units):
    """The vehicle adapter's own parameters: attachment frames moved and turned
    (r_A1_*, rpy_A1_*) give the ports' motion of a VehicleUnit with those ports; one RK4
    substep (n_substeps = 1) is a valid setting; fixed = 1 holds the vehicle at its start
    pose whatever the thrusters do; a bad g, rho or thruster entry is refused naming the
    FMI parameter and the system-file field; coupling inputs that overflow make the
    acceleration an error naming it, not numbers. Bound 1e-14 relative (measured 0)."""
    spec, us = units
    pos, rpy = [0.3, -0.1, 0.05], [0.2, -0.3, 0.4]
    s = InProcessSlave(us["vehicle"])
    s.set_start_values({"r_A1_1": pos[0], "r_A1_2": pos[1], "r_A1_3": pos[2], "rpy_A1_1": rpy[0],
                        "rpy_A1_2": rpy[1], "rpy_A1_3": rpy[2], "nu0_1": 0.2, "nu0_5": -0.3, "n_substeps": 1})
    s.initialize()
    ports = [(pos, rpy)] + [(a.attachment_position, a.attachment_rpy) for a in spec.arms[1:]]
    ref = VehicleUnit(spec, np.r_[0, 0, 0, 1, 0, 0, 0, 0.2, 0, 0, 0, -0.3, 0], ports=ports, n_substeps=1)
    u = np.linspace(-3, 4, 8)
    s.set([f"u_{j}" for j in range(1, 9)], u)
    wt = spec.vehicle.thruster_matrix @ u
    ref.w_thr[:] = np.concatenate([wt[3:], wt[:3]])
    for n in range(3):
        ref.evaluate()
        vA, aA, QA, pA = ref.port_motion()
        want = np.concatenate([vA[0], aA[0], QA[0], pA[0]])
        names = [f"{g}_1_{i}" for g, m in (("vA", 6), ("aA", 6), ("QA", 4), ("pA", 3)) for i in range(1, m + 1)]
        _close(s.get(names), want, ("port 1", n))
        assert s.do_step(n * H, H)
        ref.step(H)
    s = InProcessSlave(us["vehicle"])
    s.set_start_values({"fixed": 1, "p0_1": 0.5, "rpy0_3": 0.7})
    s.initialize()
    s.set([f"u_{j}" for j in range(1, 9)], u)
    for n in range(3):
        assert s.do_step(n * H, H)
    assert np.array_equal(s.get(["p_1", "p_2", "p_3", "yaw"] + [f"nu_{i}" for i in range(1, 7)]),
                          [0.5, 0, 0, 0.7] + [0.0] * 6)
    for values, expected in (({"g": np.nan}, "parameter g (environment.gravity): expected a finite number"),
                             ({"rho": -1.0}, "parameter rho (environment.fluid_density): expected a non-negative"),
                             ({"T_2_3": np.inf}, "parameter T_* (vehicle.thrusters.configuration[1][2]): expected "
                                                 "a finite number")):
        s = InProcessSlave(us["vehicle"], "vehicle")
        s.set_start_values(values)
        s.initialize()
        assert len(s.errors()) == 1 and s.errors()[0].startswith(f"vehicle at t = 0 s: {expected}"), s.errors()
    s = InProcessSlave(us["vehicle"], "vehicle")
    s.initialize()
    s.set([f"b_{k}_4" for k in range(1, 5)], [1e308] * 4)  # finite, their sum is not
    s.get(["nu_dot_1"])
    assert s.errors() == ["vehicle at t = 0 s: vehicle acceleration is not finite (diverging coupling?)"]


@pytest.mark.parametrize("case", ["stops", "unit_values"])
def test_manipulator_adapter_joint_hardware_is_the_system_files(units, case):
    """Stops, friction, armature and effort limits set as the manipulator adapter's
    parameters (q_lo_l, q_up_l, k_stop_l, c_stop_l, b_visc_l, tau_c_l, v_s_l, armature_l,
    tau_max_l) make the unit of a system file with those joint keys: the arm, driven into
    its stops, equals ArmUnit built from that file, over 8 steps (bound 1e-14 relative,
    measured 0); each stop alone (lower only, upper only) as well, and (case unit_values)
    friction and armature of exactly 1, which must switch their terms on like any other
    non-zero value. A bad value is refused naming the FMI parameter and the system-file
    field."""
    from uvmms_physics.system_file import parse_system, spec_to_dict

    spec, us = units
    hw = [{"limits": {"lower": -0.05, "upper": 0.002, "stiffness": 2.0, "damping": 0.03}},
          {"limits": {"upper": -1e-4, "stiffness": 1.5}, "friction": {"viscous": 0.3}, "armature": 0.02},
          {"limits": {"lower": 1e-4, "stiffness": 0.8, "damping": 0.01},
           "friction": {"coulomb": 0.05, "smoothing_velocity": 0.1, "viscous": 0.01}, "armature": 0.005}]
    params = {"q_lo_1": -0.05, "q_up_1": 0.002, "k_stop_1": 2.0, "c_stop_1": 0.03,
              "q_up_2": -1e-4, "k_stop_2": 1.5, "b_visc_2": 0.3, "armature_2": 0.02,
              "q_lo_3": 1e-4, "k_stop_3": 0.8, "c_stop_3": 0.01, "tau_c_3": 0.05, "v_s_3": 0.1, "b_visc_3": 0.01,
              "armature_3": 0.005, "tau_max_2": 0.7, "tau_max_3": 1e30}  # 1e30: no effort limit
    if case == "unit_values":  # values of exactly 1 (friction, armature): each still switches its term on
        hw = [{"friction": {"viscous": 1.0}, "armature": 1.0},
              {"friction": {"coulomb": 1.0, "smoothing_velocity": 0.1}, "armature": 1.0}, {"armature": 1.0}]
        params = {"b_visc_1": 1.0, "armature_1": 1.0, "tau_c_2": 1.0, "v_s_2": 0.1, "armature_2": 1.0,
                  "armature_3": 1.0, "tau_max_2": 0.7, "tau_max_3": 1e30}
    d = spec_to_dict(spec)
    for j, extra in zip(d["manipulators"][0]["joints"], hw):
        j.update(extra)
    d["manipulators"][0]["joints"][1]["effort_limit"] = 0.7
    d["manipulators"][0]["joints"][2].pop("effort_limit", None)
    ref_spec = parse_system(d, "hardware")
    ref = ArmUnit(ref_spec, 0, np.zeros(6), n_substeps=2)
    s = InProcessSlave(us["arm1"])
    s.set_start_values(params)
    s.initialize()
    tau = [0.004, -0.003, 0.002]  # joint 1 runs into its upper stop; 2 and 3 start in contact
    s.set(["tau_1", "tau_2", "tau_3"], tau)
    ref.tau[:] = tau
    for n in range(8):
        ref.evaluate()
        _close(s.get(ARM_OUT), _arm_want(ref)[0], ("hardware", n))
        assert s.do_step(n * H, H)
        ref.step(H)
    assert [j.effort_limit for j in s.slave.unit.spec_arm.joints] == [j.effort_limit for j in ref.spec_arm.joints]
    for values, expected in (
            ({"q_lo_1": 0.2, "q_up_1": 0.1, "k_stop_1": 10.0},
             "parameter q_lo_1 / q_up_1 (manipulators[0].joints[0].limits): expected lower < upper"),
            ({"q_up_2": 0.1, "k_stop_2": -1.0}, "parameter k_stop_2 (manipulators[0].joints[1].limits.stiffness)"),
            ({"tau_c_3": 0.1}, "parameter v_s_3 (manipulators[0].joints[2].friction.smoothing_velocity): missing"),
            ({"armature_1": -0.1}, "parameter armature_1 (manipulators[0].joints[0].armature)"),
            ({"tau_max_2": -1.0}, "parameter tau_max_2 (manipulators[0].joints[1].effort_limit)"),
            ({"r_ee_2": np.nan}, "parameter r_ee_* (manipulators[0].end_effector"),
            ({"g": np.nan}, "parameter g (environment.gravity): expected a finite number"),
            ({"rho": -1.0}, "parameter rho (environment.fluid_density): expected a non-negative"),
            ({"alpha_2": np.nan}, "parameter alpha_2 (manipulators[0].joints[1].dh.alpha)"),
            ({"d_1": np.inf}, "parameter d_1 (manipulators[0].joints[0].dh.d)"),
            ({"a_3": np.nan}, "parameter a_3 (manipulators[0].joints[2].dh.a)"),
            ({"theta_2": np.nan}, "parameter theta_2 (manipulators[0].joints[1].dh.theta)")):
        s = InProcessSlave(us["arm1"], "arm1")
        s.set_start_values(values)
        s.initialize()
        assert len(s.errors()) == 1 and s.errors()[0].startswith(f"arm1 at t = 0 s: {expected}"), s.errors()


def test_the_payload_adapter_is_released_at_the_masters_time(units):
    """do_step hands the master's time to the unit's step: a carried payload with
    release_time 0.025 s, stepped by 0.01 s, is still carried after the steps from 0, 0.01
    and 0.02 s and free after the step from 0.03 s (the release is decided at a step's
    start)."""
    from fmus.build import UnitSpec

    env = units[1]["vehicle"].defaults["environment"]
    body = {"mass": 0.5, "inertia": [[5e-4, 0, 0], [0, 5e-4, 0], [0, 0, 5e-4]], "center_of_gravity": [0, 0, 0],
            "shape": {"type": "sphere", "radius": 0.05, "drag_coefficient": 0.0}}
    s = InProcessSlave(UnitSpec("payload", "payload", {"environment": env, "body": body, "release_time": 0.025}))
    s.initialize()
    carried = []
    for n in range(4):
        assert s.do_step(n * H, H)
        carried.append(s.get(["carried"])[0])
    assert carried == [1.0, 1.0, 1.0, 0.0] and s.errors() == []


def test_the_first_and_last_inputs_are_checked_and_the_description_is_the_first_paragraph(units):
    """The non-finite-input check covers the first and the last input of the buffer
    (vehicle: u_1 and w_4_6_rate; manipulator: vA_1 and QA_4_rate); the FMU's description
    is the first paragraph of the adapter's docstring, its lines joined."""
    from fmus.build import slave_type

    _, us = units
    for unit, names in (("vehicle", ("u_1", "w_4_6_rate")), ("arm1", ("vA_1", "QA_4_rate"))):
        for name in names:
            s = InProcessSlave(us[unit], unit)
            s.initialize()
            s.set([name], [np.nan])
            assert not s.do_step(0.0, H)
            assert s.errors() == [f"{unit} at t = 0 s: input {name} is not finite (NaN or inf)"], s.errors()
    two = type("Two", (slave_type(us["vehicle"]),), {"__doc__": "The first\n    paragraph.\n\n    The second."})
    assert two(instance_name="v").description == "The first paragraph."
