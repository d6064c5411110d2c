"""The build backend: setuptools' own (``setuptools.build_meta``), with the packages that
compiling the numba kernels at install needs (setup.py, uvmms/precompile.py) asked for
only when that step runs: a wheel built by ``pip install .``. An editable install
(``pip install -e``, ``make setup``: scripts/warm_cache.py compiles in the clone), and a
build with ``UVMMS_PRECOMPILE=0`` or ``UVMMS_PRECOMPILED_FROM`` (copies a clone's kernels),
need none of them (PEP 517's get_requires_for_build_wheel)."""
import os

from setuptools import build_meta as _setuptools
from setuptools.build_meta import *  # noqa: F401,F403  (every other hook unchanged)

# numba and what a short run of the quick start imports; the same pins as the cosim extra
KERNEL_BUILD_REQUIRES = ["numpy>=1.26", "numba>=0.59", "scipy>=1.11", "pyyaml>=6", "fmpy==0.3.32",
                         "pythonfmu==0.7.0"]


def precompiles() -> bool:
    return os.environ.get("UVMMS_PRECOMPILE") != "0" and not os.environ.get("UVMMS_PRECOMPILED_FROM")


def get_requires_for_build_wheel(config_settings=None):
    return _setuptools.get_requires_for_build_wheel(config_settings) + (KERNEL_BUILD_REQUIRES if precompiles() else [])
