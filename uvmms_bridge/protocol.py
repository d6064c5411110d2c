"""The external-controller protocol: one table of the message header, the codec made
from it, and the checks that name the bad field (docs/external-control.md).

Every message is a ZeroMQ multipart message. The master's DEALER socket sends an empty
delimiter frame first (so a client's REP socket sees plain requests); then

  frame 1: header (``HEADER``, little-endian, 40 bytes) followed by ``n`` float64 values
  frame 2: (HELLO only) the variable table, UTF-8 text, one line per entry

Kinds (``KINDS``): HELLO (the unit's description and its parameter values), OUTPUTS
(inputs at t; the reply carries the outputs at t, the client's state unchanged), STEP
(inputs at t, advance the state from t to t + h; the reply carries no values), END (the
run is over; ``flags`` 0 completed, 1 failed or interrupted). A reply repeats the
request's ``kind``, ``seq`` and ``t``; a client that cannot go on replies kind ERROR with
a UTF-8 reason as frame 2.
"""
from __future__ import annotations

import struct

import numpy as np

MAGIC = b"UVMB"
VERSION = 1
# The header, in order: (field, struct code, C type, meaning). The one place its layout is written.
HEADER = (
    ("magic", "4s", "char", "b'UVMB'"),
    ("version", "H", "uint16_t", "protocol version (1)"),
    ("kind", "H", "uint16_t", "HELLO 1, OUTPUTS 2, STEP 3, END 4, ERROR 5"),
    ("seq", "Q", "uint64_t", "request number (0, 1, ...); a reply repeats it"),
    ("t", "d", "double", "simulated time of the request, s"),
    ("h", "d", "double", "STEP: the step, s; HELLO: the master's step, s; else 0"),
    ("n", "I", "uint32_t", "number of float64 values after the header"),
    ("flags", "I", "uint32_t", "HELLO: 1 free-running, 0 lock-step; END: 0 completed, 1 failed; else 0"),
)
FORMAT = "<" + "".join(code for _, code, _, _ in HEADER)
HEADER_SIZE = struct.calcsize(FORMAT)  # 40
KINDS = {"HELLO": 1, "OUTPUTS": 2, "STEP": 3, "END": 4, "ERROR": 5}
KIND_NAMES = {v: k for k, v in KINDS.items()}
FIELDS = [f for f, _, _, _ in HEADER]


class ProtocolError(ValueError):
    """A message that breaks the protocol; ``field`` names what was wrong."""

    def __init__(self, field: str, message: str):
        self.field = field
        super().__init__(f"field {field!r}: {message}")


def encode(kind: str, seq: int, t: float, h: float, values=(), flags: int = 0) -> bytes:
    """Header and values of one message as bytes (values: float64, little-endian)."""
    v = np.ascontiguousarray(values, dtype="<f8")
    return struct.pack(FORMAT, MAGIC, VERSION, KINDS[kind], seq, t, h, v.size, flags) + v.tobytes()


def decode(frame: bytes) -> tuple[dict, np.ndarray]:
    """(header fields, values) of frame 1; ProtocolError naming the field otherwise."""
    if len(frame) < HEADER_SIZE:
        raise ProtocolError("header", f"{len(frame)} bytes, expected at least {HEADER_SIZE}")
    head = dict(zip(FIELDS, struct.unpack_from(FORMAT, frame)))
    if head["magic"] != MAGIC:
        raise ProtocolError("magic", f"{head['magic']!r}, expected {MAGIC!r}")
    if head["version"] != VERSION:
        raise ProtocolError("version", f"{head['version']}, expected {VERSION}")
    if head["kind"] not in KIND_NAMES:
        raise ProtocolError("kind", f"{head['kind']}, expected one of "
                            + ", ".join(f"{k} {n}" for n, k in KINDS.items()))
    body = len(frame) - HEADER_SIZE
    if body != 8 * head["n"]:
        raise ProtocolError("n", f"{head['n']} values announced, the frame carries {body} bytes after the "
                            f"header ({body / 8:g} values)")
    values = np.frombuffer(frame, dtype="<f8", offset=HEADER_SIZE).astype(float)
    return head, values


