"""The on-disk cache: folders published whole, in directories only their user can write.

Location: ``$UVMMS_CACHE_DIR``, else ``$XDG_CACHE_HOME/uvmms``, else ``~/.cache/uvmms``
(read at every call, so a process can point its children elsewhere). Every entry is a
folder published whole: filled under a unique temporary name in the same parent, then
renamed into place (atomic), so processes building or unpacking the same entry at the
same time never see a half-written one and the first to finish wins. Entries carry
content hashes; a damaged entry is moved aside and made again, and a message says so.

Whatever a cache holds is run or read later as if it were the original, so a cache
directory is used only when no other user can change it (``secure_dir``): created with
mode 0700, refused when it (or a folder above it) is owned by another user or writable
by group or others (a sticky folder such as ``/tmp`` above it is fine: nobody else can
rename what is ours inside it).
"""
from __future__ import annotations

import hashlib
import logging
import os
import shutil
import stat
import tempfile
from pathlib import Path
from typing import Callable

log = logging.getLogger("uvmms.cache")


class UnsafeDirectory(OSError):
    """A cache directory another user could write (names the directory and why)."""


def cache_root() -> Path:
    """The root of the user's cache (see the module docstring)."""
    env = os.environ.get("UVMMS_CACHE_DIR")
    if env:
        return Path(env)
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "uvmms"


def _unsafe(st: os.stat_result, own: bool) -> str | None:
    uid = os.geteuid()
    if own:
        if st.st_uid != uid:
            return f"owned by uid {st.st_uid}, not by this user (uid {uid})"
        if st.st_mode & 0o022:
            return f"writable by group or others (mode {stat.S_IMODE(st.st_mode):04o})"
        return None
    if st.st_uid not in (uid, 0):
        return f"owned by uid {st.st_uid} (neither this user nor root)"
    if st.st_mode & 0o022 and not st.st_mode & stat.S_ISVTX:
        return f"writable by group or others without the sticky bit (mode {stat.S_IMODE(st.st_mode):04o})"
    return None


def secure_dir(path) -> Path:
    """``path`` as a directory only this user can change: missing folders are created
    with mode 0700; UnsafeDirectory when it is a symlink, is owned by another user or is
    group/world-writable, or when a folder above it lets another user replace it."""
    path = Path(os.path.abspath(path))
    missing = []
    p = path
    while not os.path.lexists(p):
        missing.append(p)
        p = p.parent
    for d in reversed(missing):
        try:
            os.mkdir(d, 0o700)
        except FileExistsError:
            pass
    st = os.lstat(path)
    if stat.S_ISLNK(st.st_mode) or not stat.S_ISDIR(st.st_mode):
        raise UnsafeDirectory(f"cache directory {path}: not a directory of its own (a symlink or a file); "
                              "use a directory you created (UVMMS_CACHE_DIR)")
    why = _unsafe(st, own=True)
    if why:
        raise UnsafeDirectory(f"cache directory {path}: {why}; another user could put code into it. "
                              f"Use a directory only you can write (chmod go-w, or another UVMMS_CACHE_DIR)")
    for parent in path.parents:
        why = _unsafe(os.stat(parent), own=False)
        if why:
            raise UnsafeDirectory(f"cache directory {path}: the folder above it, {parent}, is {why}; "
                                  "another user could replace the cache. Use a directory only you can write")
    return path


def file_sha256(path) -> str:
    """sha256 (hex) of a file's bytes, read in 1 MB pieces."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def temp_name(path: Path) -> Path:
    """A unique name next to ``path`` for writing it whole before ``os.replace`` (no two
    processes or threads get the same; created with the usual permissions, unlike mkstemp's
    0600)."""
    path = Path(path)
    return path.with_name(f".{path.name}.{os.getpid()}-{os.urandom(4).hex()}.tmp")


def note(msg: str) -> None:
    """Tell the user that a cache entry was damaged and is made again (stderr by default)."""
    log.warning("uvmms: %s", msg)


def new_entry(parent: Path, prefix: str) -> Path:
    """A fresh folder with a unique name under ``parent`` (a secure directory), to fill
    and then publish."""
    secure_dir(parent)
    return Path(tempfile.mkdtemp(prefix=f".{prefix}-tmp-", dir=parent))


def discard(path: Path) -> None:
    """Move a (damaged or stale) entry out of the way atomically, then delete it."""
    trash = Path(f"{path}.old-{os.getpid()}-{os.urandom(4).hex()}")
    try:
        os.rename(path, trash)
    except FileNotFoundError:
        return
    except OSError:
        trash = path
    shutil.rmtree(trash, ignore_errors=True)


def publish(tmp: Path, target: Path) -> bool:
    """Rename the filled folder ``tmp`` to ``target``. False (and ``tmp`` deleted) when
    another process published ``target`` first."""
    try:
        os.chmod(tmp, 0o755)  # mkdtemp made it 0700; the parent keeps others out anyway
        os.rename(tmp, target)
        return True
    except OSError:  # target exists (not empty): another process was first
        shutil.rmtree(tmp, ignore_errors=True)
        return False


def cached_entry(target: Path, problem: Callable[[Path], str | None], fill: Callable[[Path], None],
                 what: str, again: str) -> Path:
    """The cache folder ``target``, made once: ``problem(target)`` says why it cannot be
    used ("missing", or what is damaged) or None; ``fill(folder)`` fills a fresh folder,
    published as ``target``. A damaged entry is discarded and made again with the message
    "<what> is damaged (<why>); <again>". The parent must be a secure directory."""
    secure_dir(target.parent)
    for _ in range(3):
        why = problem(target)
        if why is None:
            return target
        if why != "missing":
            note(f"{what} is damaged ({why}); {again}")
            discard(target)
        tmp = new_entry(target.parent, target.name)
        try:
            fill(tmp)
            if publish(tmp, target):
                return target  # just made and published: nothing to verify
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    raise OSError(f"cannot make the cache entry {target}: it is damaged again each time")
