"""uvmms_bridge: a unit whose outputs come from another process over ZeroMQ (an external
controller), and the client side of its protocol (docs/external-control.md).

* ``protocol``: the message format, one table (``HEADER``) from which the Python codec
  and the C header ``clients/c/uvmms_bridge.h`` are made;
* ``unit``: ``ExternalUnit``, the master's Unit (``orchestrator.unit``) that forwards its
  inputs to a client and takes its outputs from the replies (lock-step or free-running);
* ``wiring``: ``externalize``, a scenario system's controller unit served by a client;
* ``client``: the Python client library (``Controller``, ``serve``);
* ``paper_clients``: the paper's joint PID as a client (``python -m uvmms_bridge.paper_clients``).
"""
