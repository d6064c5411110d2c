"""SSP 1.0 export of a scenario's system, read back by our orchestrator, run in the Open
Simulation Platform's libcosim (fixed-step algorithm, from libcosimpy).

Tolerances:
* our orchestrator on the exported .ssp vs the scenario run: 1e-12 (issue). The package
  holds the same FMUs, parameters and connections, so the runs are the same computation:
  measured exactly 0, asserted too.
* libcosim vs our Jacobi on the same .ssp at the same step: 1e-9 (issue). Both are the
  same Jacobi exchange (all units stepped from t with the inputs of t, outputs read after
  the step), so they differ only by how time reaches the units (libcosim: integer
  nanoseconds; the units put it on their grid, fmus/common/slave.py): measured exactly 0
  over the 55 s, asserted to 1e-15 (the last bit of a value of order 1, which a time one
  nanosecond off could flip; docs/fmi-tools.md).
* libcosim vs the monolithic reference: bounded, not accurate. A Jacobi master delays
  every controller by one step (its outputs are read before its new inputs arrive); at
  the scenario's 10 ms that makes the Table 5 joint loops unstable, and they settle into
  a limit cycle held by the torque saturation (measured: 0.11 rad on the joints, 0.15 rad
  attitude, 0.085 m position drift over 55 s; with the arms passive the same Jacobi
  exchange is within 1e-4 rad, so the coupling itself is stable; docs/fmi-tools.md).
  "Bounded" is checked as: every sample finite, the run reaches 55 s, and every error
  below a third of the joint reference amplitude (pi/12 = 0.26 rad; 0.26 m), which a run
  that diverged leaves at once.
"""
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

from orchestrator.recording import read_csv
from orchestrator.run import run_ssp
from uvmms_cosim.scenario_run import compare, export_scenario_ssp, scenario_system
from orchestrator.ssp import SSC, SSD, SSV, SspError, read_ssp
from tests.conftest import ROOT
from uvmms_control import load_scenario

pytestmark = pytest.mark.integration
NS = {"ssd": SSD, "ssc": SSC, "ssv": SSV}
SC_PATH = ROOT / "scenarios" / "paper_6_5.yaml"


@pytest.fixture(scope="module")
def scenario():
    return load_scenario(SC_PATH)


@pytest.fixture(scope="module")
def ssp_65(scenario, tmp_path_factory):
    return export_scenario_ssp(scenario, tmp_path_factory.mktemp("ssp") / "paper_6_5.ssp")


@pytest.fixture
def unpacked(ssp_65, tmp_path):
    """The package as a folder, to edit its SystemStructure.ssd."""
    d = tmp_path / "pkg"
    with zipfile.ZipFile(ssp_65) as z:
        z.extractall(d)
    return d


def _rows_on(t_ref, t):
    idx = np.searchsorted(t_ref, t - 1e-9)
    assert np.all(idx < len(t_ref)) and np.allclose(t_ref[idx], t, rtol=0, atol=1e-9)
    return idx


def _max_diff(a, b, rows_a=None, rows_b=None):
    """Largest |a - b| over the columns both results have, and where."""
    worst = (0.0, None)
    for c in a.columns[1:]:
        if c not in b.columns:
            continue
        x = a.column(c) if rows_a is None else a.column(c)[rows_a]
        y = b.column(c) if rows_b is None else b.column(c)[rows_b]
        d = float(np.max(np.abs(x - y)))
        if d > worst[0] or worst[1] is None:
            worst = (d, c)
    return worst


