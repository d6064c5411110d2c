"""FMI 3.0 units (issue 29): the array layout, one unit kind built with pythonfmu3 and
checked against its FMI 2.0 build, the FMI 3.0 unit of the master, a mixed 2.0/3.0
system, SSP connectors of FMI 3.0 types, and the Modelica Reference FMUs for FMI 3.0 in
our master against fmpy's own simulation.

Every kind, 50 runs each in a plain fmpy host: ``scripts/fmi3_check.py --runs 50`` (minutes).
"""
from __future__ import annotations

import dataclasses
import os
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pythonfmu3")
fmpy = pytest.importorskip("fmpy")

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "systems" / "paper_uvmms.yaml"


# -- the layout, no build -----------------------------------------------------------------------
def test_array_layout_of_the_vehicle():
    from fmus.build import plant_units
    from fmus.common.arrays import arrays

    u = plant_units(PAPER)[0]
    lay = {a.name: a for a in arrays(u.table())}
    assert lay["d_0"].dims == (3, 3) and lay["d_0"].names[1] == "d_0_12" and lay["d_0"].unit == "kg/s"
    assert lay["I_g0"].dims == (6,)  # the packed upper triangle stays a vector
    assert lay["nu"].dims == (6,) and lay["nu"].unit is None and "rad/s" in lay["nu"].description
    assert lay["Ma1"].dims == (21,) and lay["Ma1"].causality == "input"
    assert lay["m_0"].dims == ()
    # every Real once, in buffer order
    assert sum(a.size for a in lay.values()) == len(u.table().reals())


# -- one unit kind, built once ------------------------------------------------------------------
@pytest.fixture(scope="module")
def arm_fmus(tmp_path_factory):
    from fmus.build import cached_fmu, plant_units, standalone_fmu

    tmp = tmp_path_factory.mktemp("fmi3")
    u2 = plant_units(PAPER)[1]
    u3 = dataclasses.replace(u2, fmi=3)
    return (standalone_fmu(u2, cached_fmu(u2), tmp / "arm_2.fmu"), standalone_fmu(u3, cached_fmu(u3), tmp / "arm_3.fmu"))


def test_fmi3_build_passes_fmpy_validation_and_the_xsd(arm_fmus):
    from fmpy.validation import validate_fmu
    from lxml import etree

    f3 = arm_fmus[1]
    assert validate_fmu(str(f3)) == []  # includes the modelDescription against the FMI 3.0 XSD
    md = fmpy.read_model_description(str(f3))
    assert md.fmiVersion == "3.0"
    ma = next(v for v in md.modelVariables if v.name == "Ma")
    assert [d.start for d in ma.dimensions] == [21] and ma.causality == "output"
    with zipfile.ZipFile(f3) as z:
        term = etree.fromstring(z.read("terminalsAndIcons/terminalsAndIcons.xml"))
    xsd = etree.XMLSchema(etree.parse(str(Path(fmpy.__file__).parent / "schema/fmi3/fmi3TerminalsAndIcons.xsd")))
    assert xsd.validate(term), xsd.error_log
    kinds = {t.get("name"): t.get("terminalKind") for t in term.iter("Terminal")}
    assert kinds["vA"] == "org.uvmms.twist" and kinds["Ma"] == "org.uvmms.articulated_inertia"


def test_fmi3_build_alone_in_fmpy_equals_the_fmi2_build(arm_fmus):
    from orchestrator.fmi3_description import _annotated_arrays

    kw = dict(stop_time=0.03, step_size=0.01, output_interval=0.01, start_values={"tau": [1.0, -2.0, 0.5]})
    r3 = fmpy.simulate_fmu(str(arm_fmus[1]), **kw)
    kw["start_values"] = {"tau_1": 1.0, "tau_2": -2.0, "tau_3": 0.5}
    r2 = fmpy.simulate_fmu(str(arm_fmus[0]), **kw)
    names = _annotated_arrays(str(arm_fmus[1]))
    n = 0
    for f in r3.dtype.names[1:]:
        col = np.asarray(r3[f]).reshape(len(r3), -1)
        for k, scalar in enumerate(names.get(f, [f])):
            np.testing.assert_allclose(col[:, k], r2[scalar], rtol=0, atol=1e-12, err_msg=scalar)
            n += 1
    assert n == sum(1 for v in fmpy.read_model_description(str(arm_fmus[0])).modelVariables
                    if v.causality == "output")
    assert np.max(np.abs(r2["qdd_1"])) > 0.1  # the torques moved the arm: not a comparison of zeros


