"""What starts an FMU's Python code: the bundled packages put on ``sys.path`` from a
verified copy in the user's cache, or from the FMU itself; the slave module imported with
a message naming what is missing when that fails.

Every FMU carries this file (``resources/fmus/bootstrap.py``); its generated slave script
(fmus/build.py) runs it from source, before anything of the packages is imported, so it
uses only the standard library and nothing else of ``fmus``.

Why a copy: hosts unpack an FMU into a new folder on every run (libcosim, OMSimulator),
and numba keeps compiled kernels next to their sources, so every run compiled them again
(20-40 s). The packages are copied once per content into ``<cache>/code/<hash>`` and
imported from there. Whatever is imported from that copy is code this user runs, so:

* the cache directory is used only when no other user can write it (created 0700;
  refused when it or a folder above it belongs to another user or is group/world-writable
  without the sticky bit, e.g. a ``/tmp/$USER/...`` someone else created first); then the
  FMU imports its own code, with a message;
* every file of the copy is compared by sha256 with the FMU's own file before use; a
  copy with a file changed (even to the same size), missing or added is copied again,
  with a message;
* compiled files (``__pycache__``: Python bytecode, numba's cache, itself a pickle) are
  trusted only when sealed: the process that wrote them records their sha256 when it
  exits (``.pycache-seal.json``); any other one, or one that changed, is deleted (Python
  and numba make it again) by a process that has the copy to itself (a lock); while
  other processes use the copy, a process that finds an unsealed file (perhaps theirs,
  being written) runs the FMU's own code instead, this once. A host that never finalises
  Python (a C host) seals nothing: its runs compile again, nothing unverified is run.
"""
from __future__ import annotations

import atexit
import hashlib
import json
import os
import shutil
import stat
import sys
import tempfile

SEAL = ".pycache-seal.json"
COMPLETE = ".complete"
LOCK = ".in-use"  # flock: shared while a process imports from the copy, exclusive to clean it


def _process_state():
    """The state of the code cache in this process, one for every FMU in it: each FMU runs
    its own copy of this file as a module of its own (fmus/build.py keys it by the FMU's
    folder), so module globals would be per FMU. Per FMU, a second FMU of the same code
    found the copy's lock held (by the first FMU's descriptor, which flock counts as
    another holder), saw the compiled files the first one had just written (unsealed until
    exit) and ran its own unpacked code, compiling its kernels on every run."""
    import types

    st = sys.modules.get(STATE)
    if st is None:
        st = types.ModuleType(STATE)
        st.homes, st.sealing, st.locks = {}, set(), {}
        st = sys.modules.setdefault(STATE, st)
    return st


STATE = "uvmms-bootstrap-state-1"  # bump when the meaning of the shared state changes
_S = _process_state()
_HOMES: dict = _S.homes  # FMU resources folder -> the folder its packages are imported from
_SEALING: set = _S.sealing  # copies whose seal is written at exit
_LOCKS: dict = _S.locks  # copy -> open descriptor of its lock file, held for the life of the process


def say(msg: str) -> None:
    try:
        sys.stderr.write(f"uvmms: {msg}\n")
        sys.stderr.flush()
    except Exception:  # no stderr in some embedded interpreters
        pass


def _sha256(path: str) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def _pycache(rel: str) -> bool:
    return "__pycache__" in rel.split("/")


def tree(root: str, packages) -> dict:
    """{relative name: sha256} of every file of the packages under ``root``, their
    ``__pycache__`` folders left out."""
    out = {}
    for pkg in packages:
        for d, dirs, files in os.walk(os.path.join(root, pkg)):
            dirs[:] = sorted(x for x in dirs if x != "__pycache__")
            for f in sorted(files):
                p = os.path.join(d, f)
                out[os.path.relpath(p, root).replace(os.sep, "/")] = _sha256(p)
    return out


def cache_base() -> str:
    """``$UVMMS_CODE_CACHE``, else ``<uvmms cache>/code`` (``$UVMMS_CACHE_DIR``, else
    ``$XDG_CACHE_HOME/uvmms``, else ``~/.cache/uvmms``)."""
    return os.environ.get("UVMMS_CODE_CACHE") or os.path.join(os.environ.get("UVMMS_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"), "uvmms"), "code")


