"""The master algorithm: runs units (FMUs through fmpy, in-process Python units), wires
them, steps them, records signals. Generic: imports nothing of the application."""
from collections.abc import Sequence

from .algorithms import ALGORITHM_CLASSES


class _Registered(Sequence):
    """The names of the registered algorithms (``orchestrator.algorithms``), read from the
    registry whenever asked: an algorithm registered later is in it."""

    def __getitem__(self, i):
        return tuple(ALGORITHM_CLASSES)[i]

    def __len__(self):
        return len(ALGORITHM_CLASSES)

    def __contains__(self, name):
        return name in ALGORITHM_CLASSES

    def __repr__(self):
        return repr(tuple(ALGORITHM_CLASSES))


ALGORITHMS = _Registered()  # the registry's names, in the order registered
