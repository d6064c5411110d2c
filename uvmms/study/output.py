"""The study's output folder: held by one study at a time (a lock), and every file written
into it named when it cannot be written (a full disk, a file-size limit, a folder turned
read-only): ``StudyOutputError`` says which file and why, in one line."""
from __future__ import annotations

import contextlib
import os
from pathlib import Path

LOCK = "study.lock"  # in the output folder; left there (an flock is released when its holder ends)


class StudyOutputError(OSError):
    """A file of the study's output cannot be written, or the folder is another study's."""


@contextlib.contextmanager
def writing(path: Path):
    """Re-raise an OSError of writing ``path`` as a StudyOutputError naming it."""
    try:
        yield
    except StudyOutputError:
        raise
    except OSError as exc:
        raise StudyOutputError(f"{path}: cannot write it: {exc.strerror or exc}"
                               + (f" [Errno {exc.errno}]" if exc.errno else "")) from None


class OutputLock:
    """An exclusive ``flock`` on ``<out>/study.lock`` for as long as the study runs: a second
    study into the same folder is refused at once (two studies there would interleave their
    runs in one runs.jsonl and overwrite each other's tables). The lock ends with its
    process, so a killed study leaves no stale lock."""

    def __init__(self, out: Path):
        self.path = Path(out) / LOCK
        self.fd: int | None = None

    def __enter__(self):
        try:
            import fcntl
        except ImportError:  # not POSIX: no lock (said in docs/studies.md)
            return self
        with writing(self.path):
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            try:
                holder = os.read(fd, 64).decode(errors="replace").strip() or "?"
            finally:
                os.close(fd)
            raise StudyOutputError(f"--out {self.path.parent}: another study is writing there (pid {holder}, "
                                   f"lock {self.path}); wait for it to end or choose another --out") from None
        with writing(self.path):
            os.ftruncate(fd, 0)
            os.write(fd, f"{os.getpid()}\n".encode())
        self.fd = fd
        return self

    def __exit__(self, *exc):
        if self.fd is not None:
            os.close(self.fd)  # releases the flock
            self.fd = None
        return False
