"""The FMUs' code copy gets the kernels this installation compiled even when it has an
index of its own for them (fmus/code_seed.py, merge_index): numba's index of a kernel is a
table argument types -> data file, and the copy's table gains the entries it lacks, its
own kept, so a new process there loads every signature and compiles none. A one-kernel
module in two temporary folders (an "installation" and a "copy") keeps each process at
about a second."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from fmus.code_seed import merge_index

ROOT = Path(__file__).resolve().parents[1]
KERNEL = '''
from uvmms_physics._jit import njit


@njit
def twice(x):
    return 2 * x
'''


def _run(folder: Path, calls: str) -> dict:
    """kernel_report() of a new process that calls ``calls`` (``tiny.twice(...)`` ...)."""
    env = {k: v for k, v in os.environ.items() if k not in ("UVMMS_NO_JIT", "NUMBA_DISABLE_JIT", "NUMBA_CACHE_DIR")}
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), str(folder)])
    code = f"import json, tiny; from uvmms_physics._jit import kernel_report; {calls}; print(json.dumps(kernel_report()))"
    res = subprocess.run([sys.executable, "-c", code], cwd=folder, env=env, capture_output=True, text=True,
                         timeout=120)
    assert res.returncode == 0, res.stderr
    return json.loads(res.stdout.strip().splitlines()[-1])


def test_merge_adds_the_signatures_the_copy_lacks_and_keeps_its_own(tmp_path):
    pytest.importorskip("numba")
    inst, copy = tmp_path / "installation", tmp_path / "copy"
    for d in (inst, copy):
        d.mkdir()
        (d / "tiny.py").write_text(KERNEL)
    assert _run(inst, "tiny.twice(1); tiny.twice(1.5)")["compiled"] == ["tiny.twice"]  # int64, float64
    assert _run(copy, "tiny.twice(1j)")["compiled"] == ["tiny.twice"]  # complex128, the copy's own
    (src,) = inst.glob("__pycache__/tiny.twice-*.nbi")
    dst = copy / "__pycache__" / src.name
    assert merge_index(src, dst)
    assert len(list(copy.glob("__pycache__/tiny.twice-*.nbc"))) == 3  # one data file per signature
    rep = _run(copy, "assert (tiny.twice(1), tiny.twice(1.5), tiny.twice(1j)) == (2, 3.0, 2j)")
    assert rep == {"compiled": [], "loaded": ["tiny.twice"], "compile_s": 0.0}
    assert not merge_index(src, dst)  # nothing left to add
    # a copy without an index of its own takes the installation's whole
    fresh = tmp_path / "fresh"
    fresh.mkdir()
    (fresh / "tiny.py").write_text(KERNEL)
    (fresh / "__pycache__").mkdir()
    assert merge_index(src, fresh / "__pycache__" / src.name)
    assert _run(fresh, "tiny.twice(1); tiny.twice(1.5)")["compiled"] == []
