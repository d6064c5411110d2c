"""Serialised FMU state of our slaves (fmi2SerializeFMUstate): plain numbers, no pickle.

A host may hand fmi2DeSerializeFMUstate bytes it got from anywhere, so decoding must never
run code or build arbitrary objects: the buffer is a fixed header and little-endian
float64/int64 arrays, checked before anything is taken from it.

Layout (all little-endian)::

    magic      8 bytes  b"UVMMSST\\0"
    version    uint32   1
    unit       8 bytes  fingerprint of the FMU that wrote it (module, class, variables)
    n_real     uint32   length of the Real buffer
    n_int      uint32   number of Integer variables
    extra      uint32   0: no unit state, 1: one array, 2: a list of arrays
    n_extra    uint32   number of extra arrays (1 for kind 1, 0 for kind 0)
    lengths    n_extra x uint32
    time       float64
    reals      n_real x float64
    ints       n_int x int64
    extras     sum(lengths) x float64
    crc32      uint32   of every byte before it

A buffer that is short, long, of another format or version, written by another FMU, or
altered (CRC) is refused with the reason (``StateRejected``); the slave turns that into
fmi2Error without touching its state.
"""
from __future__ import annotations

import hashlib
import struct
import zlib

import numpy as np

MAGIC = b"UVMMSST\0"
VERSION = 1
_HEAD = struct.Struct("<8sI8sIIII")
_CRC = struct.Struct("<I")
_NONE, _ARRAY, _LIST = 0, 1, 2


class StateRejected(ValueError):
    """A serialised FMU state that is not one this FMU wrote."""


def fingerprint(module: str, cls: str, names: list[str]) -> bytes:
    """8 bytes naming one FMU build and its variables."""
    return hashlib.sha1("\n".join([module, cls, *names]).encode()).digest()[:8]


def encode(fp: bytes, time: float, reals: np.ndarray, ints: list[int], extra) -> bytes:
    if extra is None:
        kind, arrays = _NONE, []
    elif isinstance(extra, np.ndarray):
        kind, arrays = _ARRAY, [extra]
    else:
        kind, arrays = _LIST, list(extra)
    arrays = [np.ascontiguousarray(a, dtype="<f8").ravel() for a in arrays]
    reals = np.ascontiguousarray(reals, dtype="<f8")
    parts = [_HEAD.pack(MAGIC, VERSION, fp, reals.size, len(ints), kind, len(arrays)),
             struct.pack(f"<{len(arrays)}I", *(a.size for a in arrays)),
             struct.pack("<d", float(time)), reals.tobytes(), np.asarray(ints, dtype="<i8").tobytes(),
             *(a.tobytes() for a in arrays)]
    body = b"".join(parts)
    return body + _CRC.pack(zlib.crc32(body))


def decode(data: bytes, fp: bytes, n_real: int, n_int: int) -> dict:
    """The state in ``data`` if this FMU (fingerprint ``fp``, sizes) wrote it, else StateRejected."""
    data = bytes(data)
    if len(data) < _HEAD.size + _CRC.size:
        raise StateRejected(f"buffer of {len(data)} bytes is shorter than the {_HEAD.size + _CRC.size}-byte header")
    magic, version, wfp, nr, ni, kind, nx = _HEAD.unpack_from(data)
    if magic != MAGIC:
        raise StateRejected(f"not a uvmms FMU state (magic {magic!r}, expected {MAGIC!r})")
    if version != VERSION:
        raise StateRejected(f"state format version {version}, this FMU reads version {VERSION}")
    if wfp != fp:
        raise StateRejected("state was written by another FMU (unit fingerprint differs)")
    if (nr, ni) != (n_real, n_int):
        raise StateRejected(f"state holds {nr} Real and {ni} Integer values, this FMU has {n_real} and {n_int}")
    if kind not in (_NONE, _ARRAY, _LIST) or (kind == _NONE and nx != 0) or (kind == _ARRAY and nx != 1):
        raise StateRejected(f"bad unit-state descriptor (kind {kind}, {nx} arrays)")
    off = _HEAD.size
    if len(data) < off + 4 * nx + _CRC.size:
        raise StateRejected(f"buffer of {len(data)} bytes is truncated")
    lengths = struct.unpack_from(f"<{nx}I", data, off)
    off += 4 * nx
    expected = off + 8 * (1 + nr + sum(lengths)) + 8 * ni + _CRC.size
    if len(data) != expected:
        raise StateRejected(f"buffer of {len(data)} bytes, its header describes {expected}")
    (crc,) = _CRC.unpack_from(data, len(data) - _CRC.size)
    if crc != zlib.crc32(data[:-_CRC.size]):
        raise StateRejected("checksum mismatch: the buffer was altered or damaged")
    (time,) = struct.unpack_from("<d", data, off)
    off += 8
    reals = np.frombuffer(data, dtype="<f8", count=nr, offset=off).astype(float)
    off += 8 * nr
    ints = [int(v) for v in np.frombuffer(data, dtype="<i8", count=ni, offset=off)]
    off += 8 * ni
    arrays = []
    for n in lengths:
        arrays.append(np.frombuffer(data, dtype="<f8", count=n, offset=off).astype(float))
        off += 8 * n
    extra = None if kind == _NONE else arrays[0] if kind == _ARRAY else arrays
    return {"r": reals, "ints": ints, "time": float(time), "extra": extra}


