"""A bounded zip extractor for FMUs (.fmu) and SSP packages (.ssp).

Every member of an archive is checked before the first byte is written, from the zip's
central directory: its name (relative, no ``..``, no drive or backslash, no control
characters, no two members naming one file), its type (regular files and folders only:
no symlink, device, FIFO or socket entries), its declared size, its compression ratio,
the number of members and their declared total. A bad archive is refused with an
``ArchiveError`` naming the file, the member and the rule; nothing is written. A member
whose data does not match its header (more bytes, another CRC-32) is caught while it is
written: zipfile reads no more than the declared size, so the bytes written never exceed
the declared total, which is itself bounded by ``Limits.total``.

Files are created with ``O_EXCL | O_NOFOLLOW`` under folders this module created itself in
a fresh destination, so no member can be written outside it. ``manifest`` lists every file
written with its size and sha256: the only names a later check (``check``) looks at,
each opened relative to the folder without following links and read only when it is a
regular file (a FIFO or device put in its place is reported, never read).
"""
from __future__ import annotations

import hashlib
import os
import stat
import zipfile
import zlib
from dataclasses import dataclass
from pathlib import Path

CHUNK = 1 << 20


class ArchiveError(ValueError):
    """An archive refused: ``<file>: <member>: <rule>`` on one line."""


@dataclass(frozen=True)
class Limits:
    """Bounds of one archive (our FMUs: ~4 MB, ~300 members, deflate ratio below 10)."""

    members: int = 20_000
    member: int = 1 << 30  # bytes of one member, uncompressed
    total: int = 2 << 30  # bytes of all members, uncompressed
    ratio: float = 200.0  # uncompressed / compressed size of a member ...
    ratio_above: int = 1 << 20  # ... for members larger than this (small files compress well)


LIMITS = Limits()


def check_name(name: str) -> str:
    """The member name as a relative POSIX path, or ValueError saying what is wrong."""
    if not name:
        raise ValueError("empty name")
    if any(ord(c) < 32 or c == "\x7f" for c in name):
        raise ValueError("control character in the name")
    if "\\" in name:
        raise ValueError("backslash in the name (expected '/' separators)")
    if name.startswith("/"):
        raise ValueError("absolute name")
    if len(name) > 1 and name[1] == ":":
        raise ValueError("drive letter in the name")
    parts = name.rstrip("/").split("/")
    if any(p in ("", ".", "..") for p in parts):
        raise ValueError("'..', '.' or an empty component in the name")
    return "/".join(parts)


def _member_type(info: zipfile.ZipInfo) -> str | None:
    """Why a member is not a plain file or folder, or None."""
    mode = info.external_attr >> 16
    if info.create_system == 3 and mode:  # Unix attributes
        kind = stat.S_IFMT(mode)
        if kind == stat.S_IFLNK:
            return "a symbolic link (not extracted)"
        if kind and kind not in (stat.S_IFREG, stat.S_IFDIR):
            return "a device, FIFO or socket entry (not extracted)"
    if info.flag_bits & 0x1:
        return "encrypted"
    return None


def plan(path, limits: Limits = LIMITS) -> list[tuple[zipfile.ZipInfo, str]]:
    """(member, checked name) of every member of the archive ``path``; ArchiveError if any
    rule fails. Reads only the central directory."""
    try:
        z = zipfile.ZipFile(path)
    except (zipfile.BadZipFile, OSError) as exc:
        raise ArchiveError(f"{path}: not a readable zip archive ({exc})") from None
    with z:
        infos = z.infolist()
    if len(infos) > limits.members:
        raise ArchiveError(f"{path}: {len(infos)} members, at most {limits.members} allowed")
    out, seen, total = [], {}, 0
    for info in infos:
        try:
            name = check_name(info.filename)
        except ValueError as exc:
            raise ArchiveError(f"{path}: member {info.filename!r}: {exc}") from None
        why = _member_type(info)
        if why:
            raise ArchiveError(f"{path}: member {info.filename!r} is {why}")
        key = name.casefold()
        if key in seen:
            raise ArchiveError(f"{path}: members {seen[key]!r} and {info.filename!r} name the same file")
        seen[key] = info.filename
        if info.is_dir():
            out.append((info, name))
            continue
        if info.file_size > limits.member:
            raise ArchiveError(f"{path}: member {info.filename!r} declares {info.file_size} bytes, "
                               f"at most {limits.member} allowed")
        if info.file_size > limits.ratio_above and info.file_size > limits.ratio * max(info.compress_size, 1):
            raise ArchiveError(f"{path}: member {info.filename!r} compresses {info.file_size / max(info.compress_size, 1):.0f}:1 "
                               f"({info.file_size} bytes from {info.compress_size}), at most {limits.ratio:.0f}:1 "
                               "allowed (a zip bomb?)")
        total += info.file_size
        if total > limits.total:
            raise ArchiveError(f"{path}: members declare more than {limits.total} bytes in all")
        out.append((info, name))
    # a file and a folder of one name, or a file used as a folder
    files = {n.casefold() for i, n in out if not i.is_dir()}
    for _, n in out:
        parts = n.casefold().split("/")
        for k in range(1, len(parts)):
            if "/".join(parts[:k]) in files:
                raise ArchiveError(f"{path}: member {n!r} lies under a member that is a file")
    return out


