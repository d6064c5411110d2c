"""Points of a study: grids and lists (full factorial), distributions sampled on the unit
hypercube by random (seeded), Latin hypercube or Sobol sequence and mapped through each
distribution's inverse CDF, and Saltelli's design for Sobol indices."""
from __future__ import annotations

import itertools
import warnings
from dataclasses import dataclass

import numpy as np

METHODS = ("random", "lhs", "sobol")
DISTRIBUTIONS = {  # type -> its keys
    "uniform": ("low", "high"),
    "normal": ("mean", "std"),
    "lognormal": ("mu", "sigma"),  # ln X ~ N(mu, sigma^2): median e^mu
}


@dataclass(frozen=True)
class Distribution:
    type: str
    a: float  # low | mean | mu
    b: float  # high | std | sigma

    def ppf(self, u: np.ndarray) -> np.ndarray:
        """The inverse CDF at u in (0, 1)."""
        from scipy.special import ndtri

        u = np.asarray(u, float)
        if self.type == "uniform":
            return self.a + (self.b - self.a) * u
        z = ndtri(np.clip(u, 1e-12, 1 - 1e-12))  # a Sobol point 0 would map to -inf
        return self.a + self.b * z if self.type == "normal" else np.exp(self.a + self.b * z)


def unit_samples(method: str, n: int, d: int, seed: int) -> np.ndarray:
    """(n, d) points in [0, 1)^d."""
    from scipy.stats import qmc

    if d == 0:
        return np.zeros((n, 0))
    if method == "random":
        return np.random.default_rng(seed).random((n, d))
    if method == "lhs":
        return qmc.LatinHypercube(d, seed=seed).random(n)
    with warnings.catch_warnings():  # "balance properties need n = 2^m": said in docs/studies.md
        warnings.simplefilter("ignore", UserWarning)
        return qmc.Sobol(d, scramble=True, seed=seed).random(n)


def saltelli(method: str, n: int, d: int, seed: int) -> np.ndarray:
    """Saltelli's design for first-order and total indices: for each of n base points the
    rows A, AB_1 .. AB_d, B (AB_i: A with column i from B), (n (d + 2), d) in [0, 1)^d, in
    SALib's order (``SALib.sample.sobol`` with calc_second_order=False)."""
    base = unit_samples(method, n, 2 * d, seed)
    A, B = base[:, :d], base[:, d:]
    out = np.empty((n, d + 2, d))
    out[:, 0] = A
    for i in range(d):
        out[:, 1 + i] = A
        out[:, 1 + i, i] = B[:, i]
    out[:, d + 1] = B
    return out.reshape(n * (d + 2), d)


def factorial(axes: list[list]) -> list[tuple]:
    """Every combination of the grid/list values, the last axis varying fastest."""
    return list(itertools.product(*axes)) if axes else [()]
