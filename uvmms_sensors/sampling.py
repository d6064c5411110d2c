"""A sensor run at its rate with its latency on the control grid, and its state.

The control (macro) step h is the clock: t_k = t0 + k h. A sensor of rate f samples at
every n-th tick (n = 1 / (f h), an integer >= 1) and its measurement of the sample at t_k
becomes the output at t_k + latency (latency = m h, m >= 0 an integer), held until the
next one: rate and latency are exact on the grid. Before its first measurement is out a
sensor outputs zeros with ``valid`` 0.

One ``SampledSensor`` per sensor: the model (frozen) and its workspace (the random
stream, the biases, the queue of measurements not yet out). The same object runs in the
monolithic reference and inside the sensor FMU: same seed, same numbers.
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from . import noise


@dataclass(frozen=True)
class Timing:
    """rate (Hz), latency (s), seed; ticks per sample and of latency on the control step."""

    rate: float
    latency: float
    seed: int
    every: int  # control steps per sample
    delay: int  # control steps of latency

    @property
    def period(self) -> float:
        return 1.0 / self.rate


class SampledSensor:
    """A sensor model run at its rate with its latency (``update`` once per control tick k,
    in order)."""

    def __init__(self, name: str, model, timing: Timing, noise_on: bool = True):
        self.name, self.model, self.timing, self.noise_on = name, model, timing, noise_on
        self.reset()

    def reset(self) -> None:
        self.rng = noise.generator(self.timing.seed)
        self.state = self.model.initial_state(self.rng if self.noise_on else None)  # (a Gauss-Markov bias: drawn)
        self.queue: deque = deque()
        self.y = np.zeros(len(self.model.outputs))
        self.valid = 0.0  # 1 once a measurement is out (and the sensor's own validity)
        self.fresh = False  # a new measurement came out at this tick
        self.n_samples = 0
        self._k = None
        self._played = None  # preload's (release tick -> measurement) of a whole record, or None

    def preload(self, motion, n_ticks: int) -> None:
        """Measure a whole record at once (vectorised; the same normals in the same order as
        stepping, so the same outputs): ``motion`` the true Motion at the ticks 0 .. n_ticks-1
        (N = n_ticks samples). ``update`` then releases these measurements at their ticks and
        needs no motion. From a fresh (reset) sensor."""
        if self._k is not None or self.n_samples:
            raise ValueError(f"sensor {self.name}: preload needs a fresh sensor (reset it first)")
        ticks = np.arange(0, n_ticks, self.timing.every)
        y, _ = self.measure(self.model.truth(motion.take(ticks)))
        self._played = {int(k) + self.timing.delay: y[i] for i, k in enumerate(ticks)}

    def due(self, k: int) -> bool:
        """The sensor samples at tick k."""
        return k % self.timing.every == 0

    def update(self, k: int, motion=None) -> np.ndarray:
        """Advance to tick k (k = previous + 1, or the first). ``motion``: the true Motion at
        t_k (one sample), needed when ``due(k)``. Returns the output (n_out,) at t_k."""
        if self._k is not None and k == self._k:
            return self.y
        if self._k is not None and k != self._k + 1:
            raise ValueError(f"sensor {self.name}: tick {k} after tick {self._k}; ticks must come in order")
        self._k = k
        if self._played is not None:
            y = self._played.pop(k, None)
            self.fresh = y is not None
            if self.fresh:
                self.y = y
                self.valid = float(y[self.model.outputs.index("valid")]) if "valid" in self.model.outputs else 1.0
            return self.y
        if self.due(k):
            y, _ = self.measure(self.model.truth(motion))
            self.queue.append((k + self.timing.delay, y[0]))
        self.fresh = False
        while self.queue and self.queue[0][0] <= k:
            _, self.y = self.queue.popleft()
            self.fresh = True
            self.valid = float(self.y[self.model.outputs.index("valid")]) if "valid" in self.model.outputs else 1.0
        return self.y

    def measure(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Measurements (N, n_out) of N consecutive samples of true values x (N, m), drawing
        the next N n_normals normals; also returns the normals. Vectorised (a 1-hour record
        at once) or one sample at a time: the same numbers."""
        w = self.rng.standard_normal((len(x), self.model.n_normals))
        y, self.state = self.model.measure(np.asarray(x, float), w, self.state, self.timing.period, self.noise_on)
        self.n_samples += len(x)
        return y, w

    # -- state (FMU get/set state) ----------------------------------------------------------
    def get_state(self) -> dict:
        return {"rng": self.rng.bit_generator.state, "state": {k: v.copy() for k, v in self.state.items()},
                "queue": [(k, y.copy()) for k, y in self.queue], "y": self.y.copy(), "valid": self.valid,
                "fresh": self.fresh, "n": self.n_samples, "k": self._k}

    def set_state(self, s: dict) -> None:
        self.rng.bit_generator.state = s["rng"]
        self.state = {k: v.copy() for k, v in s["state"].items()}
        self.queue = deque((k, y.copy()) for k, y in s["queue"])
        self.y, self.valid, self.fresh, self.n_samples, self._k = s["y"].copy(), s["valid"], s["fresh"], s["n"], s["k"]
