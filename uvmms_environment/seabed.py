"""The seabed: a plane at a depth (optionally tilted) or a height map, in the world frame
(NED: z down, depths positive). One job: the signed height of a point above the bottom and
the bottom's upward normal there (``uvmms_environment.contact`` turns them into forces)."""
from __future__ import annotations

import dataclasses
import math

import numpy as np


@dataclasses.dataclass(frozen=True)
class Seabed:
    """``depth`` (m, positive down) of the bottom under the origin; ``slope`` (rad) a tilt
    of the plane: (about x, about y), the bottom getting deeper toward +y for a positive
    first angle and toward +x for a positive second one; or a height map: ``grid_x`` (nx,),
    ``grid_y`` (ny,) m, increasing, and ``depths`` (nx, ny) m, bilinear between the nodes,
    the edge values beyond them (then ``depth`` and ``slope`` are not used)."""

    depth: float
    slope: tuple[float, float] = (0.0, 0.0)
    grid_x: tuple | None = None
    grid_y: tuple | None = None
    depths: tuple | None = None

    @property
    def is_map(self) -> bool:
        return self.depths is not None

    def bottom(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(z_b, dz_b/dx, dz_b/dy) of the bottom under the points (x, y) (arrays of one shape)."""
        x, y = np.asarray(x, float), np.asarray(y, float)
        if not self.is_map:
            gx, gy = math.tan(self.slope[1]), math.tan(self.slope[0])
            return self.depth + gx * x + gy * y, np.full(x.shape, gx), np.full(x.shape, gy)
        X, Y, Z = np.asarray(self.grid_x, float), np.asarray(self.grid_y, float), np.asarray(self.depths, float)
        xc, yc = np.clip(x, X[0], X[-1]), np.clip(y, Y[0], Y[-1])
        i = np.clip(np.searchsorted(X, xc) - 1, 0, len(X) - 2)
        j = np.clip(np.searchsorted(Y, yc) - 1, 0, len(Y) - 2)
        hx, hy = X[i + 1] - X[i], Y[j + 1] - Y[j]
        u, v = (xc - X[i]) / hx, (yc - Y[j]) / hy
        z00, z10, z01, z11 = Z[i, j], Z[i + 1, j], Z[i, j + 1], Z[i + 1, j + 1]
        zb = (1 - u) * (1 - v) * z00 + u * (1 - v) * z10 + (1 - u) * v * z01 + u * v * z11
        dzdx = ((1 - v) * (z10 - z00) + v * (z11 - z01)) / hx * (x == xc)
        dzdy = ((1 - u) * (z01 - z00) + u * (z11 - z10)) / hy * (y == yc)
        return zb, dzdx, dzdy

    def height_and_normal(self, p) -> tuple[np.ndarray, np.ndarray]:
        """For points p (n, 3) m, world: the signed distance above the bottom (n,) m
        (positive in the water; for a plane exact, for a map its vertical gap times the
        local cosine) and the bottom's unit normal (n, 3), pointing up into the water."""
        p = np.atleast_2d(np.asarray(p, float))
        zb, gx, gy = self.bottom(p[:, 0], p[:, 1])
        nrm = np.sqrt(1.0 + gx * gx + gy * gy)
        n = np.stack([gx, gy, -np.ones_like(gx)], axis=1) / nrm[:, None]
        return (zb - p[:, 2]) / nrm, n

    def depth_under(self, x: float, y: float) -> float:
        return float(self.bottom(np.array([x]), np.array([y]))[0][0])
