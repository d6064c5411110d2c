"""A cached kernel never outlives a change of a kernel it calls (uvmms_physics/_jit_cache.py).

Numba stamps a cache entry with its own file only, so a caller in kernels.py kept running the
old code of a changed hydro.py. Two tiny kernel files laid out as uvmms_physics/hydro.py and
uvmms_physics/kernels.py of a temporary tree, loaded in fresh processes (about a second each):
after hydro.py changes, the caller returns the new value; with numba's own locator (the
control) it returns the stale one, which shows the check can fail."""
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from uvmms_physics import _jit_cache

ROOT = Path(__file__).resolve().parents[1]
HYDRO = '''
from uvmms_physics._jit import njit


@njit
def g():
    return {value}
'''
KERNELS = '''
from uvmms_physics._jit import njit
from fake_hydro import g


@njit
def f():
    return g() + 1.0
'''
RUN = textwrap.dedent('''
    import importlib.util, sys
    def load(name, path):
        spec = importlib.util.spec_from_file_location(name, path)
        m = importlib.util.module_from_spec(spec)
        sys.modules[name] = m
        spec.loader.exec_module(m)
        return m
    load("fake_hydro", sys.argv[1] + "/uvmms_physics/hydro.py")
    print(load("fake_kernels", sys.argv[1] + "/uvmms_physics/kernels.py").f())
''')

pytest.importorskip("numba")


def _tree(tmp: Path, value: float) -> Path:
    pkg = tmp / "uvmms_physics"
    pkg.mkdir(parents=True, exist_ok=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "hydro.py").write_text(HYDRO.format(value=value))
    (pkg / "kernels.py").write_text(KERNELS)
    return tmp


def _f(tree: Path, numba_own: bool = False) -> float:
    env = {k: v for k, v in os.environ.items()
           if k not in ("UVMMS_NO_JIT", "NUMBA_DISABLE_JIT", "NUMBA_CACHE_DIR", "NUMBA_CACHE_LOCATOR_CLASSES")}
    env["PYTHONPATH"] = str(ROOT)
    if numba_own:
        env["NUMBA_CACHE_LOCATOR_CLASSES"] = "InTreeCacheLocator"
    res = subprocess.run([sys.executable, "-c", RUN, str(tree)], env=env, capture_output=True, text=True, timeout=180)
    assert res.returncode == 0, res.stderr
    return float(res.stdout.strip().splitlines()[-1])


def test_a_change_of_a_called_kernel_recompiles_its_caller(tmp_path):
    tree = _tree(tmp_path / "ours", 1.0)
    assert _f(tree) == 2.0
    assert list((tree / "uvmms_physics" / "__pycache__").glob("kernels.f-*.nbi")), "the caller was not cached"
    (tree / "uvmms_physics" / "hydro.py").write_text(HYDRO.format(value=5.0))
    assert _f(tree) == 6.0
    # the control: numba's own per-file stamp loads the caller's stale code
    own = _tree(tmp_path / "numba_own", 1.0)
    assert _f(own, numba_own=True) == 2.0
    (own / "uvmms_physics" / "hydro.py").write_text(HYDRO.format(value=5.0))
    assert _f(own, numba_own=True) == 2.0


def test_every_kernel_file_is_listed():
    """KERNEL_FILES names each first-party module that defines numba kernels."""
    using = set()
    for pkg in ("uvmms_physics", "uvmms_control", "uvmms_environment", "uvmms_sensors", "uvmms", "uvmms_cosim",
                "uvmms_bridge", "fmus", "orchestrator"):
        for p in (ROOT / pkg).rglob("*.py"):
            text = p.read_text()
            if "@njit" in text or "njit(" in text:
                using.add(p.relative_to(ROOT).as_posix())
    assert using <= set(_jit_cache.KERNEL_FILES), sorted(using - set(_jit_cache.KERNEL_FILES))


def test_the_digest_follows_content_and_tree(tmp_path):
    a = _tree(tmp_path / "a", 1.0)
    b = _tree(tmp_path / "b", 1.0)
    assert _jit_cache.kernel_digest(str(a)) == _jit_cache.kernel_digest(str(b))  # same files, other place
    (b / "uvmms_physics" / "hydro.py").write_text(HYDRO.format(value=3.0))
    assert _jit_cache.kernel_digest(str(a)) != _jit_cache.kernel_digest(str(b))
    assert _jit_cache.tree_of(str(a / "uvmms_physics" / "kernels.py")) == (str(a), "uvmms_physics/kernels.py")
    assert _jit_cache.tree_of(str(a / "uvmms_physics" / "spatial.py")) is None
