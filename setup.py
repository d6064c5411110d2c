"""setuptools' build with one step added: the numba kernels compiled into the built package
(uvmms/precompile.py), so that an install from this source tree (``pip install .``) ships
them and a user's first run does not compile for a minute. Everything else is in
pyproject.toml. Skipped for an editable install (``pip install -e``: ``make setup`` warms
the source tree itself, scripts/warm_cache.py) and with ``UVMMS_PRECOMPILE=0``;
``UVMMS_PRECOMPILED_FROM=CLONE`` copies the compiled kernels of a clone of the same
sources instead of compiling (tests/test_install.py)."""
import os
import subprocess
import sys

from setuptools import setup
from setuptools.command.build_py import build_py


class BuildPyWithKernels(build_py):
    def run(self):
        super().run()
        if getattr(self, "editable_mode", False) or os.environ.get("UVMMS_PRECOMPILE") == "0":
            return
        here = os.path.dirname(os.path.abspath(__file__))
        env = dict(os.environ, PYTHONPATH=os.pathsep.join(
            [os.path.abspath(self.build_lib)] + [p for p in [os.environ.get("PYTHONPATH")] if p]))
        src = os.environ.get("UVMMS_PRECOMPILED_FROM")  # a clone of these sources with its kernels compiled
        subprocess.run([sys.executable, "-m", "uvmms.precompile", "--root", os.path.abspath(self.build_lib),
                        "--project", here] + (["--from", src] if src else []), env=env, check=False)


setup(cmdclass={"build_py": BuildPyWithKernels})