def test_the_fmi3_unit_is_the_fmi2_unit_to_the_master(arm_fmus):
    from orchestrator.fmu import open_fmu

    a2, a3 = open_fmu("a2", str(arm_fmus[0])), open_fmu("a3", str(arm_fmus[1]))
    try:
        assert set(a2.variables) == set(a3.variables)
        assert all(a2.variables[n].unit == a3.variables[n].unit for n in a2.variables)
        outs = [n for n, v in a2.variables.items() if v.causality == "output"]
        rows = []
        for u in (a2, a3):
            u.setup(0.0, None)
            u.enter_init()
            tq, tt, to = u.transfer(["QA_1", "QA_2", "QA_3", "QA_4"]), u.transfer(["tau_2"]), u.transfer(outs)
            tq.values[:] = [1, 0, 0, 0]
            u.set(tq)
            u.exit_init()
            got = []
            for k in range(3):
                tt.values[:] = [0.5 * k]  # part of the tau array: the rest keeps its values
                u.set(tt)
                u.do_step(0.01 * k, 0.01)
                got.append(u.get(to).copy())
            s = u.get_state()  # state without pickle: the adapter's arrays
            u.do_step(0.03, 0.01)
            after = u.get(to).copy()
            u.set_state(s)
            u.do_step(0.03, 0.01)
            assert np.array_equal(u.get(to), after)
            u.free_state(s)
            rows.append(np.array(got))
        assert np.array_equal(rows[0], rows[1])
    finally:
        a2.close()
        a3.close()


def test_a_failing_fmi3_step_is_fmi3Error_with_the_units_message(arm_fmus):
    from orchestrator.fmu import open_fmu
    from orchestrator.unit import UnitFailure

    u = open_fmu("arm", str(arm_fmus[1]))
    try:
        u.setup(0.0, None)
        u.enter_init()
        u.exit_init()
        t = u.transfer(["tau_1"])
        t.values[:] = [float("nan")]
        u.set(t)
        with pytest.raises(UnitFailure, match=r"fmi3DoStep.*status 3 \(error\).*|input tau_1 is not finite") as exc:
            u.do_step(0.0, 0.01)
        assert any("tau_1 is not finite" in m for m in exc.value.messages)
    finally:
        u.close()


def test_ssp_connectors_of_fmi3_types_are_accepted(arm_fmus):
    import xml.etree.ElementTree as ET

    from orchestrator.ssp import SSC, SSD, _check_connector
    from orchestrator.fmu_files import variables

    vs = {**{v.name: v for v in fmpy.read_model_description(str(arm_fmus[1])).modelVariables},
          **variables(arm_fmus[1])}
    for name, typ in (("q", "Float64"), ("q_1", "Real"), ("q_2", "Float64")):
        ce = ET.Element(f"{{{SSD}}}Connector", {"name": name, "kind": "output"})
        ET.SubElement(ce, f"{{{SSC}}}{typ}")
        assert _check_connector("arm", ce, vs) == [], (name, typ)


# -- the Reference FMUs for FMI 3.0 -------------------------------------------------------------
REFERENCE_SRC = os.environ.get("UVMMS_REFERENCE_FMUS_SRC", "/work/.mirror/modelica+Reference-FMUs/repo")


