"""Bad ``tether`` and ``seabed`` keys of a scenario (uvmms_environment/scenario_keys.py):
each one line naming the file, the field and what was expected; and validate's warning
for a contact stiffness the step does not allow."""
from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from tests.conftest import ROOT
from uvmms_control import ScenarioFileError, load_scenario

BASE = ROOT / "scenarios" / "bluerov2_tether_seabed.yaml"
_DOC = yaml.safe_load(BASE.read_text())


def _write(tmp_path, edit) -> Path:
    import copy
    d = copy.deepcopy(_DOC)
    d["system"] = str(ROOT / "systems" / "bluerov2_heavy.yaml")
    edit(d)
    p = Path(tmp_path) / "bad.yaml"
    p.write_text(yaml.safe_dump(d))
    return p


def _t(**kw):
    return lambda d: d["tether"].update(kw)


def _s(**kw):
    return lambda d: d["seabed"].update(kw)


def _c(**kw):
    return lambda d: d["seabed"]["contact"].update(kw)


CASES = [
    (_t(length=10.0), "tether.length", "shorter than the distance from the anchor to the attachment"),
    (_t(length=-1.0), "tether.length", "expected a positive number (m)"),
    (_t(EA=0.0), "tether.EA", "expected a positive number (N)"),
    (_t(EA=-5.0e3), "tether.EA", "expected a positive number (N)"),
    (_t(segments=0), "tether.segments", "expected a whole number >= 1"),
    (_t(segments=2.5), "tether.segments", "expected a whole number >= 1"),
    (_t(mass_per_length="heavy"), "tether.mass_per_length", "expected a finite number (kg/m)"),
    (_t(damping=-1.0), "tether.damping", "expected a number >= 0 (N s)"),
    (_t(diameter=0.0), "tether.diameter", "expected a positive number (m)"),
    (_t(drag={"normal": -1.2}), "tether.drag.normal", "expected a number >= 0"),
    (_t(drag={"lift": 1.0}), "tether.drag.lift", "unknown key"),
    (_t(added_mass=[1, 0]), "tether.added_mass", "expected a mapping"),
    (_t(substep=0.01), "tether.substep", "exceeds the accuracy limit"),
    (_t(anchor={"velocity": [0, 0, 0]}), "tether.anchor.position", "missing required key"),
    (_t(anchor={"position": [0, 0]}), "tether.anchor.position", "expected 3 finite numbers (m)"),
    (_t(attachment={"frame": "alpha_link9", "position": [0, 0, 0]}), "tether.attachment.frame",
     "unknown frame 'alpha_link9'; the system file's frames are ['alpha.base', 'alpha.end_effector', "
     "'alpha.link1', 'alpha.link2', 'alpha.link3', 'alpha.link4', 'vehicle']"),
    (_t(attachment={"frame": "alpha.link5", "position": [0, 0, 0]}), "tether.attachment.frame",
     "unknown frame 'alpha.link5'"),
    (_t(attachment={"frame": ["vehicle"], "position": [0, 0, 0]}), "tether.attachment.frame",
     "unknown frame ['vehicle']"),
    (_t(attachment={"frame": "alpha.base", "position": [0.0, 0.0, 1.0]}), "tether.attachment.position",
     "in frame alpha.base"),
    (_t(attachment={"frame": "alpha.link2", "position": [0.0, "x", 0.0]}), "tether.attachment.position",
     "expected 3 finite numbers (m)"),
    (_t(attachment={"frame": "alpha.end_effector", "orientation": [0, 0, 0]}), "tether.attachment.orientation",
     "unknown key"),
    (_t(attachment={"position": [3.0, 0, 0]}), "tether.attachment.position", "outside the vehicle's hull box"),
    (_t(colour="yellow"), "tether.colour", "unknown key"),
    (lambda d: d.update(tether=[1, 2]), "tether", "expected a mapping"),
    (_c(stiffness=-1.0e4), "seabed.contact.stiffness", "expected a positive number (N/m)"),
    (_c(damping=-3.0), "seabed.contact.damping", "expected a number >= 0 (N s/m)"),
    (_c(friction=-0.5), "seabed.contact.friction", "expected a number >= 0"),
    (_c(slip_velocity=0.0), "seabed.contact.slip_velocity", "expected a positive number (m/s)"),
    (_s(depth=9.0), "seabed.depth", "the seabed is above the vehicle's start"),
    (lambda d: d["seabed"].pop("depth"), "seabed.depth", "missing required key"),
    (_s(slope=[2.0, 0.0]), "seabed.slope", "within (-pi/2, pi/2)"),
    (_s(contacts={"vehicle": [{"position": [0.0, 0.0, 0.5], "radius": 0.02}]}),
     "seabed.contacts.vehicle[0].position", "inside no body"),
    (_s(contacts={"vehicle": [{"position": [0.0, 0.0, 0.1], "radius": -0.02}]}),
     "seabed.contacts.vehicle[0].radius", "expected a number >= 0"),
    (_s(contacts={"vehicle": []}), "seabed.contacts.vehicle", "expected a list"),
    (_s(contacts={"payload": []}), "seabed.contacts.payload", "unknown key"),
    (_s(height_map={"x": [0, 1], "y": [0, 1], "depths": [[10, 10]]}), "seabed.height_map.depths",
     "expected 2 rows of 2 finite depths"),
    (_s(height_map={"x": [1, 0], "y": [0, 1], "depths": [[10, 10], [10, 10]]}), "seabed.height_map.x",
     "increasing"),
    (lambda d: d["tether"]["anchor"].update(position=[-15.0, 0.0, 12.0]), "tether.anchor.position",
     "below the seabed"),
]


@pytest.mark.parametrize("edit,field,words", CASES, ids=[f"{c[1]}-{i}" for i, c in enumerate(CASES)])
def test_bad_environment_keys_are_named(tmp_path, edit, field, words):
    path = _write(tmp_path, edit)
    with pytest.raises(ScenarioFileError) as exc:
        load_scenario(path)
    lines = str(exc.value).splitlines()
    assert any(line.startswith(f"{path}: {field}:") and words in line for line in lines), lines


def test_validate_warns_when_the_step_does_not_allow_the_stiffness(tmp_path, cli):
    code, err, _ = cli("validate", BASE)
    assert code == 0 and not any("warning" in line for line in err), err
    path = _write(tmp_path, _c(stiffness=3.0e4))  # k h = 300 > 2 c = 200
    code, err, _ = cli("validate", path)
    assert code == 0
    line = f"{path}: warning: seabed.contact.stiffness: 30000 N/m exceeds what the step 0.01 s allows"
    assert any(e.startswith(line) and "k < 2 c / h = 2e+04 N/m" in e for e in err), err


def test_an_undamped_contact_is_warned_about(tmp_path):
    from uvmms_environment.step_checks import step_findings
    sc = load_scenario(_write(tmp_path, _c(damping=0.0)))
    (sev, field, msg), = step_findings(sc)
    assert (sev, field) == ("warning", "seabed.contact.damping") and "gains energy at every bounce" in msg
