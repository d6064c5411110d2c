"""Linear (Airy) waves: the dispersion relation, regular and irregular seas, their kinematics.

Conventions (world frame NED, ``docs/conventions.md``): x north, y east, z down. The still-water
level (SWL) is the plane z = ``surface``; zeta = surface - z is the height above it (up), the
seabed is at zeta = -h (h the water depth, ``math.inf`` for deep water). A wave component i has
amplitude a_i (m), angular frequency omega_i (rad/s), wavenumber k_i (rad/m), direction beta_i
(rad, the heading it travels toward, from north toward east) and phase phi_i (rad):

    chi_i   = k_i (x cos beta_i + y sin beta_i) - omega_i t + phi_i
    eta     = sum_i a_i cos chi_i                                  elevation above the SWL (up)
    u_i     = a_i omega_i Ch_i(zeta) cos chi_i                     horizontal, along beta_i
    w_i     = a_i omega_i Sh_i(zeta) sin chi_i                     vertical, up
    Ch_i    = cosh k_i (zeta + h) / sinh k_i h,  Sh_i = sinh k_i (zeta + h) / sinh k_i h
            (deep water: Ch_i = Sh_i = exp(k_i zeta))
    omega_i^2 = g k_i tanh k_i h                                   dispersion relation

(Dean & Dalrymple 1991, "Water Wave Mechanics for Engineers and Scientists", ch. 3-4; DNV-RP-C205
2010, sec. 3.2.) The hydrostatic part of the wave's dynamic pressure on buoyancy is not modelled:
the field gives the flow's velocity and acceleration only.

Above the SWL the linear kinematics are not defined; two rules (``stretching``):

* ``wheeler`` (Wheeler 1970, DNV-RP-C205 sec. 3.3.3): the kinematics at zeta are those of the linear
  field at zeta' = h (zeta - eta) / (h + eta) (deep water: zeta' = zeta - eta), which maps the
  instantaneous surface to the SWL and keeps the seabed; eta is the elevation of all components
  together. Derivatives in x, y, t carry d zeta'/d eta times the elevation's derivatives.
* ``none``: a cut-off at the SWL: for zeta > 0 the kinematics are those at zeta = 0 (no
  vertical gradient there).

In both, a point above the instantaneous surface (out of the water) gets the surface's kinematics
(zeta' held at 0). Every point is also held at the seabed (zeta >= -h).

Irregular seas (:func:`irregular_components`): a JONSWAP or Pierson-Moskowitz spectrum S(omega)
of significant height Hs and peak period Tp, cut into ``components`` bins of equal width over
``frequency_range``; component i has a frequency drawn uniformly within its bin (so the sea does
not repeat after 2 pi / d_omega), amplitude a_i = sqrt(2 S(omega_i) d_omega), a phase uniform in
[0, 2 pi) and a direction drawn from the spreading function D(theta) ~ cos^n(theta - beta) on
|theta - beta| < pi/2 (one direction per frequency: every component keeps its energy, so the
variance does not depend on the directions drawn). The draws come from
``numpy.random.Generator(PCG64(seed))`` in a fixed order: a seed gives one sea.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

__all__ = ["wavenumber", "pierson_moskowitz", "jonswap", "spectrum_variance", "WaveComponents",
           "regular_component", "irregular_components", "SPECTRA", "STRETCHING", "wave_kinematics"]

SPECTRA = ("jonswap", "pierson_moskowitz")
STRETCHING = ("wheeler", "none")


# ------------------------------------------------------------------------------ dispersion
def wavenumber(omega, h: float, g: float) -> np.ndarray:
    """k solving omega^2 = g k tanh(k h) (finite depth h, m) or k = omega^2 / g (h = inf).

    Args: omega (...,) rad/s, > 0; h m (> 0 or math.inf); g m/s^2 (> 0).
    Returns: k (...,) rad/m, with |omega^2 - g k tanh(k h)| <= 1e-14 omega^2.
    Newton on f(k) = g k tanh(k h) - omega^2 from the deep-water k (f is increasing and concave
    in k, so from above Newton converges monotonically)."""
    omega = np.asarray(omega, dtype=float)
    k0 = omega * omega / g
    if math.isinf(h):
        return k0
    # start from the larger of the deep and shallow-water values: f(k) >= 0 there
    k = np.maximum(k0, omega / math.sqrt(g * h))
    for _ in range(100):
        th = np.tanh(k * h)
        f = g * k * th - omega * omega
        df = g * th + g * k * h * (1.0 - th * th)
        dk = f / df
        k = k - dk
        if np.all(np.abs(dk) <= 1e-16 * k):
            break
    return k


# ------------------------------------------------------------------------------ spectra
def pierson_moskowitz(omega, hs: float, tp: float) -> np.ndarray:
    """Pierson-Moskowitz spectrum in Hs, Tp form (DNV-RP-C205 eq. 3.5.5.1), m^2 s/rad:
    S(omega) = 5/16 Hs^2 omega_p^4 omega^-5 exp(-5/4 (omega / omega_p)^-4); its integral is Hs^2/16."""
    w = np.asarray(omega, dtype=float)
    wp = 2.0 * math.pi / tp
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        s = 5.0 / 16.0 * hs * hs * wp ** 4 * w ** -5.0 * np.exp(-1.25 * (w / wp) ** -4.0)
    # omega below about 1e-61 rad/s: w^-5 overflows to inf times exp(...) = 0, nan; S's limit there is 0
    return np.where((w > 0) & np.isfinite(s), s, 0.0)


def _jonswap_shape(omega, tp: float, gamma: float) -> np.ndarray:
    """PM(Hs = 1) times the peak enhancement gamma^exp(-(omega - omega_p)^2 / (2 sigma^2 omega_p^2))."""
    w = np.asarray(omega, dtype=float)
    wp = 2.0 * math.pi / tp
    sigma = np.where(w <= wp, 0.07, 0.09)
    return pierson_moskowitz(w, 1.0, tp) * gamma ** np.exp(-0.5 * ((w - wp) / (sigma * wp)) ** 2)


def _quad(f, lo: float, hi: float, pieces: int = 400) -> float:
    """Gauss-Legendre (20 points) on ``pieces`` equal sub-intervals of [lo, hi]: exact to rounding
    for the smooth spectra here (their peak is wider than a sub-interval)."""
    x, wts = np.polynomial.legendre.leggauss(20)
    edges = np.linspace(lo, hi, pieces + 1)
    mid, half = 0.5 * (edges[1:] + edges[:-1]), 0.5 * np.diff(edges)
    pts = (mid[:, None] + half[:, None] * x[None, :]).ravel()
    return float(np.sum(f(pts).reshape(pieces, -1) * (half[:, None] * wts[None, :])))


def _pm_tail(w: float, wp: float) -> float:
    """The integral of PM(Hs = 1) from w to infinity: (1 - exp(-5/4 (omega_p / w)^4)) / 16."""
    return -math.expm1(-1.25 * (wp / w) ** 4) / 16.0


@functools.lru_cache(maxsize=64)
def _jonswap_norm(tp: float, gamma: float) -> float:
    """A_gamma such that the JONSWAP spectrum's integral over (0, inf) is exactly Hs^2/16 (by
    quadrature; DNV-RP-C205's closed form 1 - 0.287 ln(gamma) is within about 1 % of it). Below
    0.2 omega_p the spectrum is below exp(-780); above 10 omega_p the peak factor is 1 to
    exp(-5000) and the PM tail is integrated in closed form."""
    wp = 2.0 * math.pi / tp
    m0 = _quad(lambda w: _jonswap_shape(w, tp, gamma), 0.2 * wp, 10 * wp) + _pm_tail(10 * wp, wp)
    return (1.0 / 16.0) / m0


def jonswap(omega, hs: float, tp: float, gamma: float = 3.3) -> np.ndarray:
    """JONSWAP spectrum (DNV-RP-C205 eq. 3.5.5.3; sigma 0.07 below the peak, 0.09 above), m^2 s/rad,
    normalised so that its integral is Hs^2/16 (see :func:`_jonswap_norm`). gamma = 1 is PM."""
    return hs * hs * _jonswap_norm(float(tp), float(gamma)) * _jonswap_shape(omega, tp, gamma)


def spectrum_variance(kind: str, hs: float, tp: float, gamma: float, w_lo: float, w_hi: float) -> float:
    """The integral of the spectrum over [w_lo, w_hi] rad/s (m^2): the elevation variance a sea
    cut to that range can have (Hs^2/16 for the whole range)."""
    wp = 2.0 * math.pi / tp
    f = (lambda w: jonswap(w, hs, tp, gamma)) if kind == "jonswap" else (lambda w: pierson_moskowitz(w, hs, tp))
    lo, top = max(w_lo, 0.2 * wp), min(w_hi, 10 * wp)
    m = _quad(f, lo, top) if top > lo else 0.0
    if w_hi > 10 * wp:  # the tail, where JONSWAP is PM times its norm
        c = hs * hs * (_jonswap_norm(float(tp), float(gamma)) if kind == "jonswap" else 1.0)
        m += c * (_pm_tail(max(w_lo, 10 * wp), wp) - (_pm_tail(w_hi, wp) if math.isfinite(w_hi) else 0.0))
    return m


# ------------------------------------------------------------------------------ components
@dataclass(frozen=True, eq=False)
class WaveComponents:
    """N linear wave components: amplitude (m), omega (rad/s), k (rad/m), direction (rad), phase (rad)."""

    amplitude: np.ndarray
    omega: np.ndarray
    k: np.ndarray
    direction: np.ndarray
    phase: np.ndarray

    def __len__(self) -> int:
        return int(self.amplitude.shape[0])

    @staticmethod
    def concatenate(parts: "list[WaveComponents]") -> "WaveComponents":
        cat = lambda name: np.concatenate([getattr(p, name) for p in parts]) if parts else np.zeros(0)  # noqa: E731
        return WaveComponents(*(cat(n) for n in ("amplitude", "omega", "k", "direction", "phase")))

    @functools.cached_property
    def coefficients(self) -> dict:
        """Per-component products the kinematics multiply by, stacked so that each of
        cos chi, sin chi, Ch cos chi ... meets one matrix (computed once per sea)."""
        a, w, k, b = self.amplitude, self.omega, self.k, self.direction
        cb, sb = np.cos(b), np.sin(b)
        aw, awk = a * w, a * w * k
        st = lambda *cols: np.ascontiguousarray(np.column_stack(cols))  # noqa: E731
        return {"kx": k * cb, "ky": k * sb,
                "cos": st(a), "sin": st(a * w, -a * k * cb, -a * k * sb),  # eta; eta_t, eta_x, eta_y
                "C_cos": st(aw * cb, aw * sb),  # u_x, u_y
                "S_sin": st(aw),  # w (up)
                "C_sin": st(aw * w * cb, aw * w * sb, -awk * cb * cb, -awk * cb * sb, -awk * sb * sb, -awk),
                "S_cos": st(aw * w, -awk * cb, -awk * sb, awk * cb, awk * sb)}

    def variance(self) -> float:
        """sum a_i^2 / 2 (m^2): the elevation's variance over a long time."""
        return float(0.5 * np.sum(self.amplitude ** 2))


