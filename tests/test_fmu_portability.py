"""Every FMU a scenario uses passes `fmpy validate`, declares units, descriptions and
output dependencies, and runs from a temporary folder in a fresh virtual environment that
holds only numpy and fmpy (no numba, no pythonfmu, not this project): there the physics
kernels run as plain Python and must give the same numbers."""
import json
import os
import subprocess
import sys
import textwrap
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy.validation import validate_fmu

import uvmms_physics as up
from uvmms_cosim.scenario_run import scenario_system
from tests.conftest import PAPER_SYSTEM, ROOT
from uvmms_control import load_scenario
from uvmms_physics.units import ArmUnit

pytestmark = pytest.mark.integration


@pytest.fixture(scope="module")
def scenario_fmus():
    sc = load_scenario(ROOT / "scenarios" / "paper_6_6.yaml")
    return scenario_system(sc).units  # plant, references (with IK), vehicle and joint controllers


def test_all_fmus_validate_and_describe_every_variable(scenario_fmus):
    assert {"vehicle", "arm1", "references", "vehicle_controller", "arm1_controller"} <= set(scenario_fmus)
    for name, path in scenario_fmus.items():
        assert validate_fmu(str(path)) == [], name
        root = ET.fromstring(zipfile.ZipFile(path).read("modelDescription.xml"))
        units = {u.get("name") for u in root.iter("Unit")}
        svs = list(root.find("ModelVariables"))
        outputs = {i + 1 for i, sv in enumerate(svs) if sv.get("causality") == "output"}
        declared = {int(u.get("index")) for u in root.find("ModelStructure/Outputs")}
        assert declared == outputs, name
        for sv in svs:
            assert sv.get("description"), (name, sv.get("name"))
            real = sv.find("Real")
            if real is not None:
                assert real.get("unit") in units, (name, sv.get("name"))
        for u in root.find("ModelStructure/Outputs"):
            assert "dependencies" in u.attrib, (name, u.get("index"))
        assert root.find("CoSimulation").get("canGetAndSetFMUstate") == "true"
        assert root.find("DefaultExperiment") is None, name  # the step is a scenario's (one FMU serves every one)
        initial = {int(u.get("index")) for u in root.find("ModelStructure/InitialUnknowns")}
        assert outputs <= initial, name  # every output is computable in initialization mode
        assert root.get("generationTool") == "PythonFMU 0.7.0", name  # one pinned version
    modules = {name: zipfile.ZipFile(path).read("resources/slavemodule.txt").decode().strip()
               for name, path in scenario_fmus.items()}
    assert len(set(modules.values())) == len(modules), modules  # one module name per FMU type


def test_direct_feedthrough_is_declared(scenario_fmus):
    """The manipulator's M_a depends on no input (state only), its bias wrench b on the base
    motion, and its joint accelerations on the base acceleration too."""
    from fmpy import read_model_description

    md = read_model_description(str(scenario_fmus["arm1"]))
    deps = {o.variable.name: {d.name for d in o.dependencies} for o in md.outputs}
    assert deps["Ma_11"] == set()
    assert "vA_1" in deps["b_1"] and "aA_1" not in deps["b_1"]
    assert "aA_1" in deps["qdd_1"]
    assert deps["q_1"] == set()


VENV_ALL = textwrap.dedent("""
    import sys
    import numpy as np
    from fmpy import simulate_fmu
    for fmu in sys.argv[1:]:
        res = simulate_fmu(fmu, start_time=0.0, stop_time=0.02, step_size=0.01, output_interval=0.01)
        assert len(res) == 3, fmu
        for name in res.dtype.names:
            assert np.all(np.isfinite(res[name])), (fmu, name)
        print("ran", fmu)
""")

VENV_SCRIPT = textwrap.dedent("""
    import json, sys
    import numpy as np
    from fmpy import simulate_fmu
    try:
        import numba  # noqa: F401
        raise SystemExit("numba must not be installed here")
    except ImportError:
        pass
    fmu, out = sys.argv[1], sys.argv[2]
    res = simulate_fmu(fmu, start_time=0.0, stop_time=0.1, step_size=0.01, output_interval=0.01,
                       start_values={"q0_2": 0.3, "qd0_3": 0.5, "n_substeps": 2},
                       output=["q_1", "q_2", "q_3", "qd_1", "qd_2", "qd_3", "b_6"])
    json.dump({n: res[n].tolist() for n in res.dtype.names}, open(out, "w"))
""")


def test_fmu_runs_in_fresh_venv_with_only_numpy_and_fmpy(tmp_path, paper_fmus, scenario_fmus):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    py = venv / "bin" / "python"
    r = subprocess.run([str(py), "-m", "pip", "install", "-q", "numpy", "fmpy==0.3.32"], capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr[-2000:]
    run_dir = tmp_path / "elsewhere"
    run_dir.mkdir()
    fmu = run_dir / "arm2.fmu"
    fmu.write_bytes(paper_fmus["arm2"].read_bytes())
    (run_dir / "run.py").write_text(VENV_SCRIPT)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    r = subprocess.run([str(py), "run.py", str(fmu), "out.json"], cwd=run_dir, capture_output=True, text=True,
                       env=env, timeout=600)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    got = json.loads((run_dir / "out.json").read_text())
    # every other kind of unit runs there too (vehicle, references with IK, controllers)
    others = []
    (run_dir / "all").mkdir()
    for name, path in scenario_fmus.items():
        target = run_dir / "all" / f"{name}.fmu"
        target.write_bytes(path.read_bytes())
        others.append(str(target))
    (run_dir / "run_all.py").write_text(VENV_ALL)
    r = subprocess.run([str(py), "run_all.py", *others], cwd=run_dir, capture_output=True, text=True, env=env,
                       timeout=900)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    assert r.stdout.count("ran ") == len(others)
    # the same unit in this process (compiled kernels): identical to rounding (measured
    # exactly 0; 1e-12 allows another CPU's fused multiply-adds in one of the two)
    ref = ArmUnit(up.load_system_file(PAPER_SYSTEM), "arm2", np.array([0, 0.3, 0, 0, 0, 0.5]), n_substeps=2)
    for k in range(10):
        ref.step(0.01)
    want = np.concatenate([ref.q, ref.qd])
    last = np.array([got[n][-1] for n in ("q_1", "q_2", "q_3", "qd_1", "qd_2", "qd_3")])
    assert got["time"][-1] == pytest.approx(0.1)
    assert np.max(np.abs(last - want)) < 1e-12
    assert abs(last[1] - 0.3) > 1e-3  # it swung
