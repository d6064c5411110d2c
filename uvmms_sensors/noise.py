"""Seeded noise processes of the sensor models: white noise from a density, and a bias
that drifts as a random walk or a first-order Gauss-Markov process.

One recursion serves both bias kinds, exactly discretised over the sample period T:

    b_{n+1} = phi b_n + c w_n,  w_n ~ N(0, 1)
    random walk   (density K, units/s/sqrt(Hz)):          phi = 1,            c = K sqrt(T)
    Gauss-Markov  (std sigma_b, correlation time tau, s): phi = exp(-T/tau),  c = sigma_b sqrt(1 - phi^2)

White noise of density N (units/sqrt(Hz), a datasheet's ARW / VRW / noise density) sampled
every T seconds has the standard deviation N / sqrt(T) (the band-limited white noise of
the Allan-variance literature, IEEE Std 952: sigma_A(tau) = N / sqrt(tau)).

Every draw comes from one ``numpy.random.Generator`` (PCG64) per sensor, seeded by the
sensor's seed; a sensor draws the same standard normals in the same order whether it is
stepped one sample at a time (the monolithic reference, the FMUs) or generated for a whole
record at once (``bias_sequence``, vectorised): both give bit-equal outputs.
"""
from __future__ import annotations

import math

import numpy as np


def generator(seed: int) -> np.random.Generator:
    """The sensor's random stream (PCG64 seeded by ``seed``, a non-negative integer)."""
    return np.random.Generator(np.random.PCG64(int(seed)))


def white_std(density: float, period: float) -> float:
    """Standard deviation of one sample (units) of white noise of ``density`` (units/sqrt(Hz))
    sampled every ``period`` seconds."""
    return float(density) / math.sqrt(period)


def bias_coefficients(kind: str, period: float, *, random_walk: float = 0.0, std: float = 0.0,
                      correlation_time: float = math.inf) -> tuple[float, float]:
    """(phi, c) of b_{n+1} = phi b_n + c w_n for a bias of ``kind`` "random_walk" (density
    ``random_walk``, units/s/sqrt(Hz) = units/sqrt(s)) or "gauss_markov" (stationary ``std``,
    units, and ``correlation_time``, s) sampled every ``period`` s; "none": (1, 0)."""
    if kind == "none":
        return 1.0, 0.0
    if kind == "random_walk":
        return 1.0, float(random_walk) * math.sqrt(period)
    if kind == "gauss_markov":
        phi = math.exp(-period / correlation_time)
        return phi, float(std) * math.sqrt(-math.expm1(-2.0 * period / correlation_time))
    raise ValueError(f"Unknown bias kind {kind!r}. Must be one of 'none', 'random_walk', 'gauss_markov'.")


def bias_sequence(phi: float, c: float, b0: np.ndarray, w: np.ndarray) -> np.ndarray:
    """The biases b_0 .. b_{N-1} (N, d) from b_0 (d,) and the normals w (N, d) (w_{N-1} moves
    the bias past the record). Vectorised (scipy's lfilter, the same recursion, in order)."""
    from scipy.signal import lfilter  # here: importing scipy.signal costs every run's start about 1 s

    w = np.asarray(w, float)
    b0 = np.asarray(b0, float)
    if w.shape[0] == 0:
        return np.empty((0, b0.size))
    out = np.empty_like(w)
    out[0] = b0
    if w.shape[0] > 1:
        # b_{n} = phi b_{n-1} + c w_{n-1}, n >= 1, with b_0 given: filter c w shifted by one
        out[1:] = lfilter([c], [1.0, -phi], w[:-1], axis=0, zi=(phi * b0)[None, :])[0]
    return out
