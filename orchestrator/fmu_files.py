"""FMU and SSP files on disk: a modelDescription read once per file version, and a zip
unpacked once per content into a folder that later processes reuse.

Unpacking goes through the bounded extractor (orchestrator/archive.py): a bad archive is
refused with one line before anything is written. What an application needs done to an
unpacked copy (for uvmms: pythonfmu 0.7.0's faulty exit destructor dropped from a binary)
is injected with ``register_unpack_hook``; without a hook, an archive is unpacked as it is.
"""
from __future__ import annotations

import functools
import json
import os
import shutil
from pathlib import Path
from typing import Callable

from . import archive
from .store import cache_root, cached_entry, file_sha256

CACHE_ROOT = cache_root()  # unpacked FMUs under fmu/, SSP packages under ssp/


def model_description(path):
    """fmpy's ModelDescription of an FMU, parsed once per (file, size, mtime). Callers
    read it, never change it."""
    st = os.stat(path)
    return _model_description(os.path.realpath(path), st.st_size, st.st_mtime_ns)


@functools.lru_cache(maxsize=256)
def _model_description(path: str, size: int, mtime_ns: int):
    from fmpy import read_model_description

    if not os.path.isdir(path):
        archive.plan(path)  # a bad archive is refused before fmpy reads a member of it
    return read_model_description(path)


def variables(path) -> dict:
    """name -> fmpy ModelVariable of an FMI 2.0 FMU; of an FMI 3.0 FMU, name -> the
    ``orchestrator.unit.Variable`` of each array element as the master sees it
    (``orchestrator.fmi3``: scalars, and uvmms's arrays under their FMI 2.0 names)."""
    md = model_description(path)
    if md.fmiVersion.startswith("3"):
        from .fmi3_description import describe3

        return dict(describe3(md, str(path))[0])
    return {v.name: v for v in md.modelVariables}


def content_hash(path) -> str:
    """sha256 of a file's bytes, cut to 24 hex digits (names an unpacked copy)."""
    return file_sha256(path)[:24]


MANIFEST = ".manifest.json"  # {"files": {member name: [size, sha256]}, "hooks": [...]}, written last
UNPACK_VERSION = "e2"  # part of every unpacked folder's name: bump when fill() changes what it writes

# name -> hook(folder, file names) -> names of the files it changed; run on every copy
# unpacked after registration (their names are part of the copy's folder name)
_HOOKS: dict[str, Callable[[Path, list[str]], list[str]]] = {}


def register_unpack_hook(name: str, hook: Callable[[Path, list[str]], list[str]]) -> None:
    """Have ``hook(folder, names)`` run on every archive this process unpacks from now on,
    after extraction and before the copy is sealed; it returns the names of the files it
    changed (their hashes are taken after it). ``name`` identifies what the hook does
    (bump it when that changes): copies unpacked with and without it are kept apart."""
    _HOOKS[name] = hook


def _hooks_key() -> str:
    import hashlib

    return hashlib.sha256("\n".join(sorted(_HOOKS)).encode()).hexdigest()[:8] if _HOOKS else "plain"


def _pycache(rel: str) -> bool:
    return "__pycache__" in rel.split("/")


def _unpacked_problem(folder: Path) -> str | None:
    """Why an unpacked copy cannot be used ("missing", or the first damaged file), or None.
    Every file the extractor wrote is checked against its size and sha256, opened by the
    names it wrote (never a name the archive chose that was not checked) without following
    links; any other file is unexpected, except Python's bytecode caches, which are not
    trusted: they are deleted (Python writes them again)."""
    try:
        manifest = json.loads((folder / MANIFEST).read_text())
        files = manifest["files"]
    except FileNotFoundError:
        return "missing" if not folder.exists() else "incomplete (no manifest)"
    except (OSError, ValueError, KeyError, TypeError):
        return "its manifest is unreadable"
    for d, dirs, _ in os.walk(folder):
        if "__pycache__" in dirs and not os.path.islink(os.path.join(d, "__pycache__")):
            shutil.rmtree(os.path.join(d, "__pycache__"), ignore_errors=True)
    return archive.check(folder, files, lambda rel: rel == MANIFEST or _pycache(rel))


def unpack_once(path, root: Path) -> Path:
    """The archive ``path`` unpacked into ``root/<content hash>``, done once: a folder is only
    used once it is complete (unpacked under a unique temporary name, then renamed), so
    processes running at the same time share it safely. A copy whose files no longer
    match the archive (truncated, altered, deleted, replaced, added) is unpacked again,
    with a message. A bad archive raises archive.ArchiveError (one line, nothing kept)."""
    archive.plan(path)  # refuse a bad archive before any folder is made

    def fill(folder: Path) -> None:
        if any(check_name == MANIFEST for _, check_name in archive.plan(path)):
            raise archive.ArchiveError(f"{path}: member {MANIFEST!r}: a name this cache reserves")
        files = archive.extract(path, folder)
        for key, hook in sorted(_HOOKS.items()):
            for name in hook(folder, sorted(files)):
                files[name] = [(folder / name).stat().st_size, file_sha256(folder / name)]
        (folder / MANIFEST).write_text(json.dumps({"files": files, "hooks": sorted(_HOOKS)}))

    target = Path(root) / f"{content_hash(path)}-{UNPACK_VERSION}-{_hooks_key()}"
    return cached_entry(target, _unpacked_problem, fill, f"the unpacked copy {target} of {path}", "unpacking it again")
