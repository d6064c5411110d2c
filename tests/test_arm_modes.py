"""Arm control modes as types (uvmms_control/arm_modes.py) and the example mode ``hold``
(uvmms_control/hold_mode.py): a new mode is one class plus its registration, and it is
exactly the mode it is built from where it should be."""
import copy
from pathlib import Path

import numpy as np
import pytest
import yaml

from uvmms_control import ScenarioFileError, parse_scenario, run_monolithic
from uvmms_control.arm_modes import ArmMode, JointMode, arm_mode, arm_mode_names, register
from uvmms_control.hold_mode import HoldMode

ROOT = Path(__file__).resolve().parents[1]
Q0 = [0.3, -0.5, 0.8]  # rad, arm1's initial pose (away from q = 0, so that holding it takes torque)


@pytest.fixture(scope="module")
def hold_and_joint():
    """Scenario 6.5 shortened to 2 s with arm1 holding Q0, once as ``mode: hold`` and once
    as the joint mode with constant references equal to Q0 (the other arms passive)."""
    d = yaml.safe_load((ROOT / "scenarios" / "paper_6_5.yaml").read_text())
    d["system"] = str(ROOT / "systems" / "paper_uvmms.yaml")
    d["stop_time"] = 2.0
    d["initial_state"]["arms"] = {"arm1": {"q": Q0}}
    gains = d["definitions"]["arm"]["gains"]
    hold, joint = copy.deepcopy(d), copy.deepcopy(d)
    hold["arms"] = {"arm1": {"mode": "hold", "gains": gains}}
    joint["arms"] = {"arm1": {"mode": "joint", "gains": gains, "reference": {f"q{j + 1}": q for j, q in enumerate(Q0)}}}
    return parse_scenario(hold, "hold.yaml"), parse_scenario(joint, "joint.yaml")


def test_builtin_modes_registered_with_their_properties():
    assert arm_mode_names()[:3] == ["passive", "joint", "task"] and "hold" in arm_mode_names()
    assert [(arm_mode(n).controlled, arm_mode(n).task_space) for n in ("passive", "joint", "task", "hold")] == \
        [(False, False), (True, False), (True, True), (True, False)]
    with pytest.raises(ValueError, match="already registered"):
        register(HoldMode())
    with pytest.raises(ValueError, match="unknown arm mode 'dance'"):
        arm_mode("dance")
    assert "torque" in arm_mode_names() and arm_mode("torque").build_pid(None) is None  # open loop


def test_hold_equals_joint_mode_on_constant_references(hold_and_joint):
    """Monolithic: the hold arm's run is bitwise the joint-mode run with q_ref = Q0 (same
    arithmetic, so the bound is 0); co-simulation: both build the same units with the same
    data (same FMU digests), so they run the same FMUs."""
    from uvmms_cosim.scenario_run import controller_units

    hold, joint = hold_and_joint
    assert [r.value(0.0) for r in hold.arms[0].joint_reference] == Q0
    rh, rj = run_monolithic(hold), run_monolithic(joint)
    assert np.array_equal(rh.x, rj.x) and np.array_equal(rh.tau, rj.tau)
    assert np.abs(rh.tau[:, 0:3]).max() > 1e-3  # holding Q0 takes torque (measured 0.048 N m on q2): not a trivial run
    assert [(u.kind, u.name, u.digest) for u in controller_units(hold)] == \
        [(u.kind, u.name, u.digest) for u in controller_units(joint)]


def test_hold_rejects_a_reference_with_file_and_field(hold_and_joint):
    d = yaml.safe_load((ROOT / "scenarios" / "paper_6_5.yaml").read_text())
    d["system"] = str(ROOT / "systems" / "paper_uvmms.yaml")
    d["arms"] = {"arm2": {"mode": "hold", "reference": {"q1": 0, "q2": 0, "q3": 0}, "ik": {"tol": 1e-9}}}
    with pytest.raises(ScenarioFileError) as ei:
        parse_scenario(d, "bad.yaml")
    msg = str(ei.value)
    assert "bad.yaml: arms.arm2.reference: a 'hold' arm holds its initial pose" in msg
    assert "bad.yaml: arms.arm2.ik: only a 'task' arm uses inverse kinematics" in msg
    d["arms"] = {"arm2": {"mode": "grip"}}
    with pytest.raises(ScenarioFileError, match=r"arms.arm2.mode: unknown arm mode 'grip'; expected one of .*'hold'"):
        parse_scenario(d, "bad.yaml")


def test_a_mode_is_one_class_and_its_registration():
    """A mode defined here (not registered globally: the registry is restored) is read from
    a file without touching the reader: the reader asks the class for its keys."""
    import uvmms_control.arm_modes as am

    class Zero(JointMode):  # joint PID on q_ref = 0, no reference key
        name = "zero_test"
        options = ("gains",)

        def read(self, rd, am_, path, name, L):
            from uvmms_control.references import Constant
            return {"joint_reference": (Constant(0.0),) * L}

    saved = dict(am._REGISTRY)
    try:
        register(Zero())
        d = yaml.safe_load((ROOT / "scenarios" / "paper_6_5.yaml").read_text())
        d["system"] = str(ROOT / "systems" / "paper_uvmms.yaml")
        d["arms"] = {"arm3": {"mode": "zero_test"}}
        sc = parse_scenario(d, "zero.yaml")
        a = sc.arms[2]
        assert isinstance(a.control, Zero) and a.control.unit_names(a) == ["arm3_controller"]
        assert a.reference_at(1.0)[0].tolist() == [0.0, 0.0, 0.0]
    finally:
        am._REGISTRY.clear()
        am._REGISTRY.update(saved)
    assert isinstance(arm_mode("passive"), ArmMode) and "zero_test" not in arm_mode_names()


def test_no_limit_matches_the_fmus():
    from fmus.manipulator.slave import NO_LIMIT
    from uvmms_control import arm_modes

    assert arm_modes.NO_LIMIT == NO_LIMIT
