"""Running statistics of a stream of values (count, sum of squares, maximum with the time of
its first occurrence, minimum): the building block of the streaming summary
(summary_stream.py), the task-space summary and the task-reach check, kept in bounded memory
whatever the run's length."""
from __future__ import annotations

import math

import numpy as np


def _later_max(old, new) -> bool:
    """Whether a chunk's max ``new`` replaces the running max ``old`` (the first NaN, as
    numpy's max and argmax, wins and stays; ties keep the earlier time)."""
    if old is None:
        return True
    if math.isnan(old):
        return False
    return math.isnan(new) or new > old


def _smaller(old, new) -> bool:
    if old is None:
        return True
    if math.isnan(old):
        return False
    return math.isnan(new) or new < old


class Running:
    """Running statistics of a stream of values v with times: n, sum of v**2, max v and
    the time of its first occurrence, min v."""

    __slots__ = ("n", "ss", "max", "t_max", "min")

    def __init__(self):
        self.n, self.ss, self.max, self.t_max, self.min = 0, 0.0, None, None, None

    def add(self, v: np.ndarray, t: np.ndarray | None = None) -> None:
        if not len(v):
            return
        self.n += len(v)
        self.ss += float(np.sum(v ** 2))
        i = int(np.argmax(v))
        if _later_max(self.max, float(v[i])):
            self.max, self.t_max = float(v[i]), None if t is None else float(t[i])
        m = float(np.min(v))
        if _smaller(self.min, m):
            self.min = m

    def merge_max(self, other: "Running") -> None:
        """Fold in another stream's max and min (segments of one window)."""
        if other.max is not None and _later_max(self.max, other.max):
            self.max, self.t_max = other.max, other.t_max
        if other.min is not None and _smaller(self.min, other.min):
            self.min = other.min
        self.n += other.n

    @property
    def rms(self) -> float:
        return float(np.sqrt(self.ss / self.n))