@pytest.fixture(scope="module")
def reference_fmus(tmp_path_factory):
    import shutil

    if not Path(REFERENCE_SRC).exists() or shutil.which("cmake") is None:
        pytest.skip(f"Reference-FMUs sources not at {REFERENCE_SRC} (set UVMMS_REFERENCE_FMUS_SRC)")
    out = tmp_path_factory.mktemp("reference_fmus")
    subprocess.run(["sh", str(ROOT / "scripts" / "build_reference_fmus.sh"), REFERENCE_SRC, str(out)], check=True,
                   capture_output=True, timeout=300)
    return out / "fmus"


@pytest.mark.parametrize("model, signals", [("StateSpace", ["y[1]", "y[2]", "y[3]"]),
                                            ("Dahlquist", ["x"]), ("VanDerPol", ["x0", "x1"]),
                                            ("Feedthrough", ["Float64_continuous_output"])])
def test_reference_fmus_in_our_master_equal_fmpy(reference_fmus, model, signals):
    from orchestrator.run import run_system
    from orchestrator.system import Component, SystemStructure

    fmu = reference_fmus / f"{model}.fmu"
    h, stop = 0.1, 1.0
    ref = fmpy.simulate_fmu(str(fmu), stop_time=stop, step_size=h, output_interval=h)
    res = run_system(SystemStructure(model, [Component("m", str(fmu))], []), step_size=h, stop_time=stop,
                     signals=[f"m.{s}" for s in signals], algorithm="jacobi")
    assert np.allclose(res.data[:, 0], ref["time"], rtol=0, atol=1e-12)
    for s in signals:
        col = s.split("[")[0]
        want = np.asarray(ref[col]).reshape(len(ref), -1)[:, int(s[s.index("[") + 1]) - 1] if "[" in s else ref[col]
        np.testing.assert_allclose(res.column(f"m.{s}"), want, rtol=0, atol=1e-12, err_msg=s)
    if model == "StateSpace":
        assert np.ptp(res.column("m.y[1]")) > 0  # an array output that moves


# -- the conformance harness for FMI 3.0 (tests/fmi3_conformance.py) ------------------------
@pytest.mark.parametrize("kind", ["vehicle", "manipulator", "references"])  # every kind: python -m tests.fmi3_conformance
def test_a_strict_fmi3_host_reads_what_a_bulk_read_gives(kind):
    from fmus.build import cached_fmu
    from tests.fmi3_conformance import check_unit3
    from tests.fmi_conformance import unit_specs

    spec = dataclasses.replace(unit_specs()[kind], fmi=3)
    assert check_unit3(kind, cached_fmu(spec), steps=4) == []


# -- a mixed 2.0/3.0 system in our master ---------------------------------------------------
def test_a_mixed_fmi2_fmi3_scenario_equals_the_fmi2_run():
    from uvmms_control.scenario_reader import load_scenario
    from uvmms_cosim.fmi_version import FmiChoice
    from uvmms_cosim.scenario_run import run_scenario_cosim

    sc = load_scenario(ROOT / "scenarios" / "paper_6_5.yaml")
    r2 = run_scenario_cosim(sc, stop_time=0.05)
    mixed = dataclasses.replace(sc, fmi=FmiChoice(2, (("arm1", 3), ("references", 3))))
    rm = run_scenario_cosim(mixed, stop_time=0.05)
    versions = {n: fmpy.read_model_description(p).fmiVersion for n, p in rm.info["units"].items()}
    assert versions["arm1"] == "3.0" and versions["references"] == "3.0" and versions["arm2"] == "2.0"
    assert rm.columns == r2.columns and rm.data.shape == r2.data.shape
    np.testing.assert_allclose(rm.data, r2.data, rtol=0, atol=1e-12)
    assert np.max(np.abs(np.diff(r2.column("arm1.q_1")))) > 0  # the arm moves


