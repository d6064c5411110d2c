"""Bad contact spheres on arm links (system file ``manipulators[k].contacts``,
uvmms_physics/link_contacts.py) and the checks around them: each one line naming the
file, the field and what was expected; validate's warning for a link the integration
step cannot hold; the manipulator unit's own check of its contact parameters."""
from __future__ import annotations

import copy
import math

import pytest
import yaml

from tests.test_link_contact import PRESSED, _scenario
from uvmms_physics.system_file import SystemFileError, parse_system

CYLINDER = {"type": "cylinder", "radius": 0.02, "length": 0.15, "axis": "x", "center": [0.075, 0, 0]}


def _system(contacts, shape=CYLINDER):
    d = copy.deepcopy(PRESSED)
    link = d["manipulators"][0]["joints"][0]["link"]
    if shape is None:
        link.pop("shape")
        link["volume"] = 1e-4
    else:
        link["shape"] = shape
    d["manipulators"][0]["contacts"] = contacts
    return d


CASES = [
    ([{"link": 2}], "manipulators[0].contacts[0].link", "unknown link 2: expected a link number 1..1"),
    ([{"link": 0}], "manipulators[0].contacts[0].link", "unknown link 0"),
    ([{"link": True}], "manipulators[0].contacts[0].link", "unknown link True"),
    ([{"link": "link1"}], "manipulators[0].contacts[0].link", "unknown link 'link1'"),
    ([{"position": [0, 0, 0]}], "manipulators[0].contacts[0].link", "missing required key"),
    ([{"link": 1, "colour": "red"}], "manipulators[0].contacts[0].colour", "unknown key"),
    (["link1"], "manipulators[0].contacts[0]", "expected a mapping"),
    ([], "manipulators[0].contacts", "expected a list of contact spheres"),
    ({"link": 1}, "manipulators[0].contacts", "expected a list of contact spheres"),
    ([{"link": 1, "position": [0.3, 0, 0], "radius": 0.01}], "manipulators[0].contacts[0].position",
     "inside no body: outside link 1's shape"),
    ([{"link": 1, "position": [0.075, 0.03, 0], "radius": 0.0}], "manipulators[0].contacts[0].position",
     "inside no body"),  # beyond the cylinder's radius
    ([{"link": 1, "position": [0.1, 0, 0], "radius": -0.01}], "manipulators[0].contacts[0].radius",
     "expected a non-negative number"),
    ([{"link": 1, "position": [0.1, 0, 0], "radius": "big"}], "manipulators[0].contacts[0].radius",
     "expected a number"),
    ([{"link": 1, "position": [0.1, 0], "radius": 0.01}], "manipulators[0].contacts[0].position",
     "expected a list of 3 numbers"),
    ([{"link": 1, "position": [0.1, 0, "x"]}], "manipulators[0].contacts[0].position[2]", "expected a number"),
    ([{"link": 1, "radius": 0.01}], "manipulators[0].contacts[0].position", "a radius needs its sphere's centre"),
]


@pytest.mark.parametrize("contacts,field,msg", CASES)
def test_bad_contact_spheres_name_the_file_and_the_field(contacts, field, msg):
    with pytest.raises(SystemFileError) as exc:
        parse_system(_system(contacts), "arm.yaml")
    text = str(exc.value)
    assert f"arm.yaml: {field}: " in text and msg in text, text
    assert len([ln for ln in text.splitlines() if ln.strip()]) == 1, text


def test_a_link_without_a_shape_needs_the_spheres_given():
    with pytest.raises(SystemFileError) as exc:
        parse_system(_system([{"link": 1}], shape=None), "arm.yaml")
    assert "arm.yaml: manipulators[0].contacts[0].position: missing: link 1 has no shape" in str(exc.value)
    spec = parse_system(_system([{"link": 1, "position": [5.0, 0, 0], "radius": 0.1}], shape=None), "arm.yaml")
    assert spec.arms[0].contacts.points.tolist() == [[5.0, 0, 0]]  # no volume to check a centre against


