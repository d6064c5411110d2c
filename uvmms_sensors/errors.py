"""The error chain of one measured vector (a gyro triad, an accelerometer triad, a depth
cell, ...), with the parameters named as datasheets give them:

    y = sat( quant( (1 + s) x + b + n ) )

x the true value (units), s the scale-factor error (1, e.g. 500 ppm = 5e-4), b the bias
(the turn-on bias plus its drift: a random walk or a Gauss-Markov process, ``noise``), n
white noise of density N (units/sqrt(Hz); a gyro's angle random walk ARW in rad/s/sqrt(Hz)
= rad/sqrt(s), an accelerometer's velocity random walk VRW in m/s^2/sqrt(Hz) = m/s/sqrt(s)),
quant rounding to the resolution (0: none) and sat clipping to +-range (inf: none).

Per sample the chain draws 2 d standard normals, white first then the bias's: the same
numbers in the same order stepped or vectorised.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import noise

BIAS_KINDS = ("none", "random_walk", "gauss_markov")


@dataclass(frozen=True)
class AxisErrors:
    """Errors of a d-axis measurement (every axis alike). Units: those of the measured
    quantity (u): noise_density u/sqrt(Hz), bias u, bias_random_walk u/s/sqrt(Hz),
    bias_instability u (the Gauss-Markov bias's stationary std), correlation_time s,
    scale_factor 1, range u, resolution u."""

    noise_density: float = 0.0
    bias: float = 0.0  # turn-on bias, every axis
    bias_model: str = "none"  # "none" | "random_walk" | "gauss_markov"
    bias_random_walk: float = 0.0
    bias_instability: float = 0.0
    correlation_time: float = math.inf
    scale_factor: float = 0.0
    range: float = math.inf
    resolution: float = 0.0

    def problems(self, path: str) -> list[tuple[str, str]]:
        """Every bad parameter as (field, message), field under ``path``."""
        out = []
        for name in ("noise_density", "bias_random_walk", "bias_instability", "resolution"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                out.append((f"{path}.{name}", f"expected a finite number >= 0, got {v!r}"))
        if not math.isfinite(self.bias):
            out.append((f"{path}.bias", f"expected a finite number, got {self.bias!r}"))
        if not (math.isfinite(self.scale_factor) and self.scale_factor > -1):
            out.append((f"{path}.scale_factor", f"expected a finite number > -1 (a fraction: 500 ppm = 5e-4), "
                                                f"got {self.scale_factor!r}"))
        if not self.range > 0:
            out.append((f"{path}.range", f"expected a number > 0 (the full scale, +-range), got {self.range!r}"))
        if self.bias_model not in BIAS_KINDS:
            out.append((f"{path}.bias_model", f"unknown value {self.bias_model!r}; expected one of {list(BIAS_KINDS)}"))
        tau = self.correlation_time
        if self.bias_model == "gauss_markov" and not (tau > 0 and math.isfinite(tau)):
            out.append((f"{path}.correlation_time", "a Gauss-Markov bias needs a finite correlation_time > 0 (s), "
                                                    f"got {self.correlation_time!r}"))
        return out

    def coefficients(self, period: float) -> tuple[float, float, float]:
        """(white std per sample, phi, c) at the sample period (s)."""
        phi, c = noise.bias_coefficients(self.bias_model, period, random_walk=self.bias_random_walk,
                                         std=self.bias_instability, correlation_time=self.correlation_time)
        return noise.white_std(self.noise_density, period), phi, c

    def apply(self, x: np.ndarray, w: np.ndarray, b0: np.ndarray, period: float, noise_on: bool = True
              ) -> tuple[np.ndarray, np.ndarray]:
        """Measured values (N, d) of the true values x (N, d) with the normals w (N, 2d) and
        the bias b0 (d,) at the first sample; returns (y, the bias after the last sample).
        ``noise_on`` False: no white noise and no drift (the bias stays b0; scale factor,
        resolution and range still act)."""
        x = np.asarray(x, float)
        d = x.shape[1]
        sw, phi, c = self.coefficients(period)
        if noise_on:
            b = noise.bias_sequence(phi, c, b0, w[:, d:])
            b_next = phi * b[-1] + c * w[-1, d:] if len(b) else np.asarray(b0, float)
            y = (1.0 + self.scale_factor) * x + b + sw * w[:, :d]
        else:
            b_next = np.asarray(b0, float)  # (the deterministic errors stay: scale factor, bias held)
            y = (1.0 + self.scale_factor) * x + b_next
        if self.resolution > 0:
            y = self.resolution * np.round(y / self.resolution)
        if math.isfinite(self.range):
            y = np.clip(y, -self.range, self.range)
        return y, b_next
