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

A kernel whose index the copy has already (an FMU process compiled it there for some
argument types) gets the entries it lacks merged in (``merge_index``: numba's index is a
table argument types -> data file; the entries and their data files are added under new
numbers, the copy's own kept), so that kernels this installation compiled after the copy
was first made reach it too: before, only missing files were copied, and an FMU loaded by
libcosim or fmpy in a new process compiled those again (tests/test_docs_examples.py's
libcosim example: 51 s, most of it compiling).
"""
from __future__ import annotations

import fcntl
import itertools
import os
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


def _read_index(path: Path):
    """(stamp, {key: data file name}) of a numba index file, or None (absent, another numba
    version, unreadable). The format is numba's (numba.core.caching.IndexDataCacheFile):
    its version pickled, then the pickled (source stamp, overloads)."""
    import pickle

    import numba

    try:
        with open(path, "rb") as fh:
            if pickle.load(fh) != numba.__version__:
                return None
            stamp, overloads = pickle.loads(fh.read())
    except (OSError, EOFError, pickle.UnpicklingError, ValueError, TypeError, AttributeError, ImportError):
        return None
    return (stamp, overloads) if isinstance(overloads, dict) else None


def _write(src_bytes: bytes, dst: Path) -> None:
    tmp = dst.with_name(f".{dst.name}.{os.getpid()}.seed")
    tmp.write_bytes(src_bytes)
    os.replace(tmp, dst)


def merge_index(src: Path, dst: Path) -> bool:
    """Give the kernel index ``dst`` (in the copy) every entry of ``src`` (this
    installation's index of the same kernel) it lacks, with its data file; ``dst`` taken
    whole from ``src`` when it is missing or stale (another source stamp or numba
    version). Returns whether anything was written."""
    import numba.core.serialize
    import pickle

    ours = _read_index(src)
    if ours is None:
        return False
    theirs = _read_index(dst) if dst.exists() else None
    base = dst.name[:-len(".nbi")]
    if theirs is None or theirs[0] != ours[0]:
        for name in set(ours[1].values()):
            _write((src.parent / name).read_bytes(), dst.parent / name)
        _write(src.read_bytes(), dst)
        return True
    stamp, overloads = theirs
    used, added = set(overloads.values()), False
    for key, name in ours[1].items():
        if key in overloads:
            continue
        new = next(f"{base}.{i}.nbc" for i in itertools.count(1) if f"{base}.{i}.nbc" not in used)
        _write((src.parent / name).read_bytes(), dst.parent / new)
        overloads[key], added = new, True
        used.add(new)
    if added:
        import numba

        _write(pickle.dumps(numba.__version__, protocol=-1) + numba.core.serialize.dumps((stamp, overloads)), dst)
    return added


def _lacking(ours: dict, target: Path) -> dict:
    """The installation's index files whose copy in ``target`` is missing or lacks entries."""
    out = {}
    for rel, p in ours.items():
        if not rel.endswith(".nbi"):
            continue
        theirs = _read_index(target / rel) if (target / rel).exists() else None
        mine = _read_index(p)
        if mine is not None and (theirs is None or theirs[0] != mine[0] or set(mine[1]) - set(theirs[1])):
            out[rel] = p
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
    if not _lacking(ours, target):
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
        for rel, src in _lacking(ours, target).items():
            (target / rel).parent.mkdir(exist_ok=True)
            merge_index(src, target / rel)
        boot.seal(str(target))
        return str(target)
    finally:
        os.close(fd)
