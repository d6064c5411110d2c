"""The observer interface: what the master calls on the things that watch a run
(recording, peaks, progress), as libcosim's observers.

An observer is any object with these methods (subclass ``Observer`` to get the no-op
defaults); the Execution calls

* ``start(ex)`` once, after initialisation (the units are in step mode, every input is
  consistent, ``ex.time`` is the start time): make transfers, check signal names;
* ``observe(ex)`` at the start time and after every step (``ex.k`` steps taken,
  ``ex.time`` the communication point just reached, every connected output read);
* ``close()`` when the Execution is closed (also after a failure: write what was kept).

What an observer may read of ``ex``: ``time``, ``k``, ``H``, ``units`` and ``index``
(name -> position in ``units``) to read values through the Unit protocol
(``unit.transfer(names)`` once in ``start``, ``unit.get(transfer)`` in ``observe``),
``system`` (components and connections) and ``cv``, the connection vector (per
connection its value: a connected output costs no extra read). An observer does not set
values, step units or change ``ex``.
"""
from __future__ import annotations


class Observer:
    def start(self, ex) -> None:
        pass

    def observe(self, ex) -> None:
        pass

    def close(self) -> None:
        pass
