"""Numba's on-disk cache made to notice a change in any kernel source, not only its own file.

Numba stamps a cached kernel with the content hash of the one file that defines it. A kernel
inlines the kernels it calls from other files (``kernels.py`` calls ``hydro.fossen_wrench``;
``unit_kernels.py`` calls ``kernels.py``) and bakes in their module-level constants, so after
an edit of ``hydro.py`` numba would load the old machine code of every caller and run the old
physics without a word (numba's documented limitation, its issues #1833 and #9483).

``install()`` puts two cache locators in front of numba's own. For a file of
``KERNEL_FILES`` they behave exactly as numba's (same cache folder, ``NUMBA_CACHE_DIR``
respected) except the stamp: one digest over all the kernel files of the same code tree, so a
change to any of them makes every kernel of that tree recompile once. Files outside the list
(user code, benches) keep numba's own locators. An FMU's verified code copy is its own tree:
its digest is that of its own files, equal to the installed package's when the files are.
``NUMBA_CACHE_LOCATOR_CLASSES`` (numba's own override) still wins over these.
"""
from __future__ import annotations

import hashlib
import os

# Every first-party module that defines numba kernels (tests/test_jit_cache.py checks that this
# list names each file of the packages that uses ``njit``), relative to the tree's root.
KERNEL_FILES = (
    "uvmms_physics/_jit.py",
    "uvmms_physics/hydro.py",
    "uvmms_physics/kernels.py",
    "uvmms_physics/layout.py",
    "uvmms_physics/unit_kernels.py",
    "uvmms_control/control_kernels.py",
    "uvmms_control/ik_kernels.py",
    "uvmms_environment/tether.py",
)
_BY_NAME = {}  # "uvmms_physics/kernels.py" -> its place in KERNEL_FILES
for _i, _rel in enumerate(KERNEL_FILES):
    _BY_NAME[_rel] = _i

_DIGESTS: dict = {}  # (root, stamps of the files) -> digest


def tree_of(py_file: str):
    """(root, relative path) when ``py_file`` is one of KERNEL_FILES of some code tree, else None."""
    path = os.path.abspath(py_file)
    pkg_dir, name = os.path.split(path)
    root, pkg = os.path.split(pkg_dir)
    rel = f"{pkg}/{name}"
    if rel not in _BY_NAME:
        return None
    return root, rel


def kernel_digest(root: str) -> bytes:
    """sha256 over the names and contents of the kernel files present under ``root``."""
    stamps = []
    for rel in KERNEL_FILES:
        p = os.path.join(root, rel)
        try:
            st = os.stat(p)
        except OSError:
            continue
        stamps.append((rel, st.st_mtime_ns, st.st_size))
    key = (root, tuple(stamps))
    d = _DIGESTS.get(key)
    if d is None:
        h = hashlib.sha256()
        for rel, _m, _s in stamps:
            with open(os.path.join(root, rel), "rb") as f:
                data = f.read()
            h.update(rel.encode() + b"\0" + hashlib.sha256(data).digest())
        d = h.digest()
        _DIGESTS[key] = d
    return d


def _tree_stamped(base):
    """A subclass of numba locator ``base`` that claims only kernel files and stamps them
    with the tree's digest."""

    class Locator(base):
        def get_source_stamp(self):
            root, _rel = tree_of(self._py_file)
            return ("uvmms-kernel-tree", kernel_digest(root))

        @classmethod
        def from_function(cls, py_func, py_file):
            if tree_of(py_file) is None:
                return None
            return super().from_function(py_func, py_file)

    Locator.__name__ = Locator.__qualname__ = f"KernelTree{base.__name__.lstrip('_')}"
    return Locator


def install() -> bool:
    """Put the tree-stamped locators first in numba's list (once). False when this numba's
    cache classes are not the ones expected (then numba's own per-file stamps apply)."""
    try:
        from numba.core import caching
    except ImportError:  # pragma: no cover
        return False
    impl = getattr(caching, "CacheImpl", None) or getattr(caching, "_CacheImpl", None)
    user = getattr(caching, "UserProvidedCacheLocator", None) or getattr(caching, "_UserProvidedCacheLocator", None)
    tree = getattr(caching, "InTreeCacheLocator", None) or getattr(caching, "_InTreeCacheLocator", None)
    if impl is None or user is None or tree is None or not isinstance(getattr(impl, "_locator_classes", None), list):
        return False
    if any(getattr(c, "_uvmms_tree", False) for c in impl._locator_classes):
        return True
    mine = []
    for base in (user, tree):
        cls = _tree_stamped(base)
        cls._uvmms_tree = True
        mine.append(cls)
    impl._locator_classes[:0] = mine
    return True
