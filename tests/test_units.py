"""The intermediate approach's units coupled exactly reproduce the monolithic dynamics.

At any state, evaluating the arms (M_a, b), then the vehicle (nu_dot, aA), then the arms
(qdd) is the articulated-body algorithm split at A_k: identical to the whole-system
forward dynamics to rounding: measured worst 2.8e-15 relative (the base wrenches; nu_dot
8.2e-16, qdd 1.8e-15) over 40 states; bound 3e-14 relative, 10x.
"""
REL = 3e-14
import numpy as np
import pytest

import uvmms_physics as up
from random_systems import random_model, random_state
from uvmms_physics import spatial
from uvmms_physics.units import ArmUnit, LinkUnit, VehicleUnit


def _rel(a, b):
    return np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300)


def _exchange(veh, arms):
    """One Gauss-Seidel sweep through the (acyclic) feedthrough: vehicle motion -> arms
    (M_a, b) -> vehicle (nu_dot, aA) -> arms (qdd)."""
    veh.evaluate()
    vA, _, QA, pA = veh.port_motion()
    for k, arm in enumerate(arms):
        arm.vA[:], arm.QA[:], arm.pA[:] = vA[k], QA[k], pA[k]
        arm.evaluate()
        veh.Ma[k], veh.b[k] = arm.Ma, arm.b
    veh.evaluate()
    _, aA, _, _ = veh.port_motion()
    for k, arm in enumerate(arms):
        arm.aA[:] = aA[k]
        arm.evaluate()


@pytest.mark.parametrize("K,fossen", [(1, False), (2, False), (4, False), (2, True)])
def test_units_reproduce_whole_system_forward_dynamics(K, fossen):
    """fossen: Fossen hydrodynamics on every body (anisotropic M_A, a current)."""
    rng = np.random.default_rng(40 + K)
    spec, model, data = random_model(rng, K, fossen=fossen)
    for _ in range(10):
        s = random_state(rng, model)
        veh = VehicleUnit(spec, np.concatenate([s["p"], s["Q"], s["nu"]]))
        veh.w_thr[:] = s["w_thr"]
        arms = []
        for k in range(K):
            sl = model.arm_slice(k)
            arm = ArmUnit(spec, k, np.concatenate([s["q"][sl], s["qd"][sl]]))
            arm.tau[:] = s["tau"][sl]
            arm.f_ee[:] = s["f_ee"][k]
            arms.append(arm)
        _exchange(veh, arms)
        a0, qdd = up.forward_dynamics(model, data, s["p"], s["Q"], s["nu"], s["q"], s["qd"], s["tau"], s["w_thr"],
                                      s["f_ee"])
        assert _rel(veh.nu_dot, a0) < REL
        assert _rel(np.concatenate([a.qdd for a in arms]), qdd) < REL
        for k, arm in enumerate(arms):
            assert _rel(arm.base_wrench(), data.wA[k]) < REL


def test_vehicle_outputs_in_one_call_equal_numpy():
    """VehicleUnit.outputs() (one compiled call) against rpy() and port_motion() (numpy)
    at random states: the same formulas in another summation order, so equal to rounding
    (measured 6e-17; bound 1e-14)."""
    from tests.conftest import PAPER_SYSTEM

    u = VehicleUnit(up.load_system_file(PAPER_SYSTEM))
    rng = np.random.default_rng(3)
    for _ in range(20):
        Q = rng.normal(size=4)
        u.x[:] = np.concatenate([rng.normal(size=3), Q / np.linalg.norm(Q), rng.normal(size=6)])
        u.nu_dot[:] = rng.normal(size=6)
        got = u.outputs()
        want = (u.rpy(),) + u.port_motion()
        for g, w in zip(got, want):
            assert g.shape == w.shape
            assert np.max(np.abs(g - w)) < 1e-14


