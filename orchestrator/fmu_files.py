"""FMU and SSP files on disk: a modelDescription read once per file version, and a zip
unpacked once per content into a folder that later processes reuse."""
from __future__ import annotations

import functools
import hashlib
import os
import shutil
import tempfile
import zipfile
from pathlib import Path

CACHE_ROOT = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "uvmms"


def model_description(path):
    """fmpy's ModelDescription of an FMU, parsed once per (file, size, mtime). Callers
    read it, never change it."""
    st = os.stat(path)
    return _model_description(os.path.realpath(path), st.st_size, st.st_mtime_ns)


@functools.lru_cache(maxsize=256)
def _model_description(path: str, size: int, mtime_ns: int):
    from fmpy import read_model_description

    return read_model_description(path)


def variables(path) -> dict:
    """name -> fmpy ModelVariable of an FMU."""
    return {v.name: v for v in model_description(path).modelVariables}


def content_hash(path) -> str:
    h = hashlib.sha1()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()[:20]


def unpack_once(path, root: Path) -> Path:
    """The zip ``path`` unpacked into ``root/<content hash>``, done once: a folder is only
    used once it is complete (unpacked under a temporary name, then renamed), so
    processes running at the same time share it safely."""
    target = Path(root) / content_hash(path)
    if not (target / ".complete").exists():
        Path(root).mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix="unpack-", dir=root))
        with zipfile.ZipFile(path) as z:
            z.extractall(tmp)
        (tmp / ".complete").write_text(os.path.basename(path))
        try:
            os.rename(tmp, target)
        except OSError:  # another process was first, or an incomplete folder is in the way
            if not (target / ".complete").exists():
                shutil.rmtree(target, ignore_errors=True)
                try:
                    os.rename(tmp, target)
                except OSError:
                    pass
            shutil.rmtree(tmp, ignore_errors=True)
    return target
