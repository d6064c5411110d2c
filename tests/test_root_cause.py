"""A system file's problems: all of them in one pass, each on the field the user wrote
(uvmms_physics/plausibility_written.py)."""
import copy

import pytest
import yaml

import uvmms_physics as up
from tests.conftest import ROOT

BR = yaml.safe_load((ROOT / "systems" / "bluerov2_heavy.yaml").read_text())


def _load(tmp_path, edit):
    d = copy.deepcopy(BR)
    edit(d)
    p = tmp_path / "my.yaml"
    p.write_text(yaml.safe_dump(d))
    with pytest.raises(up.SystemFileError) as e:
        up.load_system_file(p)
    return e.value.problems


def test_a_millimetre_shape_length_is_reported_on_the_shape(tmp_path):
    """150 (mm) for a 0.150 m upper arm: the shape's length, not the volume ('litres?') and
    the added mass ('units?') derived from it."""
    probs = _load(tmp_path, lambda d: d["manipulators"][0]["joints"][1]["link"]["shape"].__setitem__("length", 150))
    assert [f for f, _ in probs] == ["manipulators[0].joints[1].link.shape.length"]
    assert "millimetres? 150 mm is 0.15 m" in probs[0][1]


def test_five_independent_mistakes_in_one_pass(tmp_path):
    """A sign slip (X_udot > 0) and a negative mass (the parser's) no longer hide three unit
    mistakes (the plausibility checks'): all five, each on its field."""
    def edit(d):
        d["manipulators"][0]["joints"][1]["link"]["shape"]["length"] = 150  # mm
        d["vehicle"]["body"]["hydrodynamics"]["added_mass"]["X_udot"] = 6.36  # M_A for X_udot
        d["manipulators"][0]["joints"][2]["link"]["mass"] = -1
        d["manipulators"][0]["joints"][1]["dh"]["alpha"] = 90  # degrees
        d["vehicle"]["body"]["volume"] = 13.4  # litres
    fields = sorted(f for f, _ in _load(tmp_path, edit))
    assert fields == sorted(["manipulators[0].joints[1].link.shape.length", "vehicle.body.hydrodynamics.added_mass",
                             "manipulators[0].joints[2].link.mass", "manipulators[0].joints[1].dh.alpha",
                             "vehicle.body.volume"])


@pytest.mark.parametrize("system", ["paper_uvmms", "bluerov2_heavy", "bluerov2_heavy_urdf_arm"])
def test_the_projects_systems_still_load(system):
    up.load_system_file(ROOT / "systems" / f"{system}.yaml")