def test_arm_outputs_in_one_call_equal_the_unit_methods():
    """ArmUnit.evaluate_outputs (evaluation and outputs in one compiled call, as the FMU
    adapter uses it) writes q, qd, qdd, M_a's upper triangle, b and the reaction w that
    evaluate() and the unit's attributes give; forward_outputs after a change of aA alone
    those of evaluate_forward(). The same arithmetic except w's sum order (M_a aA + b
    against numpy's matrix product), so equal to rounding: measured 0 for every output
    but w (4.7e-18 relative); bound 1e-14 relative. Bad QA and a non-finite result are
    reported as status codes."""
    from tests.conftest import PAPER_SYSTEM
    from uvmms_physics import unit_kernels as uk

    spec = up.load_system_file(PAPER_SYSTEM)
    rng = np.random.default_rng(5)
    iu = np.array([i for i in range(6) for j in range(i, 6)], dtype=np.int64)
    ju = np.array([j for i in range(6) for j in range(i, 6)], dtype=np.int64)
    u = ArmUnit(spec, 1, rng.normal(size=6))
    L = u.L
    out = np.full(3 * L + 21 + 12, np.nan)
    for _ in range(10):
        Q = rng.normal(size=4)
        u.vA[:], u.aA[:], u.QA[:], u.pA[:] = rng.normal(size=6), rng.normal(size=6), Q / np.linalg.norm(Q), \
            rng.normal(size=3)
        u.tau[:], u.f_ee[:], u.x[:] = rng.normal(size=L), rng.normal(size=6), rng.normal(size=2 * L)
        assert u.evaluate_outputs(out, iu, ju) == uk.ARM_OK
        got = out.copy()
        u.evaluate()
        want = np.concatenate([u.q, u.qd, u.qdd, u.Ma[iu, ju], u.b, u.reaction()])
        assert _rel(got, want) < 1e-14
        assert np.array_equal(got[:-6], want[:-6])
        u.aA[:] = rng.normal(size=6)  # aA alone: the forward pass
        assert u.forward_outputs(out, iu, ju)
        u.evaluate_forward()
        assert _rel(out, np.concatenate([u.q, u.qd, u.qdd, u.Ma[iu, ju], u.b, u.reaction()])) < 1e-14
    u.QA[:] = 0.0
    assert u.evaluate_outputs(out, iu, ju) == uk.ARM_BAD_QA
    u.QA[:] = [1.0, 0, 0, 0]
    u.tau[0] = np.nan
    assert u.evaluate_outputs(out, iu, ju) == uk.ARM_NOT_FINITE


def test_vehicle_outputs_into_a_buffer_equal_the_unit_methods():
    """VehicleUnit.evaluate_outputs writes p, Q, nu, rpy, nu_dot, w_thr and each port's
    vA, aA, QA, pA at the offsets given, the values evaluate() and outputs() give
    (the same compiled arithmetic: equal exactly); a non-finite input fails as evaluate() does."""
    from tests.conftest import PAPER_SYSTEM

    u = VehicleUnit(up.load_system_file(PAPER_SYSTEM))
    rng = np.random.default_rng(6)
    K = u.K
    sizes = [3, 4, 6, 3, 6, 6] + [6, 6, 4, 3] * K
    pos = np.cumsum([2] + [n + 1 for n in sizes[:-1]]).astype(np.int64)  # a gap after each group
    out = np.zeros(int(pos[-1]) + sizes[-1] + 2)
    Q = rng.normal(size=4)
    u.x[:] = np.concatenate([rng.normal(size=3), Q / np.linalg.norm(Q), rng.normal(size=6)])
    u.w_thr[:] = rng.normal(size=6)
    u.Ma[:] = np.eye(6) * 3.0
    u.b[:] = rng.normal(size=(K, 6))
    assert u.evaluate_outputs(out, pos)
    got = [out[p:p + n].copy() for p, n in zip(pos, sizes)]
    u.evaluate()
    rpy, vA, aA, QA, pA = u.outputs()
    want = [u.x[0:3], u.x[3:7], u.x[7:13], rpy, u.nu_dot, u.w_thr]
    for k in range(K):
        want += [vA[k], aA[k], QA[k], pA[k]]
    for g, w in zip(got, want):
        assert np.array_equal(g, w)
    gaps = np.setdiff1d(np.arange(out.size), np.concatenate([np.arange(p, p + n) for p, n in zip(pos, sizes)]))
    assert not out[gaps].any()  # nothing written outside the groups
    u.w_thr[0] = np.nan
    for call in (u.evaluate, lambda: u.evaluate_outputs(out, pos)):
        with pytest.raises(np.linalg.LinAlgError):
            call()


