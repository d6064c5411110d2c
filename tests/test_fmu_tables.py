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
    for name in ("vehicle", "arm2"):  # plant_units' default: one RK4 substep, a valid setting
        s = InProcessSlave(us[name])
        s.initialize()
        assert s.slave.ints["n_substeps"] == 1 and s.errors() == [] and s.do_step(0.0, 0.01), name
    d = spec_to_dict(load_system_file(PAPER))
    del d["vehicle"]["thrusters"]
    d["vehicle"]["fixed"] = True
    d["environment"]["fluid_velocity"], d["environment"]["fluid_acceleration"] = [0.2, -0.1, 0.05], [0.01, 0.0, -0.02]
    (tmp_path / "bare.yaml").write_text(yaml.safe_dump(d))
    bare = plant_units(tmp_path / "bare.yaml")
    for u, tags in zip(bare[:2], ([""], ["1_", "2_", "3_"])):  # the fluid's start values: vehicle; each link of an arm
        s = InProcessSlave(u)
        for tag in tags:
            got = [s.slave.tab.vars[[v.name for v in s.slave.tab.vars].index(n)].start
                   for n in (f"{f}_{tag}{i}" for f in ("v_f", "a_f") for i in (1, 2, 3))]
            assert got == [0.2, -0.1, 0.05, 0.01, 0.0, -0.02], (u.name, tag, got)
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


def test_a_prismatic_joint_and_joint_hardware_from_the_system_file(tmp_path):
    """An arm whose third joint is prismatic and whose joints have stops, friction and an
    armature in the system file: the manipulator adapter's parameters start at the file's
    values, in the prismatic joint's units (m, N, N/m, N.s/m, m/s, kg; every input and
    output by its meaning, tests/test_fmu_units_semantic.py's rules), and the adapter
    steps like the library's ArmUnit of that file (bound 1e-14 relative; measured 0)."""
    import numpy as np
    import yaml

    from tests.inprocess_slave import InProcessSlave
    from tests.test_fmu_units_semantic import expected_unit
    from uvmms_physics.system_file import load_system_file, parse_system, spec_to_dict
    from uvmms_physics.units import ArmUnit

    d = spec_to_dict(load_system_file(PAPER))
    joints = d["manipulators"][0]["joints"]
    joints[2]["type"] = "prismatic"
    joints[0].update(limits={"lower": -0.5, "upper": 0.4, "stiffness": 3.0, "damping": 0.1},
                     friction={"viscous": 0.02, "coulomb": 0.01, "smoothing_velocity": 0.05}, armature=0.003)
    joints[2].update(limits={"upper": 0.01, "stiffness": 50.0}, armature=0.2)
    (tmp_path / "hw.yaml").write_text(yaml.safe_dump(d))
    u = next(x for x in plant_units(tmp_path / "hw.yaml", n_substeps=2) if x.name == "arm1")
    s = InProcessSlave(u)
    tab = {v.name: v for v in s.slave.tab.vars}
    want = {"q_lo_1": -0.5, "q_up_1": 0.4, "k_stop_1": 3.0, "c_stop_1": 0.1, "b_visc_1": 0.02, "tau_c_1": 0.01,
            "v_s_1": 0.05, "armature_1": 0.003, "q_lo_3": -1e30, "q_up_3": 0.01, "k_stop_3": 50.0, "c_stop_3": 0.0,
            "b_visc_3": 0.0, "armature_3": 0.2, "armature_2": 0.0}
    assert {k: tab[k].start for k in want} == want
    units = {"q_up_3": "m", "k_stop_3": "N/m", "c_stop_3": "N.s/m", "b_visc_3": "N.s/m", "tau_c_3": "N", "v_s_3": "m/s",
             "armature_3": "kg", "tau_max_3": "N", "q0_3": "m", "qd0_3": "m/s", "k_stop_1": "N.m/rad", "armature_1": "kg.m2"}
    assert {k: tab[k].unit for k in units} == units
    types = [j["type"] for j in joints]
    bad = [(v.name, v.unit) for v in tab.values() if v.causality in ("input", "output") and
           expected_unit(v.name, types) != (v.unit or "1")]
    assert not bad, bad
    ref = ArmUnit(parse_system(d, "hw"), 0, np.zeros(6), n_substeps=2)
    s.initialize()
    tau = [0.003, -0.002, 0.05]
    s.set(["tau_1", "tau_2", "tau_3"], tau)
    ref.tau[:] = tau
    for n in range(6):
        ref.evaluate()
        want_out = np.concatenate([ref.q, ref.qd, ref.qdd, ref.b])
        got = s.get([f"{g}_{i}" for g in ("q", "qd", "qdd") for i in (1, 2, 3)] + [f"b_{i}" for i in range(1, 7)])
        assert np.max(np.abs(got - want_out)) <= 1e-14 * max(1.0, np.max(np.abs(want_out))), n
        assert s.do_step(n * 0.01, 0.01)
        ref.step(0.01)
    assert abs(ref.x[2]) > 1e-4  # the prismatic joint moved
