"""Numba JIT shim, and what this process compiled or loaded from numba's cache.

The kernels are written in the subset of Python that numba compiles (scalar loops over
float64 arrays). With numba installed they run compiled; without it (for example inside
an FMU run by a host that only has numpy) the very same functions run as plain Python,
slower but identical in result. ``UVMMS_NO_JIT=1`` forces the plain-Python path.

Compiled kernels are kept in numba's on-disk cache (``cache=True``: the ``__pycache__``
next to the sources; for an FMU, that of its verified code copy, fmus/bootstrap.py), so
only the first process of a code version compiles. That one says so on stderr when it
starts compiling (one line, so a first run that takes a minute is not silent) and, at its
end, how many kernels it compiled and how long that took; ``kernel_report()`` tells which
kernels this process loaded from the cache and which it compiled (run metadata).
"""
from __future__ import annotations

import atexit
import os
import sys
import time

_DISPATCHERS: list = []  # every kernel made by njit in this process
_COMPILE = {"depth": 0, "t0": 0.0, "seconds": 0.0, "announced": False}


def _say(msg: str) -> None:
    try:
        sys.stderr.write(f"uvmms: {msg}\n")
        sys.stderr.flush()
    except Exception:  # no stderr in some embedded interpreters
        pass


def _name(disp) -> str:
    f = disp.py_func
    return f"{f.__module__.rsplit('.', 1)[-1]}.{f.__name__}"


def kernel_report() -> dict:
    """{"compiled": [names], "loaded": [names], "compile_s": s}: the kernels this process
    compiled (a cache miss: no entry for this code and these argument types) and the ones
    it loaded from numba's cache, each as ``module.function``; ``compile_s`` is the wall
    time spent compiling. Kernels not called yet are in neither list."""
    compiled, loaded = [], []
    for d in _DISPATCHERS:
        if d._cache_misses:
            compiled.append(_name(d))
        elif d._cache_hits:
            loaded.append(_name(d))
    return {"compiled": sorted(compiled), "loaded": sorted(loaded), "compile_s": round(_COMPILE["seconds"], 3)}


def _report_at_exit() -> None:
    rep = kernel_report()
    if rep["compiled"]:
        _say(f"compiled {len(rep['compiled'])} numba kernels in {rep['compile_s']:.1f} s; later processes load "
             f"them from the cache ({len(rep['loaded'])} loaded from it here)")


try:  # pragma: no cover - exercised by both environments
    if os.environ.get("UVMMS_NO_JIT") == "1":
        raise ImportError
    import numba as _numba
    from numba.core import event as _event

    from ._jit_cache import install as _install_kernel_tree_stamps

    _install_kernel_tree_stamps()  # a cached kernel is stale when any kernel file changed

    HAVE_NUMBA = True
    literal_unroll = _numba.literal_unroll  # a loop over a tuple of arrays of different ranks

    class _CompileListener(_event.Listener):
        """Times numba's compilations (outermost only: a kernel compiles the kernels it
        calls inside its own) and announces the first one."""

        def on_start(self, event):
            if _COMPILE["depth"] == 0:
                _COMPILE["t0"] = time.perf_counter()
                if not _COMPILE["announced"]:
                    _COMPILE["announced"] = True
                    disp = event.data.get("dispatcher")
                    what = _name(disp) if disp is not None and hasattr(disp, "py_func") else "a kernel"
                    _say(f"compiling the numba kernels of this code version (first use, starting with {what}; "
                         "this can take a minute, once: later runs load them from the cache)")
                    atexit.register(_report_at_exit)
            _COMPILE["depth"] += 1

        def on_end(self, event):
            _COMPILE["depth"] -= 1
            if _COMPILE["depth"] == 0:
                _COMPILE["seconds"] += time.perf_counter() - _COMPILE["t0"]

    _event.register("numba:compile", _CompileListener())  # (install_listener is a context manager)

    def _jit(f, opts):
        d = _numba.njit(**opts)(f)
        _DISPATCHERS.append(d)
        return d

    def njit(func=None, **kwargs):
        opts = {"cache": True, "nogil": True, "fastmath": False, "error_model": "numpy"}
        opts.update(kwargs)
        if func is None:
            return lambda f: _jit(f, opts)
        return _jit(func, opts)

except ImportError:  # pragma: no cover
    HAVE_NUMBA = False

    def literal_unroll(container):
        return container

    def njit(func=None, **kwargs):
        if func is None:
            return lambda f: f
        return func