@pytest.mark.parametrize("coupling", ["articulated", "wrench"])
def test_vehicle_step_is_rk4_of_its_derivative_with_inputs_linear_in_time(coupling):
    """VehicleUnit.step(H) (one substep) is the classical RK4 step (quaternion renormalised
    after it) of the derivative evaluate() gives, with every coupling input and the fluid
    velocity linear over the step (value + rate s; s the time into the step, RK4 nodes 0,
    H/2, H/2, H), in the coupling the unit was built with. The reference is written here in
    numpy from evaluate() at the four stage points, the same operations in the same order:
    measured 0; bound 1e-14 relative (rounding only: a wrong node, rate or coupling moves
    the state by more than 1e-4 here)."""
    from tests.conftest import PAPER_SYSTEM

    spec = up.load_system_file(PAPER_SYSTEM)
    rng = np.random.default_rng(11)
    Q = rng.normal(size=4)
    x0 = np.concatenate([rng.normal(size=3), Q / np.linalg.norm(Q), rng.normal(size=6) * 0.3])
    u = VehicleUnit(spec, x0, coupling=coupling, n_substeps=1)
    K, H = u.K, 0.05
    A = rng.normal(size=(K, 6, 6))
    Ma0 = np.einsum("kij,klj->kil", A, A) + 2.0 * np.eye(6)
    A = rng.normal(size=(K, 6, 6)) * 0.1
    Ma_rate = A + A.transpose(0, 2, 1)
    b0, b_rate, w0, w_rate = (rng.normal(size=(K, 6)) for _ in range(4))
    v_f0, a_f = rng.normal(size=3) * 0.2, rng.normal(size=3) * 0.1
    u.w_thr[:] = rng.normal(size=6)

    def slope(x, s):
        u.x[:] = x
        u.Ma[:], u.b[:], u.w[:] = Ma0 + Ma_rate * s, b0 + b_rate * s, w0 + w_rate * s
        u.v_f[:] = v_f0 + a_f * s
        u.a_f[:] = a_f
        u.evaluate()
        return u._xdot.copy()

    k1 = slope(x0, 0.0)
    k2 = slope(x0 + H / 2 * k1, H / 2)
    k3 = slope(x0 + H / 2 * k2, H / 2)
    k4 = slope(x0 + H * k3, H)
    want = x0 + H / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    want[3:7] /= np.linalg.norm(want[3:7])
    u.x[:], u.Ma[:], u.b[:], u.w[:], u.v_f[:] = x0, Ma0, b0, w0, v_f0
    u.Ma_rate[:], u.b_rate[:], u.w_rate[:] = Ma_rate, b_rate, w_rate
    u.step(H)
    assert _rel(u.x, want) < 1e-14, _rel(u.x, want)
    assert np.max(np.abs(u.x - x0)) > 1e-3  # the step moved the state: the comparison means something