def unsafe(path: str) -> str | None:
    """Why ``path`` (made 0700 where missing) is not a directory only this user can
    change, or None. (The same rules as orchestrator/store.py's secure_dir, which an FMU
    cannot import.)"""
    path = os.path.abspath(path)
    missing = []
    p = path
    while not os.path.lexists(p):
        missing.append(p)
        p = os.path.dirname(p)
    for d in reversed(missing):
        try:
            os.mkdir(d, 0o700)
        except FileExistsError:
            pass
    uid = os.geteuid()
    st = os.lstat(path)
    if stat.S_ISLNK(st.st_mode) or not stat.S_ISDIR(st.st_mode):
        return f"{path} is not a directory of its own (a symlink or a file)"
    if st.st_uid != uid:
        return f"{path} is owned by uid {st.st_uid}, not by this user (uid {uid})"
    if st.st_mode & 0o022:
        return f"{path} is writable by group or others (mode {stat.S_IMODE(st.st_mode):04o})"
    p = os.path.dirname(path)
    while True:
        st = os.stat(p)
        if st.st_uid not in (uid, 0):
            return f"the folder above it, {p}, is owned by uid {st.st_uid}"
        if st.st_mode & 0o022 and not st.st_mode & stat.S_ISVTX:
            return f"the folder above it, {p}, is writable by group or others without the sticky bit"
        if os.path.dirname(p) == p:
            return None
        p = os.path.dirname(p)


def problem(target: str, own: dict) -> str | None:
    """Why the copy ``target`` differs from the FMU's own files ``own`` (outside
    ``__pycache__``), or None."""
    if not os.path.exists(os.path.join(target, COMPLETE)):
        return "missing"
    seen = set()
    for d, dirs, files in os.walk(target):
        for f in files + [x for x in dirs if os.path.islink(os.path.join(d, x))]:
            p = os.path.join(d, f)
            rel = os.path.relpath(p, target).replace(os.sep, "/")
            if rel in (COMPLETE, SEAL, LOCK) or _pycache(rel):
                continue
            if rel not in own:
                return f"{rel} is not one of the FMU's files"
            if os.path.islink(p) or not os.path.isfile(p):
                return f"{rel} is not a regular file"
            if _sha256(p) != own[rel]:
                return f"{rel} differs from the FMU's own copy"
            seen.add(rel)
    lost = sorted(set(own) - seen)
    return f"{lost[0]} is missing" if lost else None


def check_compiled(target: str, delete: bool) -> bool:
    """Whether every file under a ``__pycache__`` of ``target`` is vouched for by its seal
    (sealed, and unchanged since). With ``delete``, the others are deleted (Python and numba
    make them again), with a message when a sealed one changed."""
    try:
        with open(os.path.join(target, SEAL)) as fh:
            seal = json.load(fh)
        if not isinstance(seal, dict):
            seal = {}
    except (OSError, ValueError):
        seal = {}
    changed, clean = [], True
    for d, dirs, files in os.walk(target):
        if os.path.basename(d) != "__pycache__":
            continue
        for f in files + [x for x in dirs if os.path.islink(os.path.join(d, x))]:
            p = os.path.join(d, f)
            rel = os.path.relpath(p, target).replace(os.sep, "/")
            ok = not os.path.islink(p) and os.path.isfile(p) and rel in seal and _sha256(p) == seal[rel]
            if not ok:
                clean = False
                if rel in seal:
                    changed.append(rel)
                if delete:
                    try:
                        (shutil.rmtree if os.path.isdir(p) and not os.path.islink(p) else os.unlink)(p)
                    except OSError:
                        pass
    if changed:
        say(f"the compiled file {changed[0]} of the cached code {target} changed since it was written "
            f"({len(changed)} such); " + ("deleted, it is made again" if delete else
                                          "not using the cache in this process"))
    return clean


def _use(target: str) -> bool:
    """Whether this process may import from the verified copy ``target``: alone (no other
    process holds its lock), it deletes every compiled file the seal does not vouch for;
    while others use it, unvouched files may be theirs, being written: then only a copy
    whose compiled files are all vouched for is used (else the FMU's own code, this once).
    The lock is held (shared) until the process ends."""
    import fcntl

    fd = os.open(os.path.join(target, LOCK), os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o600)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            check_compiled(target, delete=True)
            ok = True
        except BlockingIOError:
            fcntl.flock(fd, fcntl.LOCK_SH)
            ok = check_compiled(target, delete=False)
        if not ok:
            os.close(fd)
            return False
        fcntl.flock(fd, fcntl.LOCK_SH)
        _LOCKS[target] = fd
        return True
    except BaseException:
        if target not in _LOCKS:
            os.close(fd)
        raise


