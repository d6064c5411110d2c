"""``ExternalUnit``: a unit of the master (``orchestrator.unit.Unit``) whose outputs come
from another process over ZeroMQ (docs/external-control.md).

The master's side binds a DEALER socket at the endpoint (``ExternalSpec.endpoint``); the
client connects a REP socket and answers requests (``uvmms_bridge.protocol``). The unit
mirrors the variables of the unit it stands in for (a controller FMU): its numeric
parameters go to the client once (HELLO), its inputs with every request, its outputs
come back in the replies to OUTPUTS.

Lock-step (``mode="lock-step"``): every request waits for its reply, so the run is
exactly what an in-process unit with the client's arithmetic gives (reproducible).
Free-running (``mode="free-running"``): HELLO and the first OUTPUTS wait; after that the
master sends each request and never waits: the outputs are those of the newest reply
received so far, and the *staleness* (the request time of the master's current sample
minus the time of the request that reply answered, simulated s) is recorded per sample.

Timeouts (wall-clock s): ``connect_timeout`` for the client to connect and answer HELLO
and its first OUTPUTS (a client may load or compile its code then); ``timeout`` for any
later reply (lock-step) or between any two replies (free-running). A
timeout, a reply that breaks the protocol or a client's ERROR raises ``ExternalFailure``
(a UnitFailure: the run ends ``failed: external controller ...`` and keeps its rows).
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from orchestrator.unit import Capabilities, Transfer, UnitFailure, Variable
from orchestrator.values import start_value_problem

from . import protocol as P

MODES = ("lock-step", "free-running")
POLL_SLICE_S = 0.1  # a wait for a reply looks at the deferred signals this often (s)
NUMERIC = ("Real", "Integer", "Enumeration", "Boolean")


class BridgeError(ValueError):
    """An external controller that cannot be set up (bad option, endpoint in use): one line."""


class ExternalFailure(UnitFailure):
    """The external controller failed during the run: its text starts ``external controller``."""

    def __init__(self, unit: str, endpoint: str, time_: float, call: str, reason: str):
        self.unit, self.time, self.call, self.messages = unit, time_, call, []
        RuntimeError.__init__(self, f"external controller {unit!r} at {endpoint} {reason}")


@dataclass(frozen=True)
class ExternalSpec:
    """Where and how a unit is served by an external process.

    endpoint: a ZeroMQ endpoint the master binds, e.g. ``tcp://127.0.0.1:5555`` or
        ``ipc:///tmp/arm1.sock``.
    mode: ``lock-step`` or ``free-running``.
    timeout: wall-clock s to wait for a reply (free-running: between two replies).
    connect_timeout: wall-clock s for the client to connect and answer HELLO and its first
        OUTPUTS."""

    endpoint: str
    mode: str = "lock-step"
    timeout: float = 10.0
    connect_timeout: float = 30.0

    def problems(self) -> list[str]:
        out = []
        if "://" not in self.endpoint:
            out.append(f"endpoint {self.endpoint!r}: expected a ZeroMQ endpoint such as tcp://127.0.0.1:5555")
        if self.mode not in MODES:
            out.append(f"mode {self.mode!r}: expected one of {', '.join(MODES)}")
        for f in ("timeout", "connect_timeout"):
            v = getattr(self, f)
            if not (isinstance(v, (int, float)) and v > 0 and np.isfinite(v)):
                out.append(f"{f} {v!r}: expected a positive number of seconds")
        return out


def _as_variable(v) -> Variable:
    """An fmpy ModelVariable (or a Variable) as a Variable with a numeric start value."""
    start = v.start
    if isinstance(start, str) and v.type in NUMERIC:
        start = (start.strip().lower() in ("true", "1")) if v.type == "Boolean" else float(start)
    return Variable(v.name, v.type, v.causality, getattr(v, "unit", None), start, getattr(v, "description", "") or "")


class ExternalUnitFactory:
    """What a Component takes as its ``unit``: ``factory(name)`` -> ExternalUnit.
    ``variables`` and ``dependencies``: those of the unit it stands in for. ``bind()``
    binds the endpoint now (so a taken address is refused before the run starts)."""

    def __init__(self, spec: ExternalSpec, variables: dict, dependencies: dict):
        bad = spec.problems()
        if bad:
            raise BridgeError("; ".join(bad))
        self.spec = spec
        self.variables = {n: _as_variable(v) for n, v in variables.items()}
        strings = [n for n, v in self.variables.items() if v.type == "String" and v.causality in ("input", "output")]
        if strings:
            raise BridgeError(f"external controller: String inputs and outputs are not carried ({', '.join(strings)})")
        self.dependencies = dict(dependencies)
        self.socket = None
        self.unit = None  # the last unit made (its report() after the run)

    def bind(self):
        if self.socket is None:
            import zmq

            sock = zmq.Context.instance().socket(zmq.DEALER)
            sock.setsockopt(zmq.LINGER, 0)
            try:
                sock.bind(self.spec.endpoint)
            except zmq.ZMQError as exc:
                sock.close()
                raise BridgeError(f"external controller: cannot bind {self.spec.endpoint}: {exc.strerror}") from None
            self.socket = sock
        return self.socket

    def close(self):
        if self.socket is not None and self.unit is None:
            self.socket.close()
            self.socket = None

    def __call__(self, name: str) -> "ExternalUnit":
        sock = self.bind()
        self.socket = None  # the unit owns it from now on
        self.unit = ExternalUnit(name, self.spec, self.variables, self.dependencies, sock)
        return self.unit


class ExternalUnit:
    """The Unit protocol, served by a client process (module docstring)."""

    def __init__(self, name, spec: ExternalSpec, variables: dict, dependencies: dict, socket):
        self.name, self.spec, self.sock = name, spec, socket
        self.variables, self.dependencies = variables, dependencies
        self.capabilities = Capabilities(can_get_set_state=False, can_handle_variable_step=True)
        self.time = 0.0
        pick = lambda c: [n for n, v in variables.items() if v.causality == c and v.type in NUMERIC]  # noqa: E731
        self.parameters, self.inputs, self.outputs = pick("parameter"), pick("input"), pick("output")
        start = lambda n: float(variables[n].start) if variables[n].start is not None else 0.0  # noqa: E731
        self.p = np.array([start(n) for n in self.parameters])
        self.u = np.array([start(n) for n in self.inputs])
        self.y = np.zeros(len(self.outputs))
        self._where = {**{n: (self.p, i) for i, n in enumerate(self.parameters)},
                       **{n: (self.u, i) for i, n in enumerate(self.inputs)},
                       **{n: (self.y, i) for i, n in enumerate(self.outputs)}}
        self.seq = 0
        self._stale = True
        self._failed = False
        self._answered_t = None  # time of the request the outputs answer
        self._last_reply_wall = None
        self.round_trips: list[float] = []  # lock-step: wall s per request
        self.staleness: list[float] = []  # free-running: simulated s per sample
        self.requests = 0
        self.stop_time = None

    # -- values -----------------------------------------------------------------------------
    def transfer(self, names) -> Transfer:
        names = list(names)
        for n in names:
            if n not in self.variables:
                raise KeyError(f"unit {self.name!r} has no variable {n!r}")
        types = {self.variables[n].type for n in names}
        if len(types) > 1:
            raise ValueError(f"unit {self.name!r}: one transfer cannot mix types {sorted(types)} ({names})")
        t = Transfer(names, types.pop() if types else "Real")
        t.where = [self._where[n] for n in names]
        return t

    def get(self, t: Transfer) -> np.ndarray:
        if self._stale and any(arr is self.y for arr, _ in t.where):
            self._outputs()
        for k, (arr, i) in enumerate(t.where):
            t.values[k] = arr[i]
        return t.values

    def set(self, t: Transfer) -> None:
        for k, (arr, i) in enumerate(t.where):
            x = float(t.values[k])
            if arr[i] != x:
                arr[i] = x
                self._stale = True

    def set_start_values(self, values: dict) -> None:
        for n, x in values.items():
            var = self.variables.get(n)
            if var is None:
                raise KeyError(f"unit {self.name!r} has no variable {n!r}")
            problem = start_value_problem(var.type, x)
            if problem:
                raise ValueError(f"unit {self.name!r}: start value of {n!r}: {problem}")
            if n in self._where:
                arr, i = self._where[n]
                arr[i] = float(x)

    # -- lifecycle ---------------------------------------------------------------------------
    def setup(self, start_time: float, stop_time: float | None) -> None:
        self.time, self.stop_time = start_time, stop_time

    def enter_init(self) -> None:
        text = P.hello_text(self.name, self.spec.mode, self._rows(self.parameters), self._rows(self.inputs),
                            self._rows(self.outputs))
        flags = 1 if self.spec.mode == "free-running" else 0
        self._send("HELLO", self.time, 0.0, self.p, flags, extra=text.encode())
        self._wait("HELLO", self.time, [], self.spec.connect_timeout, connecting=True)

    def exit_init(self) -> None:
        pass

    def do_step(self, t: float, h: float) -> None:
        self.time = t
        self._send("STEP", t, h, self.u)
        if self.spec.mode == "lock-step":
            self._wait("STEP", t, [], self.spec.timeout)
        else:
            self._drain(t)
        self.time = t + h
        self._stale = True

    def _outputs(self) -> None:
        t = self.time
        self._send("OUTPUTS", t, 0.0, self.u)
        if self.spec.mode == "lock-step" or self._answered_t is None:  # free-running: the first one waits
            first = self._answered_t is None
            self.y[:] = self._wait("OUTPUTS", t, self.outputs, self.spec.connect_timeout if first else self.spec.timeout,
                                   timed=not first)  # the first: the client's warm-up, not a round trip
            self._answered_t = t
        else:
            self._drain(t)
            self.staleness.append(t - self._answered_t)
        self._stale = False

    # -- the socket ----------------------------------------------------------------------------
    def _rows(self, names):
        return [(n, self.variables[n].unit) for n in names]

    def _fail(self, reason: str, call: str, t: float):
        self._failed = True
        return ExternalFailure(self.name, self.spec.endpoint, t, call, reason)

    def _send(self, kind, t, h, values, flags=0, extra=None):
        self.seq += 1
        frames = [b"", P.encode(kind, self.seq, t, h, values, flags)] + ([extra] if extra is not None else [])
        self._pending = (kind, self.seq, t)
        self.requests += 1
        self._sent_wall = time.perf_counter()
        try:
            import zmq

            self.sock.send_multipart(frames, flags=zmq.NOBLOCK)
        except Exception:  # no peer connected yet (HELLO) or the queue is full: wait for room
            if not self.sock.poll(int(1000 * (self.spec.connect_timeout if kind == "HELLO" else self.spec.timeout)),
                                  2):  # zmq.POLLOUT
                raise self._fail(f"timed out after {self.spec.connect_timeout if kind == 'HELLO' else self.spec.timeout:g} s"
                                 f": no client connected to send {kind} at t = {t:.6g} s", kind, t) from None
            self.sock.send_multipart(frames)

    def _receive(self, wait_s: float, kind, t):
        """One reply as (head, values), or None if none came within wait_s. Waits in slices
        of ``POLL_SLICE_S``: a SIGINT or SIGTERM noted meanwhile (the master defers them to
        step boundaries, ``orchestrator.master.deferred_signals``) interrupts the wait."""
        from orchestrator.master import Interrupted, deferred_signals

        end = time.perf_counter() + max(0.0, wait_s)
        while not self.sock.poll(int(1000 * min(POLL_SLICE_S, max(0.0, end - time.perf_counter())))):
            if deferred_signals.received:
                raise Interrupted(deferred_signals.received[0], t)
            if time.perf_counter() >= end:
                return None
        frames = self.sock.recv_multipart()
        self._last_reply_wall = time.perf_counter()
        try:
            if len(frames) < 2 or frames[0] != b"":
                raise P.ProtocolError("frames", f"{len(frames)} frames, expected the empty delimiter and the "
                                      "header frame (a REP socket adds the delimiter)")
            head, values = P.decode(frames[1])
            if head["kind"] == P.KINDS["ERROR"]:
                why = frames[2].decode(errors="replace") if len(frames) > 2 else "no reason given"
                raise self._fail(f"reported an error at t = {head['t']:.6g} s: {why}", kind, t)
            if len(frames) != 2:
                raise P.ProtocolError("frames", f"{len(frames) - 1} frames after the delimiter, expected 1")
        except P.ProtocolError as exc:
            raise self._fail(f"sent a malformed reply to {kind} at t = {t:.6g} s: {exc}", kind, t) from None
        return head, values

    def _wait(self, kind, t, names, timeout, connecting=False, timed=True):
        """The values of the reply to the request just sent (lock-step)."""
        seq = self.seq
        got = self._receive(timeout, kind, t)
        if got is None:
            what = "connected and answered HELLO" if connecting else f"answered {kind} at t = {t:.6g} s"
            raise self._fail(f"timed out after {timeout:g} s: no client {what}", kind, t)
        head, values = got
        try:
            P.check_reply(head, values, kind=kind, seq=seq, t=t, names=names)
        except P.ProtocolError as exc:
            raise self._fail(f"sent a malformed reply to {kind} at t = {t:.6g} s: {exc}", kind, t) from None
        if timed and not connecting:
            self.round_trips.append(time.perf_counter() - self._sent_wall)
        return values

    def _drain(self, t):
        """Free-running: every reply that has come, the newest OUTPUTS reply's values kept;
        a failure if none came for ``timeout`` s."""
        while True:
            got = self._receive(0.0, "OUTPUTS", t)
            if got is None:
                break
            head, values = got
            if head["kind"] == P.KINDS["OUTPUTS"]:
                names = self.outputs
            elif head["kind"] == P.KINDS["STEP"]:
                names = []
            else:
                raise self._fail(f"sent a malformed reply at t = {t:.6g} s: field 'kind': {head['kind']}, "
                                 "expected 2 (OUTPUTS) or 3 (STEP)", "OUTPUTS", t)
            try:
                P.check_reply(head, values, kind=P.KIND_NAMES[head["kind"]], seq=head["seq"], t=head["t"],
                              names=names)
            except P.ProtocolError as exc:
                raise self._fail(f"sent a malformed reply at t = {t:.6g} s: {exc}", "OUTPUTS", t) from None
            if names and (self._answered_t is None or head["t"] >= self._answered_t):
                self.y[:] = values
                self._answered_t = head["t"]
        if time.perf_counter() - (self._last_reply_wall or self._sent_wall) > self.spec.timeout:
            raise self._fail(f"timed out after {self.spec.timeout:g} s: no reply (free-running) at t = {t:.6g} s",
                             "OUTPUTS", t)

    # -- state: none (the client keeps it) -----------------------------------------------------
    def get_state(self):
        raise UnitFailure(self.name, self.time, "getFMUstate", [], reason="an external controller has no saved state")

    def set_state(self, state) -> None:
        raise UnitFailure(self.name, self.time, "setFMUstate", [], reason="an external controller has no saved state")

    def free_state(self, state) -> None:
        pass

    def close(self) -> None:
        if self.sock is None:
            return
        import zmq

        try:  # END, answered or not within a second: the client may already be gone
            self.seq += 1
            self.sock.send_multipart([b"", P.encode("END", self.seq, self.time, 0.0, (), 1 if self._failed else 0)],
                                     flags=zmq.NOBLOCK)
            if not self._failed:
                self.sock.poll(1000)
        except zmq.ZMQError:  # no client connected any more: nothing to tell
            pass
        self.sock.close()
        self.sock = None

    def report(self) -> dict:
        """The metadata's ``external[name]``: mode, endpoint, requests, and the round trip
        (lock-step; HELLO and the first OUTPUTS, the client's warm-up, left out) or the
        staleness (free-running) p50 / p99 / max."""
        out = {"endpoint": self.spec.endpoint, "mode": self.spec.mode, "requests": self.requests}  # END not counted
        for key, xs in (("round_trip", self.round_trips), ("staleness", self.staleness)):
            if xs:
                a = np.asarray(xs)
                out.update({f"{key}_p50_s": float(np.percentile(a, 50)), f"{key}_p99_s": float(np.percentile(a, 99)),
                            f"{key}_max_s": float(a.max())})
        return out
