"""Events at communication points: the master's hook for what changes a unit's state at
an instant (a capture's velocity jump, a release's switch of a body from carried to free).

An event source is any object with ``check(ex, t) -> dict | None``, called by the master
at every communication point t before the step from t (after the sweep that made t
consistent: ``ex.units`` hold their left limits at t). It returns None (nothing happens
at t) or the units to re-initialise at t, as ``{unit name: {variable: start value}}``
(possibly empty: an event that changes no unit's state but still breaks the coupling's
history). The master then, in this order (``reinitialise``):

1. for each named unit: ``reset`` (fmi2Reset), the component's parameters and the given
   start values, ``setup`` at t, initialisation mode entered and left: the unit starts
   again at t from the given state;
2. a full sweep at t: every input consistent with the right limits;
3. ``restart`` of the algorithm: nothing it remembers from before t is used after it
   (the predictor-corrector does not extrapolate across the event).

So an event happens exactly at a communication point, in the same step of every unit.
"""
from __future__ import annotations

from typing import Mapping, Protocol


class EventSource(Protocol):
    def check(self, ex, t: float) -> Mapping[str, Mapping[str, object]] | None: ...


def reinitialise(ex, changes: Mapping[str, Mapping[str, object]], t: float) -> None:
    """Re-initialise the units named in ``changes`` at time t with those start values
    (on top of their component's parameters), then sweep and restart the algorithm."""
    comps = {c.name: c for c in ex.system.components}
    for name, values in changes.items():
        u = ex.units[ex.index[name]]
        u.reset()
        u.set_start_values({**comps[name].parameters, **values})
        u.setup(t, ex.stop_time)
        u.enter_init()
        u.exit_init()
        u.time = t
    ex.plan.sweep()
    ex.algo.restart()