def _open_dir(root_fd: int, parts: list[str], create: bool) -> int:
    """A descriptor of the folder root/parts..., never following a link (created if asked)."""
    fd = os.dup(root_fd)
    try:
        for p in parts:
            if create:
                try:
                    os.mkdir(p, 0o755, dir_fd=fd)
                except FileExistsError:
                    pass
            nfd = os.open(p, os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW, dir_fd=fd)
            os.close(fd)
            fd = nfd
        return fd
    except BaseException:
        os.close(fd)
        raise


def extract(path, dest, limits: Limits = LIMITS) -> dict[str, list]:
    """Extract the archive ``path`` into the folder ``dest`` (new, or empty);
    returns the manifest {name: [size, sha256]} of the files written. ArchiveError before
    anything is written when a rule fails, or when a member's data contradicts its header
    (then ``dest`` may hold what was written so far, at most the declared total)."""
    members = plan(path, limits)
    dest = Path(dest)
    try:
        os.mkdir(dest, 0o755)
    except FileExistsError:
        if os.listdir(dest):
            raise ArchiveError(f"{path}: cannot extract into {dest}: not empty") from None
    manifest: dict[str, list] = {}
    root = os.open(dest, os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW)
    try:
        with zipfile.ZipFile(path) as z:
            for info, name in members:
                parts = name.split("/")
                if info.is_dir():
                    os.close(_open_dir(root, parts, create=True))
                    continue
                d = _open_dir(root, parts[:-1], create=True)
                try:
                    fd = os.open(parts[-1], os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW, 0o644, dir_fd=d)
                finally:
                    os.close(d)
                h, n = hashlib.sha256(), 0
                try:
                    with os.fdopen(fd, "wb") as out, z.open(info) as src:
                        for chunk in iter(lambda: src.read(CHUNK), b""):
                            n += len(chunk)
                            if n > info.file_size:
                                raise ArchiveError(f"{path}: member {info.filename!r} holds more than the "
                                                   f"{info.file_size} bytes it declares")
                            h.update(chunk)
                            out.write(chunk)
                except (zipfile.BadZipFile, zlib.error, EOFError) as exc:
                    raise ArchiveError(f"{path}: member {info.filename!r} is damaged ({exc})") from None
                manifest[name] = [n, h.hexdigest()]
    finally:
        os.close(root)
    return manifest


def _read_regular(root_fd: int, name: str) -> tuple[int, str] | str:
    """(size, sha256) of the regular file root/name, or why it cannot be read: links are
    not followed, anything but a regular file is reported without being read."""
    try:
        parts = check_name(name).split("/")
    except ValueError as exc:
        return f"the manifest names {name!r} ({exc})"
    try:
        d = _open_dir(root_fd, parts[:-1], create=False)
    except FileNotFoundError:
        return f"{name} is missing"
    except OSError:
        return f"a folder of {name} is not a plain folder"
    try:
        try:
            fd = os.open(parts[-1], os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK, dir_fd=d)
        except FileNotFoundError:
            return f"{name} is missing"
        except OSError:
            return f"{name} is not a regular file"
    finally:
        os.close(d)
    with os.fdopen(fd, "rb") as fh:
        if not stat.S_ISREG(os.fstat(fh.fileno()).st_mode):
            return f"{name} is not a regular file"
        h, n = hashlib.sha256(), 0
        for chunk in iter(lambda: fh.read(CHUNK), b""):
            n += len(chunk)
            h.update(chunk)
        return n, h.hexdigest()


def check(folder, manifest: dict[str, list], allowed_extra=lambda rel: False) -> str | None:
    """Why the extracted ``folder`` no longer matches ``manifest`` (the first damaged,
    missing, replaced or unexpected file), or None. Only the manifest's names are opened
    (relative to the folder, links not followed); a file the manifest does not name is
    unexpected unless ``allowed_extra(relative name)``."""
    folder = Path(folder)
    root = os.open(folder, os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW)
    try:
        for name, (size, digest) in manifest.items():
            got = _read_regular(root, name)
            if isinstance(got, str):
                return got
            if got[0] != size:
                return f"{name} has {got[0]} bytes, expected {size}"
            if got[1] != digest:
                return f"{name} does not match its sha256"
    finally:
        os.close(root)
    known = set(manifest)
    for d, dirs, files in os.walk(folder):
        for f in files + [x for x in dirs if os.path.islink(os.path.join(d, x))]:
            rel = os.path.relpath(os.path.join(d, f), folder).replace(os.sep, "/")
            if rel not in known and not allowed_extra(rel):
                return f"{rel} is not one of the archive's files"
    return None