def test_package_contents(ssp_65, scenario):
    z = zipfile.ZipFile(ssp_65)
    names = set(z.namelist())
    assert {"SystemStructure.ssd", "OspSystemStructure.xml", "resources/vehicle.fmu",
            "resources/vehicle.ssv", "resources/arm1.fmu"} <= names
    root = ET.fromstring(z.read("SystemStructure.ssd"))
    assert root.tag == f"{{{SSD}}}SystemStructureDescription" and root.get("version") == "1.0"
    comps = root.findall("ssd:System/ssd:Elements/ssd:Component", NS)
    ss = scenario_system(scenario)
    assert [c.get("name") for c in comps] == [c.name for c in ss.system.components]
    for c in comps:
        assert c.get("type") == "application/x-fmu-sharedlibrary" and c.get("source") in names
    conns = root.findall("ssd:System/ssd:Connections/ssd:Connection", NS)
    assert len(conns) == len(ss.system.connections)
    # connectors carry the FMUs' units, and ssd:Units their SI base-unit exponents
    veh = next(c for c in comps if c.get("name") == "vehicle")
    units = {k.get("name"): k.find("ssc:Real", NS).get("unit") for k in veh.findall("ssd:Connectors/ssd:Connector", NS)
             if k.find("ssc:Real", NS) is not None}
    assert units["nu_1"] == "rad/s" and units["nu_4"] == "m/s" and units["u_1"] == "N"
    defs = {u.get("name"): u.find("ssc:BaseUnit", NS).attrib for u in root.findall("ssd:Units/ssc:Unit", NS)}
    assert defs["N.m"] == {"kg": "1", "m": "2", "s": "-2"}
    assert set(units.values()) - {None} <= set(defs)
    # parameter bindings: the scenario's initial state, in the .ssv files
    ssv = ET.fromstring(z.read("resources/arm1.ssv"))
    vals = {p.get("name"): float(p.find("ssv:Real", NS).get("value")) if p.find("ssv:Real", NS) is not None
            else int(p.find("ssv:Integer", NS).get("value")) for p in ssv.findall("ssv:Parameters/ssv:Parameter", NS)}
    assert vals["q0_2"] == ss.system.component("arm1").parameters["q0_2"]
    de = root.find("ssd:DefaultExperiment", NS)
    assert float(de.get("stopTime")) == scenario.stop_time
    step = de.find(".//{http://opensimulationplatform.com/SSP/OSPAnnotations}FixedStepAlgorithm")
    assert float(step.get("baseStepSize")) == scenario.step_size


def test_read_back_is_the_scenario_system(ssp_65, scenario):
    system, exp = read_ssp(ssp_65)
    ref = scenario_system(scenario).system
    assert [c.name for c in system.components] == [c.name for c in ref.components]
    for a, b in zip(system.components, ref.components):
        assert a.parameters == b.parameters, a.name
    assert system.connections == ref.connections
    assert exp.step_size == scenario.step_size and exp.stop_time == scenario.stop_time
    assert exp.signals == scenario_system(scenario).signals


@pytest.mark.slow
def test_orchestrator_runs_the_ssp_as_the_scenario(ssp_65, paper_6_5_cosim):
    res = run_ssp(ssp_65)  # the package's own settings: predictor-corrector at 10 ms, to 55 s
    assert res.column("time")[-1] == pytest.approx(55.0)
    assert res.columns == paper_6_5_cosim.columns
    d, where = _max_diff(res, paper_6_5_cosim)
    print(f"SSP run vs scenario run: max |diff| = {d:.3g} ({where})")
    assert d <= 1e-12  # the promise
    assert d == 0.0  # measured: the same computation