def test_a_mixed_system_exports_to_ssp_and_runs_equal_to_the_fmi2_run(tmp_path):
    from orchestrator.run import run_system
    from orchestrator.ssp import read_ssp
    from uvmms_control.scenario_reader import load_scenario
    from uvmms_cosim.fmi_version import FmiChoice
    from uvmms_cosim.scenario_run import export_scenario_ssp

    sc = load_scenario(ROOT / "scenarios" / "paper_6_5.yaml")
    runs = []
    for choice in (None, FmiChoice(2, (("arm1", 3), ("references", 3)))):
        path = export_scenario_ssp(dataclasses.replace(sc, fmi=choice), tmp_path / f"{choice is None}.ssp",
                                   osp_config=False)
        system, exp = read_ssp(path)  # (an FMI 3.0 component's connectors are its elements, ssc:Real)
        step, _, signals, rec = exp.settings(path, system, stop_time=0.03)
        runs.append(run_system(system, step_size=step, stop_time=0.03, signals=signals, algorithm=exp.algorithm,
                               record_interval=rec))
    assert runs[0].columns == runs[1].columns
    np.testing.assert_allclose(runs[1].data, runs[0].data, rtol=0, atol=1e-12)


def test_fmi_choice_names_a_bad_entry():
    from uvmms_cosim.fmi_version import parse_fmi, parse_fmi_args

    assert parse_fmi({"default": 3, "arm1": 2}).of("arm1") == 2
    assert parse_fmi_args(["2", "arm1=3"]).of("arm1") == 3
    with pytest.raises(ValueError, match=r"fmi.arm1: expected an FMI version 2 or 3, got 4"):
        parse_fmi({"arm1": 4})


# -- a foreign FMI 3.0 FMU in C with arrays (built here with gcc; beside the Reference FMUs) -------
@pytest.fixture(scope="module")
def c_array_fmu(tmp_path_factory):
    import shutil

    if shutil.which("gcc") is None:
        pytest.skip("no gcc")
    d = tmp_path_factory.mktemp("c3")
    (d / "binaries" / "x86_64-linux").mkdir(parents=True)
    subprocess.run(["gcc", "-shared", "-fPIC", "-O2", "-Wall", "-Werror", "-o",
                    str(d / "binaries" / "x86_64-linux" / "fmi3_arrays.so"), str(ROOT / "tests/host/fmi3_arrays.c")],
                   check=True)
    fmu = d / "fmi3_arrays.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.write(ROOT / "tests/host/fmi3_arrays.xml", "modelDescription.xml")
        z.write(d / "binaries" / "x86_64-linux" / "fmi3_arrays.so", "binaries/x86_64-linux/fmi3_arrays.so")
    return fmu


def test_a_c_fmi3_fmu_with_arrays_in_our_master_equals_fmpy_and_the_recurrence(c_array_fmu):
    from orchestrator.run import run_system
    from orchestrator.system import Component, SystemStructure

    h, stop = 0.1, 1.0
    A = np.array([[-1.0, 0.7], [-0.25, -2.0]])
    u = np.array([0.2, 0.1])
    ref = fmpy.simulate_fmu(str(c_array_fmu), stop_time=stop, step_size=h, output_interval=h,
                            start_values={"u": list(u), "A": list(A.ravel())})
    comp = Component("c", str(c_array_fmu), {"u[1]": u[0], "u[2]": u[1], "A[1,2]": 0.7})  # elements by FMI 3.0 names
    res = run_system(SystemStructure("c3", [comp], []), step_size=h, stop_time=stop,
                     signals=["c.y[1]", "c.y[2]", "c.s"], algorithm="jacobi")
    x, want = np.array([1.0, -1.0]), []
    for _ in range(len(res.data)):
        want.append(x.copy())
        x = x + h * (A @ x + u)
    for k in (0, 1):
        np.testing.assert_allclose(res.column(f"c.y[{k + 1}]"), ref["y"][:, k], rtol=0, atol=1e-12)
        np.testing.assert_allclose(res.column(f"c.y[{k + 1}]"), np.array(want)[:, k], rtol=0, atol=1e-12)
    assert np.all(res.column("c.s") == -3.0)
