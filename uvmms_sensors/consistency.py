"""The estimator's consistency (Bar-Shalom, Li, Kirubarajan, "Estimation with Applications
to Tracking and Navigation", 2001, sec. 5.4.2): the normalised estimation error squared

    NEES_k = e_k^T P_k^-1 e_k,   e_k the estimate's error at t_k, P_k the filter's covariance of it

is chi-square with n degrees of freedom (n = dim e) for a consistent filter. Its ensemble
average over M independent runs, eps_k = (1/M) sum_i NEES_k^i, has M eps_k ~ chi2(n M):
the two-sided 95 % interval of eps_k is [chi2.ppf(0.025, n M), chi2.ppf(0.975, n M)] / M,
and a consistent filter keeps eps_k inside it at about 95 % of the times k.

The ensemble is cheap: the filter (``navigation.Navigation``, the one the runs step) fed by
the truth a run recorded (``truth_motion``), every sensor measured over the whole record at
once (``Navigation.preload``: the same numbers as stepping), once per member with every
seed moved by ``SEED_STRIDE`` * member. Member 0 is the run itself (its own seeds), so it
reproduces the run's estimate: the check that the replay is the run's filter.
"""
from __future__ import annotations

import dataclasses

import numpy as np
from scipy.stats import chi2

from . import ekf as ek
from .kinematics import rot_from_quat
from .models import Motion

SEED_STRIDE = 1000  # member i's seeds: the scenario's + 1000 i (every sensor's and the initial estimate's)


def truth_motion(info: dict) -> Motion:
    """The true Motion at every logged tick of a run's ``info["navigation"]`` (its "true"
    [p, Q, nu] rows (N, 13) and "true_nu_dot" (N, 6); logged at every control tick)."""
    x = np.asarray(info["true"], float)
    return Motion(p=x[:, 0:3], R=rot_from_quat(x[:, 3:7]), nu=x[:, 7:13], nu_dot=np.asarray(info["true_nu_dot"], float))


def with_seeds(nav_spec, member: int):
    """``nav_spec`` (a ``config.NavigationSpec``) with every seed moved by SEED_STRIDE * member."""
    off = SEED_STRIDE * int(member)
    sens = tuple(dataclasses.replace(s, timing=dataclasses.replace(s.timing, seed=s.timing.seed + off))
                 for s in nav_spec.sensors)
    est = nav_spec.estimator
    return dataclasses.replace(nav_spec, sensors=sens,
                               estimator=None if est is None else dataclasses.replace(est, seed=est.seed + off))


def _log_so3(R: np.ndarray) -> np.ndarray:
    """(N, 3) rotation vectors of (N, 3, 3) rotations (angles below pi)."""
    c = np.clip((np.trace(R, axis1=1, axis2=2) - 1) / 2, -1.0, 1.0)
    a = np.arccos(c)
    v = np.stack([R[:, 2, 1] - R[:, 1, 2], R[:, 0, 2] - R[:, 2, 0], R[:, 1, 0] - R[:, 0, 1]], axis=1)
    s = np.where(a < 1e-8, 0.5, a / (2 * np.sin(np.maximum(a, 1e-8))))
    return v * s[:, None]


def replay(nav_spec, x0, step_size: float, truth: Motion, member: int = 0, *, rows: bool = False) -> dict:
    """The filter of ``nav_spec`` (with member's seeds) over the recorded ``truth`` (N ticks).

    Returns "estimate" (N, 21: ``navigation.ESTIMATE_NAMES``; with ``rows``), "error" (N, 9) the error
    state as the filter defines it (what corrects the estimate into the truth: p_true = p_hat +
    dp, v_true = v_hat + dv, R_true = R_hat exp([dtheta]x); m, m/s world, rad vehicle axes) and
    "P" (N, 9, 9) the filter's covariance of it, at every tick."""
    nav = with_seeds(nav_spec, member).build(np.asarray(x0, float), step_size)
    if nav.filter is None:
        raise ValueError("consistency: the scenario has no estimator")
    N = len(truth.p)
    nav.preload(truth, N)
    est = np.empty((N, 21)) if rows else None
    p_hat, v_hat, R_hat = np.empty((N, 3)), np.empty((N, 3)), np.empty((N, 3, 3))
    P = np.empty((N, 9, 9))
    for k in range(N):
        nav.observe(k, None)
        f = nav.filter
        if rows:
            est[k] = nav.estimate_row()
        p_hat[k], v_hat[k], R_hat[k] = f.p, f.v, f.R()
        P[k] = f.P[:9, :9]
        nav.sample_inertial(k, None)
    v_true = np.einsum("nij,nj->ni", truth.R, truth.nu[:, 3:])
    dth = _log_so3(np.einsum("nji,njk->nik", R_hat, truth.R))
    return {"estimate": est, "error": np.hstack([truth.p - p_hat, v_true - v_hat, dth]), "P": P}


def nees(error: np.ndarray, P: np.ndarray, block=ek.SL_DP) -> np.ndarray:
    """(N,) e^T P^-1 e of the error's ``block`` (default the position: 3 dof) with the full
    covariance block (correlations between the axes included)."""
    e = error[:, block]
    Pb = P[:, block, block]
    return np.einsum("ni,ni->n", e, np.linalg.solve(Pb, e[..., None])[..., 0])


def interval(dof: int, members: int, p: float = 0.95) -> tuple[float, float]:
    """Two-sided p interval of the ensemble average of ``members`` chi-square(dof) values."""
    lo, hi = chi2.ppf([(1 - p) / 2, (1 + p) / 2], dof * members)
    return float(lo / members), float(hi / members)


@dataclasses.dataclass(frozen=True)
class EnsembleNees:
    """The ensemble NEES test's numbers: eps (N,) the ensemble-averaged NEES per tick,
    (lo, hi) its 95 % interval, ``inside`` the share of ticks within it, ``mean`` the average
    over the ticks and members (dof for a consistent filter), the position error's RMS per
    axis over the ticks and members (m) and the members' count."""

    eps: np.ndarray
    lo: float
    hi: float
    inside: float
    mean: float
    rms: np.ndarray
    members: int
    dof: int


def ensemble(nav_spec, x0, step_size: float, truth: Motion, members: int) -> list[dict]:
    """``replay`` of members 0 .. members-1 (member 0 with its estimate rows)."""
    return [replay(nav_spec, x0, step_size, truth, i, rows=i == 0) for i in range(members)]


def ensemble_nees(runs: list[dict], block=ek.SL_DP, p: float = 0.95) -> EnsembleNees:
    """Bar-Shalom's ensemble NEES test of the error's ``block`` (default the position; 3 dof)
    over the replays ``runs`` (``ensemble``)."""
    N = np.array([nees(r["error"], r["P"], block) for r in runs])  # (members, N)
    dof = block.stop - block.start
    lo, hi = interval(dof, len(runs), p)
    eps = N.mean(axis=0)
    e = np.array([r["error"][:, ek.SL_DP] for r in runs])
    return EnsembleNees(eps=eps, lo=lo, hi=hi, inside=float(((eps >= lo) & (eps <= hi)).mean()),
                        mean=float(eps.mean()), rms=np.sqrt((e ** 2).mean(axis=(0, 1))), members=len(runs), dof=dof)
