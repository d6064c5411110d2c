"""The per-body flow ports of the plant FMUs (docs/hydrodynamics.md, "The flow at each
body"), loaded with the real fmpy: an arm FMU whose links each get a flow of their own
(v_f_<l>_i, a_f_<l>_i, accelerating, different per link) reproduces the library's arm unit
given the same (L, 3) flow, and its p_b_<l>_i outputs are the unit's link CoBs; the
vehicle FMU's p_b_i is its CoB. Bound as tests/test_fmu_units.py (1e-14 relative: the
same kernels on the same numbers; measured equal)."""
import numpy as np
import pytest

import uvmms_physics as up
from orchestrator.fmu import FmuInstance
from tests.conftest import PAPER_SYSTEM
from tests.test_fmu_units import _base_motion, start_arm3
from uvmms_physics import spatial
from uvmms_physics.units import ArmUnit, VehicleUnit

pytestmark = pytest.mark.integration
TOL = 1e-14


def _link_flow(t):
    """(3, 3) velocity and acceleration per link l (row l - 1), world: each link its own."""
    a = np.array([[0.03, 0.0, -0.01], [-0.02, 0.04, 0.0], [0.01, 0.01, 0.05]])
    v0 = np.array([[0.1, 0.0, 0.0], [0.0, -0.2, 0.05], [0.3, 0.1, -0.1]])
    return v0 + a * t, a


def test_arm_fmu_takes_a_flow_per_link_and_gives_each_links_cob(paper_fmus):
    spec = up.load_system_file(PAPER_SYSTEM)
    x0 = np.array([0.1, -0.3, 0.4, 0.5, 0.0, -0.2])
    ref = ArmUnit(spec, "arm3", x0, n_substeps=5)
    fmu = FmuInstance("arm3", paper_fmus["arm3"])
    try:
        inp = start_arm3(fmu, {"q0_1": 0.1, "q0_2": -0.3, "q0_3": 0.4, "qd0_1": 0.5, "qd0_3": -0.2}, 0.5)
        fl = fmu.transfer([f"{f}_{l}_{i}" for f in ("v_f", "a_f") for l in (1, 2, 3) for i in (1, 2, 3)])
        out = fmu.transfer([f"qdd_{l}" for l in (1, 2, 3)] + [f"b_{i}" for i in range(1, 7)])
        pb = fmu.transfer([f"p_b_{l}_{i}" for l in (1, 2, 3) for i in (1, 2, 3)])
        H, pA = 0.01, np.array([0.2, -0.1, 3.0])
        ref.pA[:] = pA
        tp = fmu.transfer(["pA_1", "pA_2", "pA_3"])
        tp.values[:] = pA
        fmu.set(tp)
        for n in range(50):
            t = n * H
            vA, aA, QA = _base_motion(t)
            v_f, a_f = _link_flow(t)
            inp.values[:] = np.concatenate([vA, aA, QA, [0.01, 0.05, -0.02]])
            fmu.set(inp)
            fl.values[:] = np.concatenate([v_f.ravel(), a_f.ravel()])
            fmu.set(fl)
            ref.vA[:], ref.aA[:], ref.QA[:], ref.tau[:] = vA, aA, QA, [0.01, 0.05, -0.02]
            ref.v_f[:], ref.a_f[:] = v_f, a_f
            ref.evaluate()
            want = np.concatenate([ref.qdd, ref.b])
            assert np.max(np.abs(fmu.get(out) - want)) <= TOL * max(1.0, np.max(np.abs(want))), n
            assert np.max(np.abs(fmu.get(pb) - ref.cob_positions().ravel())) <= TOL * 10, n  # m, |p| ~ 3
            fmu.do_step(t, H)
            ref.step(H)
        # the per-link flow matters: the same run with link 3's flow given to every link differs
        other = ArmUnit(spec, "arm3", x0, n_substeps=5)
        other.vA[:], other.aA[:], other.QA[:], other.tau[:], other.pA[:] = vA, aA, QA, ref.tau, pA
        other.x[:] = ref.x
        other.v_f[:], other.a_f[:] = v_f[2], a_f[2]
        other.evaluate()
        ref.evaluate()
        assert np.max(np.abs(other.b - ref.b)) > 1e-3
    finally:
        fmu.close()


def test_vehicle_fmu_gives_its_cob(paper_fmus):
    spec = up.load_system_file(PAPER_SYSTEM)
    fmu = FmuInstance("vehicle", paper_fmus["vehicle"])
    try:
        fmu.set_start_values({"p0_1": 1.0, "p0_2": -2.0, "p0_3": 4.0, "rpy0_1": 0.3, "rpy0_2": -0.2, "rpy0_3": 1.1})
        fmu.setup(0.0, 1.0)
        fmu.enter_init()
        fmu.exit_init()
        x = np.concatenate([[1.0, -2.0, 4.0], spatial.quat_from_rpy(0.3, -0.2, 1.1), np.zeros(6)])
        ref = VehicleUnit(spec, x)
        got = fmu.get(fmu.transfer(["p_b_1", "p_b_2", "p_b_3"]))
        assert np.max(np.abs(got - ref.cob_position())) <= TOL * 10
        assert np.max(np.abs(got - x[:3])) > 1e-3  # the paper vehicle's CoB is not its origin
    finally:
        fmu.close()
