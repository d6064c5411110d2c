"""The README's install and quick start, run as written, in a fresh clone.

Honest and as cheap as that allows: a `git clone` of this repository's committed state
(what a user gets), a new virtual environment made by the README's own `python3 -m venv`
(no system site-packages, nothing preinstalled), and the README's `pip install` command
unchanged, resolving and installing every dependency. What makes it cheap is only what a
user's second install has too: pip's own cache of downloaded wheels, and the user cache of
built FMUs (`~/.cache/uvmms`, keyed by content, so the clone's FMUs are found there
when this checkout built the same ones), and the compiled numba kernels of this checkout
copied into the wheel (``UVMMS_PRECOMPILED_FROM``) where the bench's fresh install
compiles them (bench/bench_cold.py). Measured on the 2-core machine: about 25 s for
the install, the whole block in about a minute.
"""
import json
import os
import re
import shutil
import subprocess
import sys

import pytest

from tests.conftest import ROOT

pytestmark = [pytest.mark.slow, pytest.mark.integration]


def readme_quick_start(text: str) -> str:
    """The shell block of the README's "Install and quick start" section."""
    m = re.search(r"^## Install and quick start\n.*?```sh\n(.*?)```", text, re.S | re.M)
    assert m, "README.md has no 'Install and quick start' section with a sh block"
    return m.group(1)


@pytest.mark.skipif(shutil.which("git") is None, reason="needs git")
def test_readme_install_and_quick_start_work_as_written_in_a_fresh_clone(tmp_path):
    clone = tmp_path / "uvmms"
    subprocess.run(["git", "clone", "--quiet", str(ROOT), str(clone)], check=True, timeout=120)
    block = readme_quick_start((clone / "README.md").read_text())
    assert "pip install \".[cosim,plots]\"" in block
    # `python3` is the interpreter this test runs on (its base, not its venv), as a user's would be
    bindir = tmp_path / "bin"
    bindir.mkdir()
    (bindir / "python3").symlink_to(getattr(sys, "_base_executable", sys.executable))
    env = {k: v for k, v in os.environ.items() if k not in ("VIRTUAL_ENV", "PYTHONPATH", "PYTHONHOME")}
    env["PATH"] = f"{bindir}{os.pathsep}{env.get('PATH', '')}"
    # the install compiles the numba kernels into the wheel (setup.py, uvmms/precompile.py); here
    # it copies this checkout's compiled kernels of the same sources instead (as pip's cache stands
    # in for the downloads), which the bench's fresh install (bench/bench_cold.py) does not
    env["UVMMS_PRECOMPILED_FROM"] = str(ROOT)
    r = subprocess.run(["bash", "-e", "-x", "-c", block], cwd=clone, env=env, capture_output=True, text=True,
                       timeout=1800)
    assert r.returncode == 0, (r.stdout[-4000:], r.stderr[-4000:])
    assert (clone / "results" / "pitch.png").read_bytes()[:4] == b"\x89PNG"
    (run,) = [p for p in (clone / "results").iterdir() if p.is_dir()]
    meta = json.loads((run / "metadata.json").read_text())
    assert meta["status"] == "completed" and meta["last_time"] == pytest.approx(30.0)
    # the wheel carried the kernels: the run loaded them from the installed package, and compiled
    # none of those this checkout had compiled for its same sources
    seeded = set()
    for f in ROOT.glob("*/__pycache__/*.nbi"):
        src = f.parent.parent / (f.name.split(".")[0] + ".py")
        mine = clone / src.relative_to(ROOT)
        if mine.is_file() and mine.read_bytes() == src.read_bytes():
            seeded.add(f.name.split(".")[0] + "." + f.name.split(".")[1].rsplit("-", 1)[0])
    kernels = meta["kernels"]
    assert kernels["loaded"] and not set(kernels["compiled"]) & seeded, kernels
    # the plotted signals move: the newcomer sees the arms turn and lift and the vehicle pitch
    import numpy as np
    with open(run / "signals.csv") as fh:
        names = fh.readline().strip().split(",")
        fh.readline()  # units
        rows = np.loadtxt(fh, delimiter=",")
    col = {n: rows[:, i] for i, n in enumerate(names)}
    for name in ("vehicle.pitch", "arm1.q_1", "arm1.q_2"):
        assert np.ptp(col[name]) > np.radians(1.0), (name, np.degrees(np.ptp(col[name])))
    assert np.ptp(col["vehicle.pitch"]) > np.radians(5.0)  # the lifting arms pitch it (about 12 deg by the notes)
    # what the block makes is ignored by git: a user's `git status` stays clean
    st = subprocess.run(["git", "status", "--porcelain"], cwd=clone, capture_output=True, text=True, timeout=60)
    assert st.stdout.strip() == "", st.stdout
    # a user install: the package and its tools, not the test oracle nor the test runner
    probe = subprocess.run([str(clone / ".venv" / "bin" / "python"), "-c",
                            "import importlib.util as u, uvmms, fmpy, matplotlib; "
                            "print(u.find_spec('pinocchio') is None, u.find_spec('pytest') is None, uvmms.__file__)"],
                           capture_output=True, text=True, timeout=120, env=env, cwd=tmp_path)
    no_pin, no_pytest, where = probe.stdout.split()
    assert (no_pin, no_pytest) == ("True", "True"), probe.stderr
    assert where.startswith(str(clone / ".venv"))  # installed, not imported from the clone's source tree