def seal(target: str) -> None:
    """Record the sha256 of every compiled file of ``target`` (at the end of the process
    that wrote them)."""
    out = {}
    for d, _, files in os.walk(target):
        if os.path.basename(d) != "__pycache__":
            continue
        for f in files:
            p = os.path.join(d, f)
            if not os.path.islink(p) and os.path.isfile(p) and not f.endswith(".tmp"):
                out[os.path.relpath(p, target).replace(os.sep, "/")] = _sha256(p)
    tmp = os.path.join(target, f".{SEAL}.{os.getpid()}.tmp")
    try:
        with open(tmp, "w") as fh:
            json.dump(out, fh)
        os.replace(tmp, os.path.join(target, SEAL))
    except OSError:
        pass


def _copy(here: str, base: str, target: str, own: dict) -> None:
    tmp = tempfile.mkdtemp(prefix="copy-", dir=base)
    try:
        for rel in own:
            dst = os.path.join(tmp, rel)
            os.makedirs(os.path.dirname(dst), exist_ok=True)
            shutil.copyfile(os.path.join(here, rel), dst)
        if problem_of_files(tmp, own):  # the FMU's folder changed while copying
            return
        open(os.path.join(tmp, COMPLETE), "w").close()
        os.chmod(tmp, 0o755)
        try:
            os.rename(tmp, target)
        except OSError:  # another process was first
            pass
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def problem_of_files(root: str, own: dict) -> bool:
    return any(_sha256(os.path.join(root, rel)) != h for rel, h in own.items())


def code_home(here: str, packages) -> str:
    """The folder the FMU in ``here`` (its resources) imports its packages from: the
    verified copy in the cache, or ``here`` itself."""
    home = _HOMES.get(here)
    if home is not None:
        return home
    own = tree(here, packages)
    digest = hashlib.sha256(json.dumps(sorted(own.items())).encode()).hexdigest()[:24]
    base = cache_base()
    home = here
    try:
        why = unsafe(base)
        if why:
            say(f"not using the code cache: {why}; another user could put code into it. The FMU runs its own "
                "copy (numba compiles on every run). Set UVMMS_CACHE_DIR to a directory only you can write")
        else:
            target = os.path.join(base, digest)
            for _ in range(3):
                why = problem(target, own)
                if why is None:
                    break
                if why != "missing":
                    say(f"the cached code {target} is damaged ({why}); copying it again")
                    old = f"{target}.old-{os.getpid()}-{os.urandom(4).hex()}"
                    try:
                        os.rename(target, old)
                    except OSError:
                        pass
                    shutil.rmtree(old, ignore_errors=True)
                _copy(here, base, target, own)
            if why is None and (target in _LOCKS or _use(target)):
                home = target
                if target not in _SEALING:
                    _SEALING.add(target)
                    atexit.register(seal, target)
    except OSError as exc:
        say(f"not using the code cache {base} ({exc}); the FMU runs its own copy")
    _HOMES[here] = home
    return home


def start(here: str, packages, module: str):
    """Put the packages of the FMU in ``here`` on sys.path and import its slave module
    ``module``; an ImportError names the missing module and how to install it."""
    # A host that ran another of our FMUs and deleted its folder (fmpy's simulate_fmu
    # does) still has the bundled packages imported from there: drop those, import ours.
    for name in [n for n in sys.modules if n.split(".")[0] in packages]:
        if not os.path.exists(getattr(sys.modules[name], "__file__", None) or "/"):
            del sys.modules[name]
    home = code_home(here, packages)
    # First on sys.path, even if there already: the host (pythonfmu's binary) puts each FMU's
    # resources folder, which holds the same packages, in front of it, and a package first
    # imported by a later FMU (uvmms_control by the controllers) would come from that
    # unpacked folder, whose compiled files are not kept (numba compiled on every run).
    if sys.path[:1] != [home]:
        while home in sys.path:
            sys.path.remove(home)
        sys.path.insert(0, home)
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as exc:
        missing = exc.name or "?"
        top = missing.split(".")[0]
        exe = sys.executable if os.path.basename(sys.executable or "").startswith("python") else \
            f"python{sys.version_info[0]}.{sys.version_info[1]}"
        hint = (f"install it into that interpreter (prefix {sys.prefix}): {exe} -m pip install {top}"
                if top not in packages else "the FMU's own packages are incomplete: rebuild the FMU")
        msg = (f"this FMU's Python code cannot import {missing!r} ({type(exc).__name__}: {exc}) in the host's "
               f"Python {sys.version.split()[0]}; {hint}")
        say(msg)
        raise ImportError(msg, name=exc.name) from None
