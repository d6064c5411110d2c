"""The Python client library of the external-controller protocol (docs/external-control.md).

A controller is a subclass of ``Controller``:

* ``setup(unit, parameters, inputs, outputs, step)``: once, from the master's HELLO
  (``parameters``: name -> value; ``inputs``, ``outputs``: the names, in the order of
  every request's and every OUTPUTS reply's values; ``step``: the master's step, s);
* ``outputs(t, u) -> y``: the outputs at time t from the inputs ``u`` (an array in the
  order of ``inputs``), without changing the controller's state (may be asked more than
  once at one t);
* ``step(t, h, u)``: advance the state from t to t + h with the inputs ``u`` held.

``serve({endpoint: controller, ...})`` connects one REP socket per endpoint, answers every
request until each unit's END, and returns how the run ended (``{endpoint: "completed" |
"failed"}``). An exception in a controller is answered as ERROR with its text (the run
then ends ``failed: external controller ... reported an error ...``) and re-raised.
"""
from __future__ import annotations

import numpy as np

from . import protocol as P


class Controller:
    def setup(self, unit: str, parameters: dict, inputs: list[str], outputs: list[str], step: float) -> None:
        self.unit, self.parameters, self.input_names, self.output_names = unit, parameters, inputs, outputs

    def outputs(self, t: float, u: np.ndarray) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def step(self, t: float, h: float, u: np.ndarray) -> None:
        pass


def handle(controller: Controller, frames: list[bytes]) -> tuple[list[bytes], str | None]:
    """The reply frames to one request (without the REP envelope), and "completed" /
    "failed" after END (else None)."""
    head, values = P.decode(frames[0])
    kind = P.KIND_NAMES[head["kind"]]
    seq, t = head["seq"], head["t"]
    if kind == "HELLO":
        table = P.parse_hello(frames[1].decode())
        controller.setup(table["unit"], dict(zip(table["parameter"], values.tolist())), table["input"],
                         table["output"], head["h"])
        return [P.encode("HELLO", seq, t, 0.0)], None
    if kind == "OUTPUTS":
        y = np.asarray(controller.outputs(t, values), dtype=float)
        return [P.encode("OUTPUTS", seq, t, 0.0, y)], None
    if kind == "STEP":
        controller.step(t, head["h"], values)
        return [P.encode("STEP", seq, t, 0.0)], None
    if kind == "END":
        return [P.encode("END", seq, t, 0.0)], "failed" if head["flags"] else "completed"
    raise P.ProtocolError("kind", f"{head['kind']} ({kind}) is not a request")


def serve(controllers: dict, *, timeout: float | None = None) -> dict:
    """Answer the master on every endpoint until each has ended (module docstring).
    ``timeout`` (s): give up when no request came for that long (TimeoutError)."""
    import zmq

    ctx = zmq.Context.instance()
    socks = {}
    poller = zmq.Poller()
    for endpoint, ctl in controllers.items():
        s = ctx.socket(zmq.REP)
        s.setsockopt(zmq.LINGER, 1000)
        s.connect(endpoint)
        socks[s] = (endpoint, ctl)
        poller.register(s, zmq.POLLIN)
    ended = {}
    try:
        while len(ended) < len(socks):
            ready = dict(poller.poll(None if timeout is None else int(timeout * 1000)))
            if not ready:
                raise TimeoutError(f"no request from the master for {timeout:g} s")
            for s in ready:
                endpoint, ctl = socks[s]
                frames = s.recv_multipart()
                try:
                    reply, how = handle(ctl, frames)
                except Exception as exc:
                    s.send_multipart([P.encode("ERROR", 0, 0.0, 0.0), f"{type(exc).__name__}: {exc}".encode()])
                    raise
                s.send_multipart(reply)
                if how is not None:
                    ended[endpoint] = how
                    poller.unregister(s)
    finally:
        for s in socks:
            s.close()
    return ended