# -- a unit's own state of nested values, as one float64 array (still no pickle) -------------
# Some units keep state that is not a flat array (the navigation unit: per-sensor queues,
# the generators' states with 128-bit integers, the filter's history). ``pack_tree`` writes
# such a value (None, bool, int of any size, float, str, list, tuple, dict with str keys,
# numpy arrays of float64, int64 or bool) as tagged, length-prefixed little-endian bytes,
# padded and viewed as one float64 array (the bits are kept, never converted);
# ``unpack_tree`` reads them back, checking every tag, length and bound, and builds only
# those types: a buffer cannot make it run code or build anything else.
_TAGS = {"N", "T", "F", "I", "D", "S", "L", "U", "M", "A"}
_DTYPES = {b"f": "<f8", b"i": "<i8", b"b": "|b1"}
_MAX_DEPTH = 32


def pack_tree(obj) -> np.ndarray:
    out = bytearray()

    def put(x, depth):
        if depth > _MAX_DEPTH:
            raise ValueError(f"unit state nested more than {_MAX_DEPTH} levels")
        if x is None:
            out.extend(b"N")
        elif isinstance(x, (bool, np.bool_)):
            out.extend(b"T" if x else b"F")
        elif isinstance(x, (int, np.integer)):
            raw = int(x).to_bytes((int(x).bit_length() + 8) // 8 or 1, "little", signed=True)
            out.extend(b"I" + struct.pack("<I", len(raw)) + raw)
        elif isinstance(x, (float, np.floating)):
            out.extend(b"D" + struct.pack("<d", float(x)))
        elif isinstance(x, str):
            raw = x.encode()
            out.extend(b"S" + struct.pack("<I", len(raw)) + raw)
        elif isinstance(x, np.ndarray):
            code = {"f": b"f", "i": b"i", "u": b"i", "b": b"b"}.get(x.dtype.kind)
            if code is None:
                raise ValueError(f"unit state: arrays of {x.dtype} are not kept")
            a = np.ascontiguousarray(x, dtype=_DTYPES[code])
            out.extend(b"A" + code + struct.pack("<I", a.ndim) + struct.pack(f"<{a.ndim}Q", *a.shape) + a.tobytes())
        elif isinstance(x, dict):
            out.extend(b"M" + struct.pack("<I", len(x)))
            for k, v in x.items():
                if not isinstance(k, str):
                    raise ValueError(f"unit state: dict key {k!r} is not a string")
                put(k, depth + 1)
                put(v, depth + 1)
        elif isinstance(x, (list, tuple)) or type(x).__name__ == "deque":
            out.extend((b"U" if isinstance(x, tuple) else b"L") + struct.pack("<I", len(x)))
            for v in x:
                put(v, depth + 1)
        else:
            raise ValueError(f"unit state: a {type(x).__name__} is not kept")

    put(obj, 0)
    body = struct.pack("<Q", len(out)) + bytes(out)
    body += b"\0" * (-len(body) % 8)
    return np.frombuffer(body, dtype="<f8").copy()


def unpack_tree(arr) -> object:
    data = np.ascontiguousarray(arr, dtype="<f8").tobytes()
    if len(data) < 8:
        raise StateRejected("unit state: shorter than its length field")
    (n,) = struct.unpack_from("<Q", data)
    if n > len(data) - 8:
        raise StateRejected(f"unit state: {n} bytes announced, {len(data) - 8} present")
    buf, pos = data[8:8 + n], 0

    def take(k):
        nonlocal pos
        if k < 0 or pos + k > len(buf):
            raise StateRejected("unit state: truncated")
        pos += k
        return buf[pos - k:pos]

    def get(depth):
        if depth > _MAX_DEPTH:
            raise StateRejected(f"unit state nested more than {_MAX_DEPTH} levels")
        tag = take(1).decode("latin-1")
        if tag not in _TAGS:
            raise StateRejected(f"unit state: unknown tag {tag!r}")
        if tag == "N":
            return None
        if tag in "TF":
            return tag == "T"
        if tag == "I":
            (m,) = struct.unpack("<I", take(4))
            return int.from_bytes(take(m), "little", signed=True)
        if tag == "D":
            return struct.unpack("<d", take(8))[0]
        if tag == "S":
            (m,) = struct.unpack("<I", take(4))
            return take(m).decode()
        if tag == "A":
            code = take(1)
            if code not in _DTYPES:
                raise StateRejected(f"unit state: unknown array type {code!r}")
            (ndim,) = struct.unpack("<I", take(4))
            if ndim > 8:
                raise StateRejected(f"unit state: an array of {ndim} dimensions")
            shape = struct.unpack(f"<{ndim}Q", take(8 * ndim))
            dt = np.dtype(_DTYPES[code])
            count = int(np.prod(shape, dtype=object)) if ndim else 1
            return np.frombuffer(take(count * dt.itemsize), dtype=dt).reshape(shape).copy()
        (m,) = struct.unpack("<I", take(4))
        if m > len(buf):
            raise StateRejected(f"unit state: {m} entries announced")
        if tag == "M":
            out = {}
            for _ in range(m):
                k = get(depth + 1)
                if not isinstance(k, str):
                    raise StateRejected("unit state: a dict key that is not a string")
                out[k] = get(depth + 1)
            return out
        items = [get(depth + 1) for _ in range(m)]
        return tuple(items) if tag == "U" else items

    obj = get(0)
    if pos != len(buf):
        raise StateRejected(f"unit state: {len(buf) - pos} bytes after its end")
    return obj
