"""Numba JIT shim.

The kernels are written in the subset of Python that numba compiles (scalar loops over
float64 arrays). With numba installed they run compiled; without it (for example inside
an FMU run by a host that only has numpy) the very same functions run as plain Python,
slower but identical in result. ``UVMMS_NO_JIT=1`` forces the plain-Python path.
"""
from __future__ import annotations

import os

try:  # pragma: no cover - exercised by both environments
    if os.environ.get("UVMMS_NO_JIT") == "1":
        raise ImportError
    import numba as _numba

    HAVE_NUMBA = True
    literal_unroll = _numba.literal_unroll  # a loop over a tuple of arrays of different ranks

    def njit(func=None, **kwargs):
        opts = {"cache": True, "nogil": True, "fastmath": False, "error_model": "numpy"}
        opts.update(kwargs)
        if func is None:
            return lambda f: _numba.njit(**opts)(f)
        return _numba.njit(**opts)(func)

except ImportError:  # pragma: no cover
    HAVE_NUMBA = False

    def literal_unroll(container):
        return container

    def njit(func=None, **kwargs):
        if func is None:
            return lambda f: f
        return func