def check_reply(head: dict, values: np.ndarray, *, kind: str, seq: int, t: float, names: list[str]) -> None:
    """A reply against its request: same kind, seq and t, ``len(names)`` finite values
    (``names``: what they are, for the message). ProtocolError naming the field."""
    if head["kind"] != KINDS[kind]:
        raise ProtocolError("kind", f"{head['kind']} ({KIND_NAMES.get(head['kind'])}), expected {KINDS[kind]} "
                            f"({kind}), the request's")
    if head["seq"] != seq:
        raise ProtocolError("seq", f"{head['seq']}, expected {seq} (the request's)")
    if head["t"] != t:
        raise ProtocolError("t", f"{head['t']!r}, expected {t!r} (the request's)")
    if values.size != len(names):
        raise ProtocolError("n", f"{values.size} values, expected {len(names)}"
                            + (f" ({', '.join(names)})" if names else ""))
    bad = np.where(~np.isfinite(values))[0]
    if bad.size:
        i = int(bad[0])
        raise ProtocolError(f"values[{i}]", f"{names[i]} is {float(values[i])!r}, expected a finite number")


def hello_text(unit: str, mode: str, parameters: list[tuple[str, str]], inputs: list[tuple[str, str]],
               outputs: list[tuple[str, str]]) -> str:
    """Frame 2 of HELLO: ``uvmms-bridge 1``, ``unit NAME``, ``mode lock-step|free-running``,
    then ``parameter NAME UNIT`` (values in frame 1, in this order), ``input NAME UNIT``
    (the order of every request's values) and ``output NAME UNIT`` (the order of every
    OUTPUTS reply's values); a unit of ``-`` when none is declared."""
    lines = [f"uvmms-bridge {VERSION}", f"unit {unit}", f"mode {mode}"]
    for kind, rows in (("parameter", parameters), ("input", inputs), ("output", outputs)):
        lines += [f"{kind} {n} {u or '-'}" for n, u in rows]
    return "\n".join(lines) + "\n"


def parse_hello(text: str) -> dict:
    """{"unit", "mode", "parameter": [names], "input": [names], "output": [names]} of a
    HELLO's frame 2 (the client side)."""
    out = {"unit": None, "mode": None, "parameter": [], "input": [], "output": []}
    for line in text.splitlines():
        key, _, rest = line.partition(" ")
        if key in ("parameter", "input", "output"):
            out[key].append(rest.split(" ")[0])
        elif key in ("unit", "mode"):
            out[key] = rest
    return out


def c_header() -> str:
    """The C header ``clients/c/uvmms_bridge.h``, made from ``HEADER`` and ``KINDS``
    (tests/test_bridge.py checks the file in the repository is this text)."""
    lines = ["/* uvmms external-controller protocol: generated by python -m uvmms_bridge.protocol",
             "   from uvmms_bridge/protocol.py (HEADER); do not edit. docs/external-control.md. */",
             "#ifndef UVMMS_BRIDGE_H", "#define UVMMS_BRIDGE_H", "#include <stdint.h>", "",
             f"#define UVMB_VERSION {VERSION}", f"#define UVMB_HEADER_SIZE {HEADER_SIZE}"]
    lines += [f"#define UVMB_{name} {k}" for name, k in KINDS.items()]
    lines += ["", "#pragma pack(push, 1)", "typedef struct {"]
    for f, code, ctype, meaning in HEADER:
        decl = f"{ctype} {f}[4];" if code == "4s" else f"{ctype} {f};"
        lines.append(f"    {decl:<20} /* {meaning} */")
    lines += ["} uvmb_header;", "#pragma pack(pop)", "",
              f"_Static_assert(sizeof(uvmb_header) == {HEADER_SIZE}, \"uvmb_header is {HEADER_SIZE} bytes\");",
              "", "#endif", ""]
    return "\n".join(lines)


if __name__ == "__main__":
    print(c_header(), end="")