def test_units_defaults_rest_at_identity_one_substep_first_arm_first_link():
    """The documented defaults: a vehicle without x0 is at rest at the origin with the
    identity attitude; every unit takes one RK4 step per communication step unless told
    (the result equals n_substeps=1 exactly and differs from 2); an arm unit without an
    arm is the first, at rest, on a base at the identity attitude, and takes an integer start
    state as floats; a link unit without arm and link is the first link of the first arm,
    and only the last link of an arm keeps its end effector and has no port below it."""
    from tests.conftest import PAPER_SYSTEM

    spec = up.load_system_file(PAPER_SYSTEM)
    veh = VehicleUnit(spec)
    assert np.array_equal(veh.x, np.r_[0, 0, 0, 1, 0, 0, 0, np.zeros(6)])
    assert np.array_equal(veh.R, np.eye(3))
    H = 0.1
    x0 = np.r_[0.1, 0, 0.2, spatial.quat_from_rpy(0.3, -0.2, 0.5), 0.2, -0.1, 0.3, 0.4, 0.1, -0.2]
    runs = {}
    for n in (None, 1, 2):
        v = VehicleUnit(spec, x0) if n is None else VehicleUnit(spec, x0, n_substeps=n)
        v.w_thr[:] = [1.0, -2.0, 3.0, 0.5, 0.2, -0.1]
        v.step(H)
        runs[n] = v.x.copy()
    assert np.array_equal(runs[None], runs[1]) and not np.array_equal(runs[1], runs[2])
    xa = np.r_[0.3, -0.4, 0.2, 0.5, -0.3, 0.1]
    runs = {}
    for n in (None, 1, 2):
        a = ArmUnit(spec, 0, xa) if n is None else ArmUnit(spec, 0, xa, n_substeps=n)
        a.tau[:] = [0.1, -0.2, 0.3]
        a.step(H)
        runs[n] = a.x.copy()
    assert np.array_equal(runs[None], runs[1]) and not np.array_equal(runs[1], runs[2])
    arm = ArmUnit(spec)  # the first arm, at rest, its base at the identity attitude
    assert arm.spec_arm.name == spec.arms[0].name and np.array_equal(arm.x, np.zeros(2 * arm.L))
    assert np.array_equal(arm.QA, [1.0, 0.0, 0.0, 0.0])
    whole = ArmUnit(spec, 0, [0, 1, 0, 0, 0, 0])  # an integer start state is taken as floats
    whole.tau[:] = [0.1, -0.2, 0.3]
    whole.step(H)
    floats = ArmUnit(spec, 0, [0.0, 1.0, 0.0, 0.0, 0.0, 0.0])
    floats.tau[:] = [0.1, -0.2, 0.3]
    floats.step(H)
    assert whole.x.dtype == float and np.array_equal(whole.x, floats.x)
    L = len(spec.arms[0].joints)  # only the last link keeps the end effector and has no port
    for k in range(L):
        lu = LinkUnit(spec, 0, k)
        last = k == L - 1
        assert np.array_equal(lu.model.r_ee[0], spec.arms[0].end_effector if last else np.zeros(3)), k
        assert lu.P == (0 if last else 1), k
    link = LinkUnit(spec)
    first = LinkUnit(spec, 0, 0)
    assert link.spec_arm.name == first.spec_arm.name == f"{spec.arms[0].name}_link1"
    runs = {}
    for n in (None, 1, 2):
        lu = LinkUnit(spec, 0, 1, [0.3, -0.2]) if n is None else LinkUnit(spec, 0, 1, [0.3, -0.2], n_substeps=n)
        lu.tau[:] = [0.2]
        lu.step(H)
        runs[n] = lu.x.copy()
    assert np.array_equal(runs[None], runs[1]) and not np.array_equal(runs[1], runs[2])


