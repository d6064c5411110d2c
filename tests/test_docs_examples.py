"""Every example (``python`` and ``sh`` code block) of docs/ runs in the tests as written.

Each block is named here by its file and first line, with how it is run: in this test
(``RUN``: as written, in one working folder with the repository's systems/, scenarios/
and studies/, where ``.venv/bin/uvmms`` and ``venv/bin/uvmms`` run this tree's CLI, the
blocks of one file in order, so that one builds what the next uses), by another test
(``ELSEWHERE``: which one), or not (``NOT_RUN``: why it cannot run on a test machine).
A block that is in none of the three fails ``test_every_example_is_accounted_for``: a new
example must say how it is tested."""
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import ROOT

BLOCK = re.compile(r"^[ \t]*```(python|sh)\n(.*?)^[ \t]*```", re.S | re.M)

# (file, first line) -> what the block needs besides the repository ("ecospy", "libcosim", None)
RUN = {
    ("one-fmu.md", ".venv/bin/uvmms build-fmus systems/paper_uvmms.yaml build/fmus   # vehicle.fmu, arm1.fmu ... arm4.fmu"):
        None,
    ("urdf.md", "uvmms export-urdf systems/bluerov2_heavy.yaml --out bluerov2.urdf"): None,
    ("fmi-tools.md", ".venv/bin/uvmms export-ssp scenarios/paper_6_5.yaml paper_6_5.ssp"): None,
    ("fmi-tools.md", ".venv/bin/uvmms build-fmus systems/paper_uvmms.yaml build/fmus3 --fmi 3   # vehicle.fmu, arm1.fmu ..."):
        None,
    ("fmi-tools.md", "import fmpy"): None,
    ("fmi-tools.md", ".venv/bin/uvmms run scenarios/paper_6_5.yaml --fmi 3 --stop 0.5 --out results/fmi3"): None,
    ("fmi-tools.md", ".venv/bin/uvmms run-ssp paper_6_5.ssp --stop 5               # the package's settings, to 5 s"):
        None,
    ("fmi-tools.md", ".venv/bin/uvmms run-ssp paper_6_5.ssp --engine libcosim --stop 5               # SystemStructure.ssd"):
        "libcosimpy",
    ("fmi-tools.md", "import os"): "libcosimpy",
    ("fmi-tools.md", 'export LD_PRELOAD=$(python3 -c "import sysconfig, os; print(os.path.join('): None,
    ("fmi-tools.md", 'export PYTHONHOME=$(python3 -c "import sys; print(sys.base_prefix)")'): None,
    ("fmi-tools.md", "from OMSimulator import OMSimulator"): "OMSimulator",
    ("one-fmu.md", "from ecospy import EcosSimulation"): "ecospy",
    ("system-file.md", "import uvmms_physics as up"): None,
    ("scenario-file.md", "import tempfile"): None,
}
ELSEWHERE = {
    ("external-control.md", "python -m uvmms_bridge.paper_clients tcp://127.0.0.1:5600 tcp://127.0.0.1:5601 "
     "tcp://127.0.0.1:5602 tcp://127.0.0.1:5603 tcp://127.0.0.1:5604"):
        "tests/test_bridge.py::test_python_and_c_clients_each_in_its_own_process_equal_the_in_process_controllers",
    ("external-control.md", "uvmms run scenarios/paper_6_5.yaml --external vehicle_controller=tcp://127.0.0.1:5600 \\"):
        "tests/test_bridge.py::test_cli_run_with_a_killed_client_says_failed_and_keeps_the_rows",
    ("external-control.md", "cd clients/c && make        # gcc -std=c11 -O2 -ffp-contract=off joint_pid_client.c -lzmq"):
        "tests/test_bridge.py::c_client (the fixture builds it with these flags)",
    ("master.md", "import numpy as np"): "tests/test_unit_interface.py::test_the_example_of_docs_master_md_runs_as_written",
    ("one-fmu.md", "import numpy as np"): "tests/test_tools.py::test_one_fmu_examples_in_the_docs_run_and_match_the_library",
    ("one-fmu.md", "from libcosimpy.CosimExecution import CosimExecution"):
        "tests/test_tools.py::test_one_fmu_examples_in_the_docs_run_and_match_the_library",
}
NOT_RUN = {
    ("external-control.md", "import numpy as np"):
        "needs a master waiting at the endpoint; tests/test_bridge.py serves 6.5 with uvmms_bridge/paper_clients.py, "
        "which is this class",
    ("viewers.md", "uvmms run scenarios/paper_6_6.yaml --stop 5 --out results"):
        "the run folder's name carries its time stamp (<stamp>); tests/test_export.py exports a 6.6 run both ways",
    ("viewers.md", "ros2 bag info results/paper_6_6-intermediate-<stamp>/rosbag2"): "needs a ROS 2 install",
    ("scenario-file.md", "from uvmms_control import load_scenario, run_monolithic, SampledController"):
        "the whole 55 s monolithic run of scenario 6.5 (2 min here; tests/test_scenarios_monolithic.py runs the "
        "paper scenarios monolithically)",
    ("studies.md", "dask scheduler --port 8786                                        # on the head node"):
        "needs a Dask cluster on a host named head-node",
    ("studies.md", "from dask_jobqueue import SLURMCluster          # or PBSCluster"): "needs a SLURM cluster",
    ("urdf.md", "uvmms import-urdf my_arm.urdf.xacro --base-link arm_base --tip-link jaws \\"):
        "needs the reader's own URDF (my_arm.urdf.xacro); tests/test_urdf.py imports the repository's URDFs",
    ("studies.md", '.venv/bin/pip install ".[study]"   # dask[distributed], pyarrow (Parquet); as the README installs the others'):
        "installs into the environment and starts whole Monte Carlo studies (minutes; tests/test_study_dask.py runs "
        "the same commands on small studies)",
    ("studies.md", "from uvmms.study import load_study, run_study"):
        "a whole Monte Carlo study (minutes; tests/test_study_dask.py runs run_study on small studies)",
    ("studies.md", "uvmms study studies/bluerov2_added_mass.yaml --out results/bluerov2_added_mass"):
        "a whole Monte Carlo study (minutes)",
    ("bluerov2.md", ".venv/bin/uvmms validate systems/bluerov2_heavy.yaml"):
        "three whole BlueROV2 runs (minutes; tests/test_bluerov2.py runs these scenarios)",
    ("bluerov2.md", "from uvmms_control import load_scenario, run_monolithic"):
        "a whole BlueROV2 run both ways (minutes; tests/test_bluerov2.py compares them)",
}


