"""The unit of every input and output of our FMUs, checked from what the variable *means*
(its name, its component index in a twist or wrench, and, for joints, the system file's
joint type), not from a committed copy of the modelDescription: the generated variable
tables in docs/fmus/ are regenerated from the build, so they would follow a wrong unit.

Meaning, in the project's conventions (docs/conventions.md): twists are [omega; v]
(rad/s, m/s), spatial accelerations [rad/s2; m/s2], wrenches [n; f] (N.m, N), M_a has the
blocks [[kg.m2, kg.m], [kg.m, kg]]; Euler angles rad; positions m; quaternions 1; a
joint's position, rate, acceleration and effort are rad, rad/s, rad/s2, N.m (revolute) or
m, m/s, m/s2, N (prismatic); ``X_rate`` has the unit of X per second. A variable that no
rule below knows fails the test, so a new variable gets a meaning here too."""
import re

import pytest

from fmus.build import cached_fmu, plant_units
from uvmms_cosim.scenario_run import scenario_system
from tests.conftest import ROOT
from uvmms_control import load_scenario

pytestmark = pytest.mark.integration

PER_SECOND = {"rad": "rad/s", "m": "m/s", "rad/s": "rad/s2", "m/s": "m/s2", "N": "N/s", "N.m": "N.m/s",
              "1": "1/s", "m/s2": "m/s3", "rad/s2": "rad/s3"}
JOINT = {"q": ("rad", "m"), "qd": ("rad/s", "m/s"), "qdd": ("rad/s2", "m/s2"), "tau": ("N.m", "N")}
SIX = {  # stem -> (unit of components 1-3, unit of components 4-6)
    "twist": ("rad/s", "m/s"), "acc": ("rad/s2", "m/s2"), "wrench": ("N.m", "N")}
STEMS = {"nu": "twist", "vA": "twist", "vC": "twist", "vF": "twist", "nu_dot": "acc", "aA": "acc", "aC": "acc",
         "aF": "acc", "w": "wrench", "b": "wrench", "bC": "wrench", "bF": "wrench", "F": "wrench", "w_thr": "wrench",
         "f_ee": "wrench"}
VEHICLE_DOF = {"x": "m", "y": "m", "z": "m", "roll": "rad", "pitch": "rad", "yaw": "rad"}


def expected_unit(name: str, joint_types: list[str]) -> str:
    """The unit a variable must have from its meaning; ``joint_types`` of the unit's arm
    ('revolute'/'prismatic', joint 1 first; empty for units without joints)."""
    if name.endswith("_rate"):
        u = expected_unit(name[:-5], joint_types)
        return PER_SECOND.get(u, f"{u}/s")
    if name in ("roll", "pitch", "yaw"):
        return "rad"
    if m := re.fullmatch(r"eta_d_(dot_)?(x|y|z|roll|pitch|yaw)", name):
        u = VEHICLE_DOF[m[2]]
        return PER_SECOND[u] if m[1] else u
    if re.fullmatch(r"(p|pA|pF|pA_\d+|p_ee)_[1-3]", name):
        return "m"
    if re.fullmatch(r"\w+_(p_ee_d|e_ee)_[1-3]|\w+_ik_residual", name):
        return "m"  # end-effector reference, error and IK miss (position)
    if re.fullmatch(r"\w+_(rpy_ee_d|e_ee_rot)_[1-3]|\w+_ik_residual_rot", name):
        return "rad"  # ...and orientation
    if re.fullmatch(r"(pC_\d+)_[1-3]", name):
        return "m"  # a port frame's origin (refined approach, payload)
    if re.fullmatch(r"(Q|QA|QF|QA_\d+|Q_ee|QC_\d+)_[1-4]", name):
        return "1"
    if re.fullmatch(r"(u|f)_\d+", name):
        return "N"  # thruster force: demanded (u_j) or produced (the thruster unit's f_j)
    if re.fullmatch(r"cmd_\d+", name):
        return "1"  # normalised thruster command
    if m := re.fullmatch(r"alloc_residual_(F|M)[xyz]", name):
        return "N" if m[1] == "F" else "N.m"
    if re.fullmatch(r"v_f(_\d+)?_[1-3]", name):
        return "m/s"  # the fluid at a body's CoB (vehicle; link l: v_f_<l>_i)
    if re.fullmatch(r"a_f(_\d+)?_[1-3]", name):
        return "m/s2"
    if re.fullmatch(r"p_b(_\d+)?_[1-3]", name):
        return "m"  # a body's CoB in the world
    if name in ("carried", "release"):
        return "1"  # the payload's state flag and release command
    if m := re.fullmatch(r"impulse_([1-6])", name):
        return "N.m.s" if int(m[1]) <= 3 else "N.s"  # the pick-up's momentum jump [angular; linear]
    if re.fullmatch(r"F_c_[1-3]|fn_c", name):
        return "N"  # the seabed's force on a free payload, and its normal forces' sum
    if m := re.fullmatch(r"Ma(?:C|F)?(?:_\d+)?_([1-6])([1-6])", name):
        i, j = int(m[1]), int(m[2])
        return "kg.m2" if i <= 3 and j <= 3 else "kg" if i > 3 and j > 3 else "kg.m"
    if m := re.fullmatch(r"(nu_dot|nu|vA|vC|vF|aA|aC|aF|w_thr|f_ee|w|bC|bF|b|F)(_\d+)?_([1-6])", name):
        lo, hi = SIX[STEMS[m[1]]]
        return lo if int(m[3]) <= 3 else hi
    # joints: measured (q_l, qd_l, qdd_l, tau_l), references (q_d_l, qd_d_l, ARM_q_d_l, ARM_qd_d_l)
    if m := re.fullmatch(r"(?:\w+_)?(q|qd|qdd|tau)(_d)?_(\d+)", name):
        return JOINT[m[1]][joint_types[int(m[3]) - 1] == "prismatic"]
    raise AssertionError(f"no meaning known for FMU variable {name!r}: add a rule to expected_unit")