def test_arm_end_effector_is_the_whole_systems():
    """ArmUnit.end_effector() at the pose of its base (vA, QA, pA from the vehicle) equals
    the end-effector frame of the whole-system forward kinematics
    (payload.end_effector_frame, eqs. 15, 18): the same frames through two codes, measured
    4.4e-16 m and 6.9e-16 in the rotation's entries over 20 arm poses; bound 5e-15 both."""
    from tests.conftest import PAPER_SYSTEM
    from uvmms_physics.payload import end_effector_frame

    model = up.build_model(up.load_system_file(PAPER_SYSTEM))
    for x, k, arm in _arms_on_random_vehicle_states(seed=21, n=5):
        p_ee, R_ee = arm.end_effector()
        want = end_effector_frame(model, x, k)
        assert np.max(np.abs(p_ee - want[:3])) < 5e-15
        assert np.max(np.abs(R_ee - spatial.quat_to_rot(want[3:7]))) < 5e-15


def _arms_on_random_vehicle_states(seed: int, n: int, port_rpy=None):
    """(x, k, arm) for n random whole-system states x of the paper system and each arm k:
    an ArmUnit at x's joints, its base moved as the VehicleUnit at x moves port k (vA, QA,
    pA), evaluated; with port_rpy, a port frame on its last link at the end effector."""
    from tests.conftest import PAPER_SYSTEM

    spec = up.load_system_file(PAPER_SYSTEM)
    model = up.build_model(spec)
    rng = np.random.default_rng(seed)
    for _ in range(n):
        Q = rng.normal(size=4)
        x = np.concatenate([rng.normal(size=3), Q / np.linalg.norm(Q), rng.normal(size=6),
                            rng.normal(size=model.nq), rng.normal(size=model.nq)])
        vA, _, QA, pA = VehicleUnit(spec, x[:13]).port_motion()
        for k in range(model.n_arms):
            sl = model.arm_slice(k)
            ports = () if port_rpy is None else [(len(spec.arms[k].joints), spec.arms[k].end_effector, port_rpy)]
            arm = ArmUnit(spec, k, np.r_[x[13:][sl], x[13 + model.nq:][sl]], ports=ports)
            arm.vA[:], arm.QA[:], arm.pA[:] = vA[k], QA[k], pA[k]
            arm.evaluate()
            yield x, k, arm


def test_a_vehicle_state_that_stops_being_finite_is_reported():
    """A state that is not finite after a step is an error saying so (the adapter logs it
    with the unit's name and the time), not carried on."""
    from tests.conftest import PAPER_SYSTEM

    veh = VehicleUnit(up.load_system_file(PAPER_SYSTEM))
    veh.x[0] = np.inf  # the position: the derivative stays finite, the state does not
    with pytest.raises(FloatingPointError, match=r"^vehicle state is not finite$"):
        veh.step(0.01)


def test_a_port_off_the_last_link_frame_moves_with_the_end_effector():
    """A port frame C on the last link at the end-effector point, turned by rpy: its
    origin, attitude and twist (ArmUnit.port_motion) are those of the whole-system
    end-effector frame (payload.end_effector_frame: forward kinematics, eqs. 15, 18, 22-24)
    composed with the turn: p_C = p_ee, R_C = R_ee R(rpy), v_C = diag(R^T, R^T) v_ee. Two
    codes for one frame: measured 4.4e-16 (origin, twist) and 1.4e-15 (rotation entries);
    bound 5e-15."""
    from tests.conftest import PAPER_SYSTEM
    from uvmms_physics.payload import end_effector_frame

    model = up.build_model(up.load_system_file(PAPER_SYSTEM))
    rpy = np.array([0.3, -0.5, 1.1])
    Rt = spatial.rot_from_rpy(*rpy)
    for x, k, arm in _arms_on_random_vehicle_states(seed=23, n=4, port_rpy=rpy):
        vC, _, QC, pC = arm.port_motion()
        ee = end_effector_frame(model, x, k)
        assert np.max(np.abs(pC[0] - ee[:3])) < 5e-15
        assert np.max(np.abs(spatial.quat_to_rot(QC[0]) - spatial.quat_to_rot(ee[3:7]) @ Rt)) < 5e-15
        assert np.max(np.abs(vC[0] - np.r_[Rt.T @ ee[7:10], Rt.T @ ee[10:13]])) < 5e-15
