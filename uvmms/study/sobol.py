"""First-order and total Sobol indices from Saltelli's design (``samplers.saltelli``):
first order by Saltelli et al. (2010), S_i = mean(f_B (f_ABi - f_A)) / V, total by Jansen
(1999), ST_i = mean((f_A - f_ABi)^2) / (2 V), with V the variance of f over A and B
together, f standardised first over all runs (centring makes the first-order estimator's
spread smaller): what SALib's ``sobol.analyze`` does (a test checks ours against it).
Confidence intervals by bootstrap over the base points (seeded)."""
from __future__ import annotations

import numpy as np


def _indices(fA, fB, fAB):
    V = np.var(np.concatenate([fA, fB]))
    S1 = np.mean(fB[:, None] * (fAB - fA[:, None]), axis=0) / V
    ST = 0.5 * np.mean((fA[:, None] - fAB) ** 2, axis=0) / V
    return S1, ST


def sobol_indices(y, d: int, *, n_boot: int = 200, seed: int = 0, level: float = 0.95) -> dict:
    """``y``: the metric over Saltelli's design, length n (d + 2), rows in the design's
    order. Returns {"S1", "ST", "S1_conf", "ST_conf"} (arrays of d; conf: half-width of the
    ``level`` bootstrap interval, normal approximation as SALib's). NaN entries (failed
    runs) leave their base point out."""
    y = np.asarray(y, float).reshape(-1, d + 2)
    y = y[np.all(np.isfinite(y), axis=1)]
    if len(y) >= 2 and np.ptp(y) > 0:
        y = (y - y.mean()) / y.std()
    else:
        nan = np.full(d, np.nan)
        return {"S1": nan, "ST": nan, "S1_conf": nan, "ST_conf": nan, "n": len(y)}
    fA, fAB, fB = y[:, 0], y[:, 1:d + 1], y[:, d + 1]
    S1, ST = _indices(fA, fB, fAB)
    rng = np.random.default_rng(seed)
    boot = [_indices(fA[k], fB[k], fAB[k]) for k in (rng.integers(len(y), size=len(y)) for _ in range(n_boot))]
    from scipy.stats import norm

    z = norm.ppf(0.5 + level / 2)
    return {"S1": S1, "ST": ST, "S1_conf": z * np.std([b[0] for b in boot], axis=0, ddof=1),
            "ST_conf": z * np.std([b[1] for b in boot], axis=0, ddof=1), "n": len(y)}
