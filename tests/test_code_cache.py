"""The code an FMU runs comes from the FMU itself or from a cached copy verified file by
file (fmus/bootstrap.py): injected code never runs in a plain fmpy host (a process that
has neither our tree on its path nor anything of ours imported).

One small FMU (a 1-joint PID controller) is built into a fresh cache, then simulated by
fmpy in a new process after each tampering: a same-size edit of a cached source, a forged
bytecode file (the header of the real one, so Python would accept it), an added module
that would shadow numpy, and a cache directory other users can write. Every injected
statement creates a marker file if it runs; none may. UVMMS_NO_JIT=1 keeps each run at
about a second (the numba caches are compiled files like the bytecode, same rule)."""
import marshal
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.integration
UNIT = ("joint_controller", "tamper_controller",
        {"joint_types": ["revolute"], "kp": [1.0], "ki": [0.0], "kd": [0.1], "effort_limit": [1.0]})
MODULE = "fmus/controllers/joint_controller.py"
SIM = "import sys, fmpy; r = fmpy.simulate_fmu(sys.argv[1], stop_time=0.03, step_size=0.01); print('rows', len(r))"


@pytest.fixture(scope="module")
def fmu(tmp_path_factory):
    from fmus.build import UnitSpec, cached_fmu

    cache = tmp_path_factory.mktemp("buildcache")
    return cached_fmu(UnitSpec(*UNIT), cache)


def _run(fmu, cache, cwd):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "UVMMS_CODE_CACHE", "PYTHONDONTWRITEBYTECODE")}
    env.update(UVMMS_CACHE_DIR=str(cache), UVMMS_NO_JIT="1")
    res = subprocess.run([sys.executable, "-c", SIM, str(fmu)], cwd=cwd, env=env, capture_output=True, text=True,
                         timeout=120)
    assert res.returncode == 0 and "rows" in res.stdout, res.stderr
    return res.stderr


def _copy(cache: Path) -> Path:
    (entry,) = [p for p in (cache / "code").iterdir() if not p.name.startswith(".")]
    return entry


def _inject_same_size(path: Path, marker: Path):
    """Append a statement creating ``marker`` and take as many letters out of the module
    docstring: the file keeps its size (all the old check looked at)."""
    src = path.read_bytes()
    stmt = f"\nopen({str(marker)!r}, 'w').close()\n".encode()
    start = src.index(b'"""') + 3
    end = src.index(b'"""', start)
    letters = [i for i in range(start, end) if chr(src[i]).isalpha()][:len(stmt)]
    assert len(letters) == len(stmt)
    drop = set(letters)
    out = bytes(b for i, b in enumerate(src) if i not in drop) + stmt
    assert len(out) == len(src)
    path.write_bytes(out)


def test_injected_code_never_runs(fmu, tmp_path):
    cache = tmp_path / "cache"
    marker = tmp_path / "INJECTED"
    assert "code cache" not in _run(fmu, cache, tmp_path)  # first run: copied and sealed
    copy = _copy(cache)
    original = (copy / MODULE).read_bytes()

    # 1. a same-size edit of a cached source file
    _inject_same_size(copy / MODULE, marker)
    err = _run(fmu, cache, tmp_path)
    assert not marker.exists()
    assert f"{MODULE} differs from the FMU's own copy" in err and "copying it again" in err
    assert (_copy(cache) / MODULE).read_bytes() == original

    # 2. a forged bytecode file: the real one's header (source mtime and size), injected code
    copy = _copy(cache)
    (pyc,) = (copy / "fmus/controllers/__pycache__").glob("joint_controller.*.pyc")
    head = pyc.read_bytes()[:16]
    code = compile(original.decode() + f"\nopen({str(marker)!r}, 'w').close()\n", str(copy / MODULE), "exec")
    pyc.write_bytes(head + marshal.dumps(code))
    err = _run(fmu, cache, tmp_path)
    assert not marker.exists()
    assert re.search(r"compiled file fmus/controllers/__pycache__/joint_controller\.\S+\.pyc .* changed", err), err
    assert pyc.read_bytes()[16:] != marshal.dumps(code)  # written again by Python

    # 3. an added module that would shadow numpy (the copy comes first on sys.path)
    (_copy(cache) / "numpy.py").write_text(f"open({str(marker)!r}, 'w').close()\n")
    err = _run(fmu, cache, tmp_path)
    assert not marker.exists() and "numpy.py is not one of the FMU's files" in err

    # 4. an unsealed compiled file put next to the real ones is deleted, not loaded
    copy = _copy(cache)
    extra = copy / "fmus/controllers/__pycache__/stray.cpython-311.pyc"
    extra.write_bytes(head + marshal.dumps(code))
    _run(fmu, cache, tmp_path)
    assert not extra.exists() and not marker.exists()


