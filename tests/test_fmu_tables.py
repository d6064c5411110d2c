"""The plant adapters' variable tables are the user-facing variable reference, row by row.

docs/fmus/*.md is what users read to wire an FMU: every variable's name, causality (the
section), type, unit, start value and description. tests/test_docs_fmus.py checks that the
committed pages are what ``uvmms fmu-docs`` writes from built FMUs; a build runs in a
subprocess, which the mutation run cannot reach. Here the modelDescription.xml that the
build writes is made in this process (``fmus.build.model_description``: the slave
instantiated as pythonfmu's builder does, its ``to_xml``, the build's completion with units
and output dependencies) and turned into pages by the same ``uvmms.fmu_docs`` code, so a
changed name, unit, description or start value in fmus/vehicle or fmus/manipulator fails
here, naming the page and the row. The units are checked from each variable's meaning,
not from this copy, in test_fmu_adapters.py and test_fmu_units_semantic.py.

Exact comparison (text): the pages are generated text, there is nothing to round.
"""
import pytest
from fmpy import read_model_description

from fmus.build import model_description, plant_units, refined_units
from tests.conftest import ROOT
from uvmms.fmu_docs import write_fmu_docs

PAPER = ROOT / "systems" / "paper_uvmms.yaml"
BLUEROV2 = ROOT / "systems" / "bluerov2_heavy.yaml"

# (system file, approach, committed folder, pages of the plant adapters in it): the builds
# of tests/test_docs_fmus.py (paper 6.5; BlueROV2 station keeping; refined payload pickup)
BUILDS = {
    "paper_6_5": (PAPER, "intermediate", "", ("vehicle.md", "manipulator.md")),
    "bluerov2": (BLUEROV2, "intermediate", "bluerov2", ("vehicle.md", "manipulator.md")),
    "refined": (PAPER, "refined", "refined", ("link.md",)),
}


def _descriptions(units, folder):
    paths = {}
    for u in units:
        paths[u.name] = folder / f"{u.name}.xml"
        paths[u.name].write_bytes(model_description(u))
    return paths


@pytest.mark.parametrize("build", list(BUILDS))
def test_adapter_tables_are_the_committed_variable_reference(build, tmp_path):
    system, approach, sub, pages = BUILDS[build]
    plant = plant_units(system)
    units = refined_units(system) if approach == "refined" else plant
    paths = _descriptions(units, tmp_path)
    written = {p.name: p for p in write_fmu_docs(paths, tmp_path / "pages", arm_names=[u.name for u in plant[1:]])}
    for page in pages:
        committed = (ROOT / "docs" / "fmus" / sub / page).read_text().splitlines()
        got = written[page].read_text().splitlines()
        for i, (want, have) in enumerate(zip(committed, got), 1):
            assert have == want, f"docs/fmus/{sub + '/' if sub else ''}{page} line {i}: adapter gives {have!r}"
        assert len(got) == len(committed), f"{page}: {len(got)} lines from the adapter, {len(committed)} committed"


def test_parameters_are_fixed_and_the_signals_continuous(tmp_path):
    """Variability (not in the pages): a plant unit is built from its parameters when it
    leaves initialization, so they are ``fixed``; inputs and outputs are continuous-time
    Real signals (Integer parameters only); every description ends with the unit."""
    (u_vehicle, u_arm, *_), = [plant_units(PAPER)]
    for name, path in _descriptions([u_vehicle, u_arm], tmp_path).items():
        for v in read_model_description(str(path)).modelVariables:
            want = "fixed" if v.causality == "parameter" else "continuous"
            assert v.variability == want, (name, v.name, v.causality, v.variability)
            assert v.type == "Real" or v.causality == "parameter", (name, v.name, v.type)
            # the description carries the SI unit in brackets (the pages strip it): an Integer's
            # (a count or a flag) is "1", which the modelDescription has no other place for
            assert v.description.endswith(f" [{v.unit if v.type == 'Real' else '1'}]"), (name, v.name, v.description)


def test_start_values_are_the_units_initial_state_and_a_vehicle_may_have_no_thrusters(tmp_path):
    """The initial-state parameters (p0_*, rpy0_*, nu0_*, q0_*, qd0_*) start at the state
    the unit was described with (plant_units' x0), as the modelDescription declares them;
    so do the fluid's velocity and acceleration inputs (the system file's) and the fixed
    flag; a vehicle without thrusters has no thruster inputs and no configuration entries,
    and builds and steps."""
    import yaml

    from tests.inprocess_slave import InProcessSlave
    from uvmms_physics.system_file import load_system_file, spec_to_dict

    x0 = {"p": [0.1, -0.2, 0.3], "rpy": [0.01, 0.02, -0.03], "nu": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
          "arms": {"arm2": {"q": [0.1, 0.2, 0.3], "qd": [-0.1, 0.05, 0.2]}}}
    us = {u.name: u for u in plant_units(PAPER, x0=x0)}
    paths = _descriptions([us["vehicle"], us["arm2"]], tmp_path)
    start = {n: {v.name: v.start for v in read_model_description(str(p)).modelVariables} for n, p in paths.items()}
    want_v = {**{f"p0_{i + 1}": x for i, x in enumerate(x0["p"])}, **{f"rpy0_{i + 1}": x for i, x in enumerate(x0["rpy"])},
              **{f"nu0_{i + 1}": x for i, x in enumerate(x0["nu"])}}
    want_a = {**{f"q0_{i + 1}": x for i, x in enumerate(x0["arms"]["arm2"]["q"])},
              **{f"qd0_{i + 1}": x for i, x in enumerate(x0["arms"]["arm2"]["qd"])}}
    assert {k: float(start["vehicle"][k]) for k in want_v} == want_v
    assert {k: float(start["arm2"][k]) for k in want_a} == want_a
    d = spec_to_dict(load_system_file(PAPER))
    del d["vehicle"]["thrusters"]
    d["vehicle"]["fixed"] = True
    d["environment"]["fluid_velocity"], d["environment"]["fluid_acceleration"] = [0.2, -0.1, 0.05], [0.01, 0.0, -0.02]
    (tmp_path / "bare.yaml").write_text(yaml.safe_dump(d))
    bare = plant_units(tmp_path / "bare.yaml")
    for u in bare[:2]:  # the fluid's start values, in the vehicle and in an arm
        s = InProcessSlave(u)
        got = [s.slave.tab.vars[[v.name for v in s.slave.tab.vars].index(n)].start
               for n in ("v_f_1", "v_f_2", "v_f_3", "a_f_1", "a_f_2", "a_f_3")]
        assert got == [0.2, -0.1, 0.05, 0.01, 0.0, -0.02], (u.name, got)
    s = InProcessSlave(bare[0])
    names = list(s.vr)
    assert not [n for n in names if n.startswith(("u_", "T_"))], names
    assert s.slave.ints["fixed"] == 1
    d["manipulators"] = []  # a vehicle without arms (no ports): builds and steps too
    (tmp_path / "alone.yaml").write_text(yaml.safe_dump(d))
    s = InProcessSlave(plant_units(tmp_path / "alone.yaml")[0])
    s.initialize()
    assert s.do_step(0.0, 0.01) and s.errors() == [] and not [n for n in s.vr if n.startswith(("Ma_", "vA_"))]
    s.initialize()
    assert s.do_step(0.0, 0.01) and s.errors() == []
