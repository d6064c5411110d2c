"""What compiles says so (uvmms_physics/_jit.py): the first process of a code version
announces numba's compilation on stderr and, at its end, how many kernels it compiled
and how long that took; kernel_report() (in every run's metadata) lists the kernels
compiled and the ones loaded from numba's cache. A two-kernel module in a temporary
folder keeps each process at about a second."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
KERNELS = '''
from uvmms_physics._jit import njit


@njit
def twice(x):
    return 2.0 * x


@njit
def affine(x):
    return twice(x) + 1.0
'''
RUN = "import json, tiny_kernels; from uvmms_physics._jit import kernel_report; " \
      "assert tiny_kernels.affine(1.5) == 4.0; print(json.dumps(kernel_report()))"


def _run(folder: Path):
    env = {k: v for k, v in os.environ.items() if k not in ("UVMMS_NO_JIT", "NUMBA_DISABLE_JIT", "NUMBA_CACHE_DIR")}
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), str(folder)])
    res = subprocess.run([sys.executable, "-c", RUN], cwd=folder, env=env, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    return json.loads(res.stdout.strip().splitlines()[-1]), res.stderr


def test_compiling_is_announced_and_reported_then_loaded(tmp_path):
    pytest.importorskip("numba")
    (tmp_path / "tiny_kernels.py").write_text(KERNELS)
    first, err = _run(tmp_path)
    assert first["compiled"] == ["tiny_kernels.affine", "tiny_kernels.twice"] and first["loaded"] == []
    assert first["compile_s"] > 0
    lines = [ln for ln in err.splitlines() if ln.startswith("uvmms:")]
    assert len(lines) == 2, err
    assert "compiling the numba kernels" in lines[0] and "tiny_kernels.affine" in lines[0]
    assert lines[1].startswith("uvmms: compiled 2 numba kernels in ")
    second, err = _run(tmp_path)  # a later process: from the cache, silently
    assert second == {"compiled": [], "loaded": ["tiny_kernels.affine"], "compile_s": 0.0}
    assert "uvmms:" not in err