def blocks():
    """[(file, first line, language, code)] of every example in docs/, in file order."""
    out = []
    for f in sorted((ROOT / "docs").rglob("*.md")):
        for m in BLOCK.finditer(f.read_text()):
            code = m[2]  # (a block inside a list item is indented: the indent is dropped)
            indent = min((len(l) - len(l.lstrip()) for l in code.splitlines() if l.strip()), default=0)
            code = "\n".join(l[indent:] for l in code.splitlines()) + "\n"
            out.append((str(f.relative_to(ROOT / "docs")), code.splitlines()[0], m[1], code))
    return out


def test_every_example_is_accounted_for():
    found = {(f, first) for f, first, _, _ in blocks()}
    listed = set(RUN) | set(ELSEWHERE) | set(NOT_RUN)
    assert found - listed == set(), "examples in docs/ that no test runs (add them to RUN)"
    assert listed - found == set(), "examples listed here that the docs no longer have"


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    d = tmp_path_factory.mktemp("docs-examples")
    for name in ("systems", "scenarios", "studies"):
        (d / name).symlink_to(ROOT / name)
    for venv in (".venv", "venv"):
        (d / venv / "bin").mkdir(parents=True)
        exe = d / venv / "bin" / "uvmms"
        exe.write_text(f'#!/bin/sh\nexec "{sys.executable}" -m uvmms "$@"\n')
        exe.chmod(0o755)
    return d


def _env(workdir):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")])))
    env["PATH"] = os.pathsep.join([str(workdir / ".venv" / "bin"), env.get("PATH", "")])  # a bare `uvmms` too
    lib = os.path.join(sys.prefix, "lib")  # pip's tbb wheel puts libtbb.so.12 there (Ecos)
    env["LD_LIBRARY_PATH"] = os.pathsep.join(filter(None, [lib, env.get("LD_LIBRARY_PATH")]))
    return env


ORDERED = [b for b in blocks() if (b[0], b[1]) in RUN]
# what a block uses that another block makes: the FMUs (one-fmu.md), the package (fmi-tools.md)
ORDERED.sort(key=lambda b: (b[0] not in ("one-fmu.md", "fmi-tools.md"), "ecospy" in b[3], b[0] != "one-fmu.md"))


@pytest.mark.integration
@pytest.mark.slow
@pytest.mark.parametrize("doc,first,lang,code", ORDERED, ids=[f"{b[0]}:{b[1][:40]}" for b in ORDERED])
def test_example_runs_as_written(workdir, doc, first, lang, code):
    need = RUN[(doc, first)]
    env = _env(workdir)
    if need and subprocess.run([sys.executable, "-c", f"import {need}"], env=env, capture_output=True).returncode:
        pytest.skip(f"{need} is not installed")
    if lang == "python":
        cmd = [sys.executable, "-c", code]
    else:
        cmd = ["bash", "-euo", "pipefail", "-c", code]
    res = subprocess.run(cmd, cwd=workdir, env=env, capture_output=True, text=True, timeout=900)
    assert res.returncode == 0, f"docs/{doc}: {first}\n{res.stdout[-2000:]}\n{res.stderr[-3000:]}"