def regular_component(height: float, period: float, direction: float, phase: float, h: float,
                      g: float) -> WaveComponents:
    """One Airy wave of height H (crest to trough, m; a = H/2) and period T (s)."""
    w = np.array([2.0 * math.pi / period])
    return WaveComponents(np.array([0.5 * height]), w, wavenumber(w, h, g), np.array([float(direction)]),
                          np.array([float(phase)]))


def spreading_sample(rng: np.random.Generator, n_exp: float, beta: float, size: int) -> np.ndarray:
    """``size`` directions from D(theta) ~ cos^n(theta - beta), |theta - beta| < pi/2 (n = 0 spread
    evenly over the half plane; use ``None`` for long-crested), by inverting its CDF on a fine grid."""
    x = np.linspace(-0.5 * math.pi, 0.5 * math.pi, 4097)
    d = np.cos(x) ** n_exp if n_exp > 0 else np.ones_like(x)
    cdf = np.concatenate([[0.0], np.cumsum(0.5 * (d[1:] + d[:-1]) * np.diff(x))])
    return beta + np.interp(rng.random(size) * cdf[-1], cdf, x)


def irregular_components(kind: str, hs: float, tp: float, *, gamma: float = 3.3, direction: float = 0.0,
                         spreading: float | None = None, components: int = 200,
                         frequency_range: tuple[float, float] | None = None, seed: int = 0,
                         h: float = math.inf, g: float = 9.81) -> WaveComponents:
    """A seeded irregular sea (module docstring). frequency_range rad/s, default
    [0.5, 5] omega_p (more than 99.7 % of a PM spectrum's energy)."""
    wp = 2.0 * math.pi / tp
    lo, hi = (0.5 * wp, 5.0 * wp) if frequency_range is None else frequency_range
    rng = np.random.Generator(np.random.PCG64(int(seed)))
    dw = (hi - lo) / components
    omega = lo + dw * (np.arange(components) + rng.random(components))  # one frequency in each bin
    phase = 2.0 * math.pi * rng.random(components)
    if spreading is None:
        beta = np.full(components, float(direction))
    else:
        beta = spreading_sample(rng, spreading, float(direction), components)
    s = jonswap(omega, hs, tp, gamma) if kind == "jonswap" else pierson_moskowitz(omega, hs, tp)
    return WaveComponents(np.sqrt(2.0 * s * dw), omega, wavenumber(omega, h, g), beta, phase)