def _joint_types(scenario, unit_name: str) -> dict[str, list[str]]:
    """Joint types of the arm a unit belongs to (by unit name: ARM, ARM_controller), or,
    for the references unit, of every arm by name."""
    m = scenario.model
    types = {}
    for k, arm in enumerate(m.arm_names):
        sl = m.arm_slice(k)
        types[arm] = ["prismatic" if m.jtype[1 + i] == 1 else "revolute" for i in range(sl.start, sl.stop)]
    return types


def _check(fmu, types_of_name) -> list[str]:
    from fmpy import read_model_description

    bad = []
    for v in read_model_description(str(fmu)).modelVariables:
        if v.causality not in ("input", "output"):
            continue
        want = expected_unit(v.name, types_of_name(v.name))
        if (v.unit or "1") != want:
            bad.append(f"{fmu.name}: {v.name} has unit {v.unit!r}, its meaning says {want!r}")
    return bad


def _scenario_problems(path, **kw) -> list[str]:
    sc = load_scenario(path)
    types = _joint_types(sc, "")
    bad = []
    for unit, fmu in scenario_system(sc, **kw).units.items():
        arm = next((a for a in types if unit in (a, f"{a}_controller")), None)
        link = re.fullmatch(r"(\w+)_link(\d+)", unit)

        def of(name, arm=arm, link=link):
            if arm is not None:
                return types[arm]
            if link is not None and link[1] in types:
                return [types[link[1]][int(link[2]) - 1]]
            owner = next((a for a in types if name.startswith(f"{a}_q")), None)
            return types[owner] if owner else []

        bad += _check(fmu, of)
    return bad


@pytest.mark.parametrize("path", ["scenarios/paper_6_5.yaml", "scenarios/paper_6_6.yaml",
                                  "scenarios/bluerov2_station_keeping.yaml", "scenarios/bluerov2_t200_steps.yaml",
                                  "tests/data/waypoints_6joint.yaml", "scenarios/payload_release.yaml"])
def test_every_input_and_output_has_the_unit_its_meaning_says(path):
    """Every kind of unit we build: the paper's, a task-space arm, a Fossen vehicle with a
    current, T200 thrusters, a pose-tracking 6-joint arm with gravity feed-forward."""
    assert _scenario_problems(ROOT / path) == []


def test_link_units_of_the_refined_approach():
    """The refined approach's link units (ports with M_a and b of the next link, the joint
    wrench exchanged with the parent)."""
    assert _scenario_problems(ROOT / "scenarios" / "paper_6_5.yaml", approach="refined") == []


def test_prismatic_joint_variables_are_in_metres_and_newtons(tmp_path):
    """An arm with a revolute and a prismatic joint: q_2 m, qd_2 m/s, tau_2 N, while
    joint 1 stays in rad and N.m."""
    import yaml

    link = {"mass": 1.0, "inertia": [0.002, 0.004, 0.004], "center_of_gravity": [0.1, 0, 0], "volume": 0.0005}
    sysd = {"format": "uvmms-system/1", "name": "prismatic_units", "environment": {"gravity": 9.81},
            "vehicle": {"body": {"mass": 10.0, "inertia": [0.2, 0.3, 0.3], "center_of_gravity": [0, 0, 0],
                                 "volume": 0.01}},
            "manipulators": [{"name": "boom", "end_effector": [0.1, 0, 0],
                              "joints": [{"type": "revolute", "link": link},
                                         {"type": "prismatic", "dh": {"alpha": "pi/2"}, "link": link}]}]}
    path = tmp_path / "prismatic_units.yaml"
    path.write_text(yaml.safe_dump(sysd))
    arm = next(u for u in plant_units(path) if u.name == "boom")
    fmu = cached_fmu(arm)
    assert _check(fmu, lambda name: ["revolute", "prismatic"]) == []
    from fmpy import read_model_description

    units = {v.name: v.unit for v in read_model_description(str(fmu)).modelVariables}
    assert (units["q_2"], units["qd_2"], units["tau_2"], units["q_1"]) == ("m", "m/s", "N", "rad")


def test_the_rules_reject_a_wrong_unit():
    """The check can fail: the roll output in degrees, a force component in N.m."""
    assert expected_unit("roll", []) == "rad" and expected_unit("w_thr_4", []) == "N"
    assert expected_unit("Ma_14", []) == "kg.m" and expected_unit("vA_1_3_rate", []) == "rad/s2"
    with pytest.raises(AssertionError, match="no meaning known"):
        expected_unit("mystery_1", [])
