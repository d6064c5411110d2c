"""When the host's Python cannot import numpy, instantiating one of our FMUs fails with a
message naming numpy and how to install it (fmus/bootstrap.py), in fmpy, libcosim, Ecos
(ecospy; its libtbb from pip's ``tbb`` on LD_LIBRARY_PATH) and a C host.

numpy is made unimportable for real: a ``sitecustomize`` on the host's PYTHONPATH puts a
finder first in ``sys.meta_path`` that refuses ``numpy`` (what a venv without numpy, or
a broken numpy, gives the FMU: ModuleNotFoundError). fmpy itself needs numpy, so its host
imports fmpy first and then drops numpy from ``sys.modules``: the FMU's own ``import
numpy`` is refused the same way. One small FMU (a 1-joint PID controller); a few seconds."""
import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

pytestmark = pytest.mark.integration
ROOT = Path(__file__).resolve().parents[1]
UNIT = ("joint_controller", "numpy_probe",
        {"joint_types": ["revolute"], "kp": [1.0], "ki": [0.0], "kd": [0.1], "effort_limit": [1.0]})
LIBPYTHON = Path(sysconfig.get_config_var("LIBDIR") or "") / (sysconfig.get_config_var("LDLIBRARY") or "")
BLOCK = '''import sys


class _NoNumpy:
    def find_spec(self, name, path=None, target=None):
        if name == "numpy" or name.startswith("numpy."):
            raise ModuleNotFoundError("No module named 'numpy'", name="numpy")
        return None


sys.meta_path.insert(0, _NoNumpy())
'''
WANT = ("cannot import 'numpy'", "-m pip install numpy")


@pytest.fixture(scope="module")
def probe(tmp_path_factory):
    from fmus.build import UnitSpec, cached_fmu

    tmp = tmp_path_factory.mktemp("nonumpy")
    (tmp / "block").mkdir()
    (tmp / "block" / "sitecustomize.py").write_text(BLOCK)
    return cached_fmu(UnitSpec(*UNIT), tmp / "build"), tmp


def _env(tmp, pythonpath):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH",)}
    env.update(PYTHONPATH=pythonpath, UVMMS_CACHE_DIR=str(tmp / "cache"), UVMMS_NO_JIT="1")
    return env


def test_fmpy_says_numpy_is_missing(probe):
    fmu, tmp = probe
    code = ("import sys\n"
            "from fmpy import extract, read_model_description\n"
            "from fmpy.fmi2 import FMU2Slave\n"
            "md = read_model_description(sys.argv[1])\n"
            "fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(sys.argv[1]), instanceName='probe',\n"
            "                modelIdentifier=md.coSimulation.modelIdentifier)\n"
            "for m in [m for m in sys.modules if m == 'numpy' or m.startswith('numpy.')]:\n"
            "    del sys.modules[m]\n" + BLOCK +
            "fmu.instantiate()\n")
    res = subprocess.run([sys.executable, "-c", code, str(fmu)], cwd=tmp, env=_env(tmp, ""), capture_output=True,
                         text=True, timeout=120)
    assert res.returncode != 0
    assert all(w in res.stderr for w in WANT), res.stderr


def test_libcosim_says_numpy_is_missing(probe):
    pytest.importorskip("libcosimpy")
    fmu, tmp = probe
    code = ("import sys\n"
            "from libcosimpy.CosimExecution import CosimExecution\n"
            "from libcosimpy.CosimSlave import CosimLocalSlave\n"
            "assert 'numpy' not in sys.modules\n"
            "ex = CosimExecution.from_step_size(step_size=int(1e7))\n"
            "print('slave index', ex.add_local_slave(CosimLocalSlave(fmu_path=sys.argv[1], instance_name='probe')))\n")
    res = subprocess.run([sys.executable, "-c", code, str(fmu)], cwd=tmp, env=_env(tmp, str(tmp / "block")),
                         capture_output=True, text=True, timeout=120)
    assert all(w in res.stderr for w in WANT), res.stdout + res.stderr


@pytest.mark.skipif(shutil.which("gcc") is None, reason="no C compiler on this machine")
@pytest.mark.skipif(not sysconfig.get_config_var("Py_ENABLE_SHARED") or not LIBPYTHON.is_file(),
                    reason="this Python has no shared libpython")
def test_a_c_host_says_numpy_is_missing(probe):
    from fmpy import read_model_description

    fmu, tmp = probe
    host = tmp / "fmu_host"
    subprocess.run(["gcc", "-O1", "-o", str(host), str(ROOT / "tests" / "host" / "fmu_host.c"), "-ldl"], check=True)
    md = read_model_description(str(fmu))
    unz = tmp / "unz"
    zipfile.ZipFile(fmu).extractall(unz)
    so = unz / "binaries" / "linux64" / f"{md.coSimulation.modelIdentifier}.so"
    env = _env(tmp, str(tmp / "block") + os.pathsep + sysconfig.get_paths()["purelib"])
    env["PYTHONHOME"] = sys.base_prefix
    res = subprocess.run([str(host), str(LIBPYTHON), str(so), (unz / "resources").as_uri(), md.guid, "0.01", "1",
                          "--"], capture_output=True, text=True, env=env, timeout=120, cwd=tmp)
    assert res.returncode == 4, res.stdout + res.stderr  # fmi2Instantiate failed
    assert all(w in res.stderr for w in WANT), res.stderr


def test_ecos_says_numpy_is_missing(probe):
    """Ecos loads the FMU into its own simulation structure; ecospy itself imports no numpy."""
    fmu, tmp = probe
    lib = os.path.join(sys.prefix, "lib")  # pip's tbb puts libtbb.so.12 there
    env = _env(tmp, str(tmp / "block"))
    env["LD_LIBRARY_PATH"] = os.pathsep.join(filter(None, [lib, os.environ.get("LD_LIBRARY_PATH")]))
    probe_ok = subprocess.run([sys.executable, "-c", "import ecospy"], env=env, capture_output=True, text=True,
                              timeout=60)
    if probe_ok.returncode != 0:
        pytest.skip(f"ecospy cannot load (pip install ecospy==0.7.2 tbb): {probe_ok.stderr[-200:]}")
    code = ("import sys\n"
            "from ecospy import EcosSimulation, EcosSimulationStructure\n"
            "assert 'numpy' not in sys.modules\n"
            "ss = EcosSimulationStructure()\n"
            "try:\n"
            "    ss.add_model('probe', sys.argv[1])\n"
            "    with EcosSimulation(structure=ss, step_size=0.01) as sim:\n"
            "        sim.init()\n"
            "        sim.step(1)\n"
            "except Exception as exc:\n"
            "    print('ecos refused:', exc)\n")
    res = subprocess.run([sys.executable, "-c", code, str(fmu)], cwd=tmp, env=env, capture_output=True, text=True,
                         timeout=120)
    assert all(w in res.stdout + res.stderr for w in WANT), res.stdout + res.stderr
