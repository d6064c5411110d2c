"""The FMUs' code copy given the kernels this installation has already compiled.

An FMU imports its packages from a verified copy in the user's cache
(``<cache>/code/<hash>``, fmus/bootstrap.py), whose numba cache is its own: a process
that hosts only FMUs (libcosim, Ecos, fmpy or a C host in a new process) compiled every
kernel again, once per code version, although the master's process had them compiled in
its own packages (the ``__pycache__`` next to this file's package, which Python and numba
already trust there). numba keys its cache by the sources' content, so those files are
valid for a copy of the same sources at another path.

``seed_code_copy(ROOT, PACKAGES)`` (the master's process, when it takes an FMU from the build cache)
copies this installation's numba cache files into the copy of the same code (made here,
as the bootstrap makes it, if no FMU made it yet) and seals them, the bootstrap's rules
kept: only into a copy that is complete and verified against
these very sources, only while no other process uses it (the copy's lock taken
exclusively, unvouched compiled files deleted first), only numba's files (``.nbi``,
``.nbc``; Python writes its bytecode quickly itself), each written whole under a temporary
name, and the seal written by this process, which wrote them. Where any of that does not
hold, nothing is copied: the FMU's process compiles, as before.
"""
from __future__ import annotations

import fcntl
import os
import shutil
from pathlib import Path


_DONE: list = []  # once per process


def _bootstrap(root: Path):
    """fmus/bootstrap.py as the FMUs run it (a module of its own, from source)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("uvmms_bootstrap_seed", root / "fmus" / "bootstrap.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _numba_files(root: Path, packages) -> dict[str, Path]:
    """{relative name: path} of numba's cache files under the packages' ``__pycache__``."""
    out = {}
    for pkg in packages:
        for d, _, files in os.walk(root / pkg):
            if os.path.basename(d) != "__pycache__":
                continue
            for f in files:
                p = Path(d) / f
                if f.endswith((".nbi", ".nbc")) and p.is_file() and not p.is_symlink():
                    out[p.relative_to(root).as_posix()] = p
    return out


def seed_code_copy(root: Path, packages) -> str | None:
    """Copy this installation's compiled kernels (under ``root``, the ``packages`` the FMUs
    carry: ``build.ROOT``, ``build.PACKAGES``) into the FMUs' code copy of the same sources
    (see the module docstring), once per process. Returns the copy's folder if files were
    copied, else None."""
    if _DONE:
        return None
    _DONE.append(True)
    try:
        return _seed(Path(root), tuple(packages))
    except OSError:
        return None


def _seed(root: Path, packages) -> str | None:
    ours = _numba_files(root, packages)
    if not ours:
        return None
    boot = _bootstrap(root)
    base = boot.cache_base()
    if boot.unsafe(base):
        return None
    import hashlib
    import json

    own = boot.tree(str(root), packages)
    target = Path(base) / hashlib.sha256(json.dumps(sorted(own.items())).encode()).hexdigest()[:24]
    if boot.problem(str(target), own) == "missing":  # the copy the FMUs of these sources will use
        boot._copy(str(root), base, str(target), own)
    missing = {rel: p for rel, p in ours.items() if not (target / rel).exists()}
    if not missing:
        return None
    fd = os.open(target / boot.LOCK, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o600)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            return None  # in use: its FMUs compile what they miss, and seal it
        if boot.problem(str(target), own) is not None:
            return None  # not a verified copy of these sources (the bootstrap copies it again)
        boot.check_compiled(str(target), delete=True)
        for rel, src in missing.items():
            dst = target / rel
            dst.parent.mkdir(exist_ok=True)
            tmp = dst.with_name(f".{dst.name}.{os.getpid()}.seed")
            shutil.copyfile(src, tmp)
            os.replace(tmp, dst)
        boot.seal(str(target))
        return str(target)
    finally:
        os.close(fd)
