"""A refused FMU state reported to the host as fmi2Error through pythonfmu 0.7.0's binary.

pythonfmu's fmi2SetFMUstate and fmi2DeSerializeFMUstate return fmi2OK whatever the
slave's Python returns; an exception is the only way to report a failure. The binary then
drops one reference each to the slave's class, instance and log queue (``cleanPyObject``,
which does not forget the pointers) and returns fmi2Fatal. Our FMUs carry a binary
edited to return fmi2Error there (fmus/export_binary.py, ``errors_not_fatal``), and these
functions give the references back before raising, so the instance lives on unchanged
and the host may go on with it (the references given back are kept for the life of the
process: a refused state costs one instance that is never freed).

Only FMUs built with that binary raise (``BulkSlave.REFUSE_BY_RAISING``, set by the
generated slave module); the same classes run in-process (tests, the mutation run)
return the refusal as a value, as before.
"""
from __future__ import annotations

import weakref

_KEPT: list = []  # references given back to what the binary will drop
_LIVE: "weakref.WeakSet" = weakref.WeakSet()


class StateRefused(Exception):
    """A state buffer or state object this FMU did not write (the reason)."""


def track(instance) -> None:
    """Remember a live instance (a refusal in a class method gives back its references)."""
    _LIVE.add(instance)


def refuse(instance, reason: str):
    """Raise StateRefused out of an instance method called by the binary (fmi2SetFMUstate)."""
    _KEPT.extend([type(instance), instance, instance.log_queue])
    raise StateRefused(reason)


def refuse_in_class(cls, reason: str):
    """Raise StateRefused out of a class method called by the binary on behalf of one
    (unknown) instance of ``cls`` (fmi2DeSerializeFMUstate): every live instance of the
    class gets its references back."""
    _KEPT.append(cls)
    for inst in list(_LIVE):
        if type(inst) is cls:
            _KEPT.extend([inst, inst.log_queue])
    raise StateRefused(reason)
