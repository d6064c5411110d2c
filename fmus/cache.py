"""The user's cache of uvmms: built FMUs, unpacked FMUs and SSP packages, the FMUs' code.

The machinery (location, secure directories, entries published whole, damaged entries
made again with a message) is the orchestrator's generic store (orchestrator/store.py),
shared so that the FMU build cache and the orchestrator's unpacked copies follow one set
of rules. The FMUs' code cache is kept by the bootstrap each FMU carries (fmus/bootstrap.py),
which runs inside the FMU and imports nothing of this.
"""
from __future__ import annotations

from orchestrator.store import (UnsafeDirectory, cache_root, cached_entry, discard, file_sha256, log, new_entry,
                                note, publish, secure_dir, temp_name)

__all__ = ["UnsafeDirectory", "cache_root", "cached_entry", "discard", "file_sha256", "log", "new_entry", "note",
           "publish", "secure_dir", "temp_name"]