@pytest.mark.slow
def test_libcosim_runs_the_ssp_like_our_jacobi(ssp_65, scenario, paper_6_5_mono, tmp_path):
    """libcosim in its own process, pinned to one core (pythonfmu units share one
    interpreter), while our orchestrator runs the same package with Jacobi here."""
    out = tmp_path / "lc"
    cmd = [sys.executable, "-m", "uvmms", "run-ssp", str(ssp_65), "--engine", "libcosim", "--out", str(out),
           "--quiet"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    try:
        ours = run_ssp(ssp_65, algorithm="jacobi")
    finally:
        so, se = proc.communicate(timeout=1200)
    assert proc.returncode == 0, so + se
    (run_dir,) = list(out.iterdir())
    cols, units, data = read_csv(run_dir / "signals.csv")
    from orchestrator.run import CosimResult

    lc = CosimResult(cols, units, data, {})
    assert lc.column("time")[-1] == pytest.approx(55.0)
    assert len(lc.column("time")) == 5500  # every step from 0.01 s (no t0 row in libcosim)
    assert set(lc.columns) == set(ours.columns)
    rows = _rows_on(ours.column("time"), lc.column("time"))
    d, where = _max_diff(ours, lc, rows_a=rows)
    err = compare(scenario, ours, paper_6_5_mono)
    print(f"libcosim vs our Jacobi: max |diff| = {d:.3g} ({where}); Jacobi vs monolithic: {err}")
    assert d <= 1e-9  # the promise
    assert d <= 1e-15  # measured exactly 0
    assert np.all(np.isfinite(lc.data))
    bound = np.pi / 12
    for k in ("joints_rad", "attitude_rad", "position_m"):
        assert err[k] < bound, k


@pytest.mark.slow
def test_libcosim_reads_the_osp_configuration_too(ssp_65, tmp_path):
    """OspSystemStructure.xml gives libcosim the same system: its first steps equal those of
    the .ssd (both in libcosim; here without numba to keep the process short: the kernels'
    plain-Python path agrees with the compiled one to rounding)."""
    env = dict(os.environ, UVMMS_NO_JIT="1")
    runs = {}
    for config in ("ssp", "osp"):
        out = tmp_path / config
        res = subprocess.run([sys.executable, "-m", "uvmms", "run-ssp", str(ssp_65), "--engine", "libcosim",
                              "--config", config, "--stop", "0.2", "--out", str(out), "--quiet"],
                             capture_output=True, text=True, env=env, cwd=ROOT, timeout=600)
        assert res.returncode == 0, res.stdout + res.stderr
        (run_dir,) = list(out.iterdir())
        runs[config] = read_csv(run_dir / "signals.csv")
    (ca, _, a), (cb, _, b) = runs["ssp"], runs["osp"]
    assert ca == cb and a.shape == b.shape == (20, len(ca))
    assert np.max(np.abs(a - b)) == 0.0


# -- what the reader refuses, by name ------------------------------------------------
def _edit(folder, old, new, count=1):
    p = folder / "SystemStructure.ssd"
    s = p.read_text()
    assert old in s, old
    p.write_text(s.replace(old, new, count))


def _problems(path, **kw):
    with pytest.raises(SspError) as ei:
        read_ssp(path, **kw)
    return "\n".join(ei.value.problems)


def test_unsupported_features_are_named(unpacked):
    p = unpacked / "SystemStructure.ssd"
    tree = ET.parse(p)
    system = tree.getroot().find("ssd:System", NS)
    first = system.find("ssd:Connections/ssd:Connection", NS)
    ET.SubElement(first, f"{{{SSC}}}LinearTransformation", {"factor": "2"})
    ET.SubElement(system.find("ssd:Connections", NS), f"{{{SSD}}}Connection",
                  {"startConnector": "x", "endElement": "vehicle", "endConnector": "u_1"})
    elements = system.find("ssd:Elements", NS)
    ET.SubElement(ET.SubElement(elements, f"{{{SSD}}}System", {"name": "inner"}), f"{{{SSD}}}Elements")
    ET.SubElement(elements, f"{{{SSD}}}Component", {"name": "table", "type": "application/x-ssp-table",
                                                    "source": "resources/t.csv"})
    tree.write(p, xml_declaration=True, encoding="utf-8")
    msg = _problems(unpacked)
    assert "ssc:LinearTransformation is not supported" in msg
    assert "element 'inner': ssd:System is not supported" in msg
    assert "component type 'application/x-ssp-table' is not supported" in msg
    assert "connections to the system's own connectors are not supported" in msg


def _connector(folder, comp, conn, **attrs):
    """Change one connector of the SSD (attributes; ``unit=`` on its ssc:Real)."""
    p = folder / "SystemStructure.ssd"
    tree = ET.parse(p)
    c = next(e for e in tree.getroot().iter(f"{{{SSD}}}Component") if e.get("name") == comp)
    k = next(e for e in c.iter(f"{{{SSD}}}Connector") if e.get("name") == conn)
    for a, v in attrs.items():
        if a == "unit":
            k.find("ssc:Real", NS).set("unit", v)
        else:
            k.set(a, v)
    tree.write(p, xml_declaration=True, encoding="utf-8")


def test_connector_mismatch_in_ssd_is_named(unpacked):
    _connector(unpacked, "vehicle", "u_1", kind="output")
    _connector(unpacked, "vehicle", "nu_1", unit="deg/s")
    _connector(unpacked, "vehicle", "u_2", name="thrust_2")
    msg = _problems(unpacked)
    assert "component 'vehicle': connector 'u_1': kind output in the SSD, causality input in the FMU" in msg
    assert "component 'vehicle': connector 'nu_1': unit 'deg/s' in the SSD, 'rad/s' in the FMU" in msg
    assert "component 'vehicle': connector 'thrust_2' (input) is missing from the FMU" in msg


def test_parameter_sets_must_be_named_when_several(unpacked):
    ssv = (unpacked / "resources" / "vehicle.ssv").read_text()
    (unpacked / "resources" / "deep.ssv").write_text(
        ssv.replace('name="initial"', 'name="deep"').replace('name="p0_3">\n      <ssv:Real value="0.0"',
                                                              'name="p0_3">\n      <ssv:Real value="5.0"'))
    _edit(unpacked, '<ssd:ParameterBinding type="application/x-ssp-parameter-set" source="resources/vehicle.ssv" />',
          '<ssd:ParameterBinding type="application/x-ssp-parameter-set" source="resources/vehicle.ssv" />'
          '<ssd:ParameterBinding type="application/x-ssp-parameter-set" source="resources/deep.ssv" />')
    msg = _problems(unpacked)
    assert "element 'vehicle': binds 2 parameter sets ('deep', 'initial')" in msg
    assert "name the one to use" in msg
    system, _ = read_ssp(unpacked, parameter_set="deep")
    assert system.component("vehicle").parameters["p0_3"] == 5.0
    system, _ = read_ssp(unpacked, parameter_set="initial")
    assert system.component("vehicle").parameters["p0_3"] == 0.0
    msg = _problems(unpacked, parameter_set="shallow")
    assert "element 'vehicle': no parameter set named 'shallow' (has 'initial', 'deep')" in msg
    assert "arm1" not in msg  # a component with one parameter set uses it


def test_unknown_parameter_and_missing_fmu_are_named(unpacked):
    ssv = unpacked / "resources" / "arm1.ssv"
    ssv.write_text(ssv.read_text().replace('name="q0_2"', 'name="q0_9"'))
    shutil.move(unpacked / "resources" / "vehicle_controller.fmu", unpacked / "elsewhere.fmu")
    msg = _problems(unpacked)
    assert "element 'arm1': parameter 'q0_9' is not a variable of resources/arm1.fmu" in msg
    assert "element 'vehicle_controller': source resources/vehicle_controller.fmu does not exist" in msg


FOREIGN_SSD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="bench_arm">
  <ssd:System name="arm_on_a_bench">
    <ssd:Elements>
      <ssd:Component name="arm" source="arm.fmu">
        <ssd:ParameterBindings>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="start">
                <ssv:Parameters>
                  <ssv:Parameter name="q0_2"><ssv:Real value="0.3" /></ssv:Parameter>
                  <ssv:Parameter name="n_substeps"><ssv:Integer value="10" /></ssv:Parameter>
                </ssv:Parameters>
              </ssv:ParameterSet>
            </ssd:ParameterValues>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="pd" source="pd.fmu" />
    </ssd:Elements>
    <ssd:Connections>
{connections}
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" />
</ssd:SystemStructureDescription>
"""


def test_a_package_we_did_not_write(paper_fmus, tmp_path):
    """Hand-written as another tool would: no OSP or uvmms annotations, an inline parameter
    set, no connectors declared, FMUs next to the .ssd: one arm on a fixed base (its base
    motion inputs left at 0) under a user's PD holding q = 0 (its references unconnected)."""
    from tests.user_fmus import build_user_pd

    shutil.copy(paper_fmus["arm1"], tmp_path / "arm.fmu")
    # q1's gains are Table 5's: about the vertical axis the arm's inertia is 1.5e-4 kg m^2,
    # and a sampled derivative gain is stable only for K_D H / J < 2
    shutil.copy(build_user_pd(tmp_path / "build", "user_pd_for_foreign_ssp", kp=[5e-3, 0.5, 0.5],
                              kd=[3e-3, 0.05, 0.05]), tmp_path / "pd.fmu")
    cons = []
    for l in (1, 2, 3):
        cons += [("arm", f"q_{l}", "pd", f"q_{l}"), ("arm", f"qd_{l}", "pd", f"qd_{l}"),
                 ("pd", f"tau_{l}", "arm", f"tau_{l}")]
    xml = "\n".join(f'      <ssd:Connection startElement="{a}" startConnector="{b}" endElement="{c}" '
                    f'endConnector="{d}" />' for a, b, c, d in cons)
    ssd = tmp_path / "bench.ssd"
    ssd.write_text(FOREIGN_SSD.format(connections=xml))
    system, exp = read_ssp(ssd)
    assert system.component("arm").parameters == {"q0_2": 0.3, "n_substeps": 10}
    assert exp.step_size is None and exp.stop_time is None and exp.signals == []
    # no step in the package nor a DefaultExperiment in its FMUs (ours declare none: the
    # step is a scenario's; nor does the pythonfmu PD): refused, as a run without a stop time
    with pytest.raises(ValueError, match="no step size in the package .* nor in its FMUs' DefaultExperiment"):
        exp.settings(ssd, system, stop_time=1.0)
    assert exp.settings(ssd, system, step_size=0.01, stop_time=1.0)[0] == 0.01
    with pytest.raises(ValueError, match="no stopTime in ssd:DefaultExperiment; give one"):
        run_ssp(ssd, step_size=0.01)
    res = run_ssp(ssd, step_size=0.01, stop_time=5.0, algorithm="gauss-seidel")
    assert "arm.q_2" in res.columns and "pd.tau_2" in res.columns  # default: every connected output
    t, q2 = res.column("time"), res.column("arm.q_2")
    assert q2[0] == pytest.approx(0.3)
    assert np.max(np.abs(q2[t >= 4.0])) < 0.1 * 0.3  # the PD brought it back (damped oscillation)


def test_cli_validates_a_package(ssp_65, unpacked):
    ok = subprocess.run([sys.executable, "-m", "uvmms", "validate", str(ssp_65)], capture_output=True, text=True,
                        cwd=ROOT, timeout=300)
    assert ok.returncode == 0, ok.stderr
    assert "valid SSP system 'paper_6_5': 11 FMUs, 277 connections, step 0.01 s, 0..55 s" in ok.stdout
    _connector(unpacked, "arm2", "tau_1", kind="output")
    bad = subprocess.run([sys.executable, "-m", "uvmms", "validate", str(unpacked / "SystemStructure.ssd")],
                         capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert bad.returncode == 1
    assert "component 'arm2': connector 'tau_1': kind output in the SSD, causality input in the FMU" in bad.stderr