# ------------------------------------------------------------------------------ kinematics
def _depth_functions(kz: np.ndarray, kh: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Ch = cosh k(zeta+h) / sinh kh and Sh = sinh k(zeta+h) / sinh kh, from kz = k zeta (<= 0)
    and kh = k h (N,) (inf: deep water), in exponentials that neither overflow nor cancel."""
    e = np.exp(kz)
    if math.isinf(kh[0]):  # deep water (one depth for every component)
        return e, e
    r = np.exp(-kz - 2.0 * kh)  # e^{-k(zeta + 2h)}
    den = 1.0 - np.exp(-2.0 * kh)
    return (e + r) / den, (e - r) / den


def wave_kinematics(waves: WaveComponents, points: np.ndarray, t: float, *, surface: float, h: float,
                    stretching: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Elevation and flow of the waves at n points at time t.

    Args: points (n, 3) m, world NED; t s; surface: z of the SWL (m); h water depth (m, or inf);
    stretching: 'wheeler' or 'none' (module docstring).
    Returns: eta (n,) m (up, at each point's x, y); v (n, 3) m/s; dv_dt (n, 3) m/s^2 (local,
    at the fixed point); J (n, 3, 3) 1/s with J[:, a, b] = d v_a / d x_b (world)."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    n, N = p.shape[0], len(waves)
    if N == 0:
        return np.zeros(n), np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3, 3))
    co = waves.coefficients
    k = waves.k
    chi = np.outer(p[:, 0], co["kx"]) + np.outer(p[:, 1], co["ky"]) + (waves.phase - waves.omega * t)  # (n, N)
    cos_c, sin_c = np.cos(chi), np.sin(chi)
    eta = (cos_c @ co["cos"])[:, 0]
    zeta = surface - p[:, 2]
    if stretching == "wheeler":
        e_t, e_x, e_y = (sin_c @ co["sin"]).T  # d eta / dt, dx, dy
        if math.isinf(h):
            zs, dzs_dzeta, dzs_deta = zeta - eta, np.ones(n), -np.ones(n)
        else:
            zs = h * (zeta - eta) / (h + eta)
            dzs_dzeta, dzs_deta = h / (h + eta), -h * (h + zeta) / (h + eta) ** 2
    else:
        e_t = e_x = e_y = np.zeros(n)
        zs, dzs_dzeta, dzs_deta = zeta.copy(), np.ones(n), np.zeros(n)
    held = (zs > 0.0) | (zs < -h)  # above the (stretched) surface, below the seabed: held there
    zs = np.clip(zs, -h, 0.0)
    dzs_dzeta, dzs_deta = np.where(held, 0.0, dzs_dzeta), np.where(held, 0.0, dzs_deta)
    Ch, Sh = _depth_functions(np.outer(zs, k), k * h)
    u_x, u_y = (Ch * cos_c @ co["C_cos"]).T
    w_up = (Sh * sin_c @ co["S_sin"])[:, 0]
    cs = Ch * sin_c @ co["C_sin"]  # (n, 6)
    sc = Sh * cos_c @ co["S_cos"]  # (n, 5)
    v = np.column_stack([u_x, u_y, -w_up])
    dv_dt = np.column_stack([cs[:, 0], cs[:, 1], sc[:, 0]])
    # partials at fixed zeta': d/dx (chi_x = k cos b), d/dy; and d/dzeta'
    J = np.empty((n, 3, 3))
    J[:, 0, 0], J[:, 0, 1], J[:, 1, 1] = cs[:, 2], cs[:, 3], cs[:, 4]
    J[:, 1, 0] = cs[:, 3]
    J[:, 2, 0], J[:, 2, 1] = sc[:, 1], sc[:, 2]  # v_z = -w: d/dx of -w
    dv_dzs = np.column_stack([sc[:, 3], sc[:, 4], cs[:, 5]])  # d v / d zeta'
    # zeta' = zeta'(zeta, eta(x, y, t)), zeta = surface - z
    J[:, :, 0] += dv_dzs * (dzs_deta * e_x)[:, None]
    J[:, :, 1] += dv_dzs * (dzs_deta * e_y)[:, None]
    J[:, :, 2] = -dv_dzs * dzs_dzeta[:, None]
    dv_dt += dv_dzs * (dzs_deta * e_t)[:, None]
    return eta, v, dv_dt, J


def elevation_series(waves: WaveComponents, xy: np.ndarray, times: np.ndarray, chunk: int = 4096) -> np.ndarray:
    """eta(t) (m, up) at one horizontal position xy (2,) m over ``times`` (m,) s, vectorised in
    chunks of times (a 3-hour record at 0.5 s: 21600 x N cosines)."""
    a, w, k, b = waves.amplitude, waves.omega, waves.k, waves.direction
    x0 = k * (xy[0] * np.cos(b) + xy[1] * np.sin(b)) + waves.phase
    times = np.asarray(times, dtype=float)
    out = np.empty(times.shape[0])
    for i in range(0, times.shape[0], chunk):
        tt = times[i:i + chunk]
        out[i:i + chunk] = np.cos(x0[None, :] - np.outer(tt, w)) @ a
    return out