def test_a_cache_other_users_can_write_is_not_used(fmu, tmp_path):
    """A code cache in a group/world-writable directory (a /tmp/$USER/uvmms another user
    created first): refused with a message; the FMU runs its own code, and what was planted
    in that directory never runs."""
    shared = tmp_path / "shared"
    shared.mkdir()
    shared.chmod(0o777)
    marker = tmp_path / "INJECTED"
    (shared / "code").mkdir()
    (shared / "code").chmod(0o777)
    err = _run(fmu, shared, tmp_path)
    assert "not using the code cache" in err and "writable by group or others" in err
    assert not [p for p in (shared / "code").iterdir()]  # nothing copied there
    assert not marker.exists()


TWO = r"""
import json, sys
from fmpy import extract, instantiate_fmu, read_model_description
fmu = sys.argv[1]
md = read_model_description(fmu)
first = instantiate_fmu(extract(fmu), md, fmi_type="CoSimulation")
# a package the first FMU did not import (as the vehicle FMU does not import uvmms_control,
# which the controller FMUs after it do): imported by the second FMU, from its own folder
for name in [n for n in sys.modules if n.split(".")[0] == "uvmms_control" or n.startswith("fmus.controllers")]:
    del sys.modules[name]
second = instantiate_fmu(extract(fmu), md, fmi_type="CoSimulation")
homes = sorted({v for n, m in sys.modules.items() if n.startswith("uvmms-bootstrap") for v in
                (getattr(m, "homes", None) or getattr(m, "_HOMES", {})).values()})
print(json.dumps({"homes": homes, "late": sys.modules["uvmms_control"].__file__}))
"""


def test_fmus_of_one_code_in_one_process_share_the_verified_copy(fmu, tmp_path):
    """Two FMUs of the same code in one process (two unpacked folders, as an SSP run has
    one per unit) both import from the one verified copy, also a package that only the
    second one imports: before, the second found the first one's compiled files unsealed
    and ran its unpacked code, and the host put each FMU's folder first on sys.path, so
    numba compiled the controllers' kernels again on every run of an SSP package."""
    import json

    cache = tmp_path / "cache"
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "UVMMS_CODE_CACHE", "PYTHONDONTWRITEBYTECODE")}
    env.update(UVMMS_CACHE_DIR=str(cache), UVMMS_NO_JIT="1")
    res = subprocess.run([sys.executable, "-c", TWO, str(fmu)], cwd=tmp_path, env=env, capture_output=True,
                         text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout.strip().splitlines()[-1])
    copy = str(_copy(cache))
    assert out["homes"] == [copy]
    assert out["late"].startswith(copy + os.sep), out


def test_a_new_fmu_process_loads_the_kernels_this_installation_compiled(fmu, tmp_path, monkeypatch):
    """The master's process seeds the FMUs' code copy with the numba cache of its own
    packages (fmus/code_seed.py): an FMU then run by fmpy in a new process (as libcosim,
    Ecos or a C host run one) loads its kernels instead of compiling them again, and what
    was seeded is sealed (so the bootstrap's checks keep it)."""
    pytest.importorskip("numba")
    import json

    from fmus import code_seed
    from fmus.build import UnitSpec, cached_fmu, slave_type

    u = UnitSpec(*UNIT)
    s = slave_type(u)(instance_name="warm")  # this tree's kernels of the unit, compiled or loaded here
    s.setup(0.0)
    s.enter_init()
    s.exit_init()
    # every variable read, as fmpy's run reads them: the torque output's kernel (pid_torque) is
    # compiled here too, also in a tree whose cache is cold (reading one variable compiled only
    # pid_advance, and the new process then compiled pid_torque)
    assert s.step_to(0.0, 0.01) and s.get_reals(list(range(len(s.r))))
    cache = tmp_path / "cache"
    monkeypatch.setenv("UVMMS_CACHE_DIR", str(cache))
    monkeypatch.delenv("UVMMS_CODE_CACHE", raising=False)
    monkeypatch.setattr(code_seed, "_DONE", [])
    assert cached_fmu(u, fmu.parent.parent) == fmu  # from the build cache (no build); seeds the (new) copy
    copy = _copy(cache)
    seeded = sorted(p.name for p in copy.rglob("__pycache__/*.nb*"))
    assert any(n.endswith(".nbi") for n in seeded) and any(n.endswith(".nbc") for n in seeded)
    seal = json.loads((copy / ".pycache-seal.json").read_text())
    assert all(rel.rsplit("/", 1)[-1] in seeded for rel in seal) and len(seal) == len(seeded)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "UVMMS_CODE_CACHE", "UVMMS_NO_JIT")}
    env.update(UVMMS_CACHE_DIR=str(cache), NUMBA_DEBUG_CACHE="1")
    res = subprocess.run([sys.executable, "-c", SIM, str(fmu)], cwd=tmp_path, env=env, capture_output=True,
                         text=True, timeout=300)
    assert res.returncode == 0 and "rows" in res.stdout, res.stderr[-3000:]
    assert "compiling the numba kernels" not in res.stderr, res.stderr[-3000:]
    assert "data saved" not in res.stdout + res.stderr and "data loaded" in res.stdout + res.stderr
