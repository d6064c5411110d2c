"""Current depth profiles: a horizontal velocity that depends on the depth d = z - surface only.

* :class:`TableProfile`: rows (d_i, V_i), V linear in d between them, held at the first / last
  row outside [d_0, d_n] (vertical gradient 0 there).
* :class:`PowerLawProfile`: the 1/7 power law from the seabed (e.g. Soulsby 1997, "Dynamics of
  Marine Sands", sec. 3.3; DNV-RP-C205 sec. 4.1.4): V(d) = V_ref ((h - d) / (h - d_ref))^alpha,
  alpha = 1/7 by default, h the water depth, d_ref the depth where V_ref is given (default the
  surface); V = 0 at and below the seabed, held at the surface value above the SWL.

A profile is horizontal (its vertical component is zero): a vertical velocity varying with depth
would not conserve mass. Its only gradient is d V / dz, so its own convective term
(V . grad) V is zero; with waves it is not (the waves' vertical velocity carries the shear).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["TableProfile", "PowerLawProfile"]


@dataclass(frozen=True, eq=False)
class TableProfile:
    """V(d) linear between rows. depths (m,) m, strictly increasing, >= 0 (below the SWL);
    velocities (m, 2) m/s (north, east)."""

    depths: np.ndarray
    velocities: np.ndarray

    def evaluate(self, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(V (n, 3) m/s, dV/dz (n, 3) 1/s) at depths d (n,) m."""
        d = np.asarray(d, dtype=float)
        D, V = self.depths, self.velocities
        v = np.zeros((d.shape[0], 3))
        dv = np.zeros((d.shape[0], 3))
        for c in range(2):
            v[:, c] = np.interp(d, D, V[:, c])
        if D.shape[0] > 1:
            i = np.clip(np.searchsorted(D, d, side="right") - 1, 0, D.shape[0] - 2)
            slope = (V[i + 1] - V[i]) / (D[i + 1] - D[i])[:, None]
            inside = (d >= D[0]) & (d <= D[-1])
            dv[:, :2] = np.where(inside[:, None], slope, 0.0)
        return v, dv


@dataclass(frozen=True, eq=False)
class PowerLawProfile:
    """V(d) = V_ref ((h - d) / (h - d_ref))^alpha. velocity (2,) m/s at d_ref (m); h m (finite)."""

    velocity: np.ndarray
    water_depth: float
    reference_depth: float = 0.0
    exponent: float = 1.0 / 7.0

    def evaluate(self, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(V (n, 3) m/s, dV/dz (n, 3) 1/s) at depths d (n,) m."""
        d = np.asarray(d, dtype=float)
        h, al = self.water_depth, self.exponent
        above = d < 0.0
        dd = np.where(above, 0.0, d)
        s = np.clip(h - dd, 0.0, None)  # height above the seabed (m)
        f = (s / (h - self.reference_depth)) ** al
        with np.errstate(divide="ignore", invalid="ignore"):
            df = np.where((s > 0) & ~above, -al * f / s, 0.0)  # d f / d d (= d f / d z)
        v = np.zeros((d.shape[0], 3))
        dv = np.zeros((d.shape[0], 3))
        v[:, :2] = f[:, None] * self.velocity[None, :]
        dv[:, :2] = df[:, None] * self.velocity[None, :]
        return v, dv