def test_the_seabed_above_a_contact_sphere_at_the_start_is_an_error(tmp_path):
    from uvmms_control import ScenarioFileError

    with pytest.raises(ScenarioFileError) as exc:
        _scenario(tmp_path, "deep", PRESSED, {
            "stop_time": 0.1, "initial_state": {"vehicle": {"position": [0, 0, 10.0]}, "arms": {"arm": {"q": [0.2]}}},
            "arms": {"arm": {"mode": "torque", "reference": {"tau1": 0.0}}},
            "seabed": {"depth": 10.25, "contact": {"stiffness": 1e4, "damping": 200.0}}})
    text = str(exc.value)
    assert "deep.yaml: seabed.depth: the seabed is above arm arm's start: its contact sphere 1 (link 1) is 0.1 m " \
           "below the bottom" in text, text


def test_validate_warns_of_a_link_the_integration_step_cannot_hold(tmp_path):
    """A held spring-damper on m: c h < 2 m (about) besides k h < 2 c; 2 kg, c = 500 N s/m
    at h = 10 ms: c h / m = 2.5."""
    from uvmms_environment.step_checks import step_findings

    body = {"stop_time": 0.1, "initial_state": {"vehicle": {"position": [0, 0, 10.0]}, "arms": {"arm": {"q": [0.1]}}},
            "arms": {"arm": {"mode": "torque", "reference": {"tau1": 0.0}}},
            "seabed": {"depth": 10.25, "contact": {"stiffness": 1e4, "damping": 500.0}}}
    found = step_findings(_scenario(tmp_path, "coarse", PRESSED, {**body, "integration_step": 0.01}))
    links = [f for f in found if "link 1" in f[2]]
    assert len(links) == 1 and links[0][:2] == ("warning", "seabed.contact.stiffness"), found
    assert "arm arm's link 1 (2 kg) at the integration step 0.01 s" in links[0][2]
    assert not [f for f in step_findings(_scenario(tmp_path, "fine", PRESSED, body)) if "link 1" in f[2]]


@pytest.mark.parametrize("name,value,what", [("stiffness", -1.0, "positive"), ("damping", -2.0, "non-negative"),
                                             ("friction", -0.1, "non-negative"), ("slip_velocity", 0.0, "positive"),
                                             ("friction", math.nan, "non-negative")])
def test_the_manipulator_unit_refuses_bad_contact_parameters(name, value, what):
    """The manipulator FMU's parameters seabed_* (set by a master or a user) are checked
    when it initialises (fmus/environment/seabed.py, seabed_from_params): UnitError naming
    the parameter."""
    import numpy as np

    from fmus.common.slave import UnitError
    from fmus.environment.seabed import seabed_from_params

    vals = {"seabed_depth": [10.0], "seabed_slope": [0.0, 0.0], "seabed_stiffness": [1e4], "seabed_damping": [100.0],
            "seabed_friction": [0.5], "seabed_slip_velocity": [1e-3], f"seabed_{name}": [value]}
    with pytest.raises(UnitError, match=f"parameter seabed_{name}: expected a {what} number"):
        seabed_from_params(lambda g: np.asarray(vals[g], float), {}, "seabed_")


def test_link_contact_in_the_refined_approach_is_refused(tmp_path):
    from uvmms_cosim.scenario_run import scenario_system

    sc = _scenario(tmp_path, "refined", PRESSED, {
        "stop_time": 0.1, "initial_state": {"vehicle": {"position": [0, 0, 10.0]}, "arms": {"arm": {"q": [0.1]}}},
        "arms": {"arm": {"mode": "torque", "reference": {"tau1": 0.0}}},
        "seabed": {"depth": 10.25, "contact": {"stiffness": 1e4, "damping": 200.0}}})
    with pytest.raises(ValueError, match="not implemented for the refined approach"):
        scenario_system(sc, approach="refined", cache_dir=tmp_path)


def test_spheres_round_trip_through_the_embedded_system_file():
    from uvmms_physics.system_file import spec_to_dict

    spec = parse_system(yaml.safe_load(yaml.safe_dump(_system([{"link": 1}, {"link": 1, "position": [0.1, 0, 0]}]))),
                        "arm.yaml")
    back = parse_system(spec_to_dict(spec), "again.yaml").arms[0].contacts
    c = spec.arms[0].contacts
    assert len(c) == 3 and back.link.tolist() == c.link.tolist()
    assert back.points.tolist() == c.points.tolist() and back.radii.tolist() == c.radii.tolist()
