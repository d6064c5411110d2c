"""Discrete-time stability of a scenario's sampled PD / PID loops (``uvmms validate``).

Every controller of a run is a sampled-data controller: it reads the state at t_k and holds
its output over [t_k, t_k + h) (h the scenario's step_size; joint_pid.py, vehicle_pd.py).
One loop is a joint (or a vehicle DOF) linearised about a configuration,

    J q_ddot = u - K q - c q_dot,

where J is its effective inertia, K its static stiffness (gravity and buoyancy, hydrostatic
restoring, a stop it rests on), and c its damping (hydrodynamic, viscous joint friction).
It is under PID with gains K_P, K_I, K_D, and u_k = K_P e_k + K_I I_k + K_D e_dot_k is held
over the sample. The integrator is forward Euler, I_{k+1} = I_k + h e_k, as joint_pid.py
does it, with e = q_ref - q. The plant is discretised exactly (zero-order hold, the matrix
exponential of [[A, B], [0, 0]] h), so the closed loop over one sample is exactly a 3x3
matrix on [q, q_dot, I], or 2x2 for a PD. The loop is stable if and only if every eigenvalue
lies inside the unit circle. The continuous-time rule K_D (K_P + K) > J K_I (with c = 0) and
the sampling rule (about K_D h / J < 2 for a PD) are special cases.

**The plant numbers** come from the whole-system wet model (added mass included), at the
initial state and, where the arm's mode has joint references, at the references over the
run (16 samples). The worst case over these is kept:
- J = 1 / (M^-1)_jj, the inertia the coordinate's force meets with everything else free
  (the vehicle too, unless it is fixed). The smallest J is the hardest case for K_D.
- K = d tau / d q_j, from the inverse dynamics at rest (central differences).
- c = d tau / d q_dot_j, the same at a small velocity. Quadratic damping is zero at rest
  and counts for nothing; Coulomb friction and the coupling to the other coordinates are
  left out.

**Findings.** An error when a loop is unstable. A warning when a loop is stable but within
a factor ``WARN_GAIN_MARGIN`` of gain of instability: all three gains scaled by that factor
would make it unstable. Each finding gives K_D h / J, the range of K_D for which the loop is
stable (the other gains as given), and the gain margin.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

WARN_GAIN_MARGIN = 2.0  # warn below this factor of gain margin (6 dB)
N_SAMPLES = 16  # reference samples over the run for the plant numbers
DOF_NAMES = ("x", "y", "z", "roll", "pitch", "yaw")


@dataclass(frozen=True)
class Finding:
    severity: str  # "error" | "warning"
    field: str  # scenario field, e.g. arms.alpha.gains.kd[3]
    message: str


@functools.lru_cache(maxsize=4096)
def _zoh(J, K, c, h):
    """(Phi (2,2), Gamma (2,)) of J q'' = u - K q - c q' over h, input held (exact); cached:
    the gains change in the searches below, the plant does not."""
    from scipy.linalg import expm
    Mc = np.zeros((3, 3))
    Mc[0, 1] = 1.0
    Mc[1, 0], Mc[1, 1], Mc[1, 2] = -K / J, -c / J, 1.0 / J
    E = expm(Mc * h)
    return E[:2, :2], E[:2, 2]


def loop_matrix(kp: float, ki: float, kd: float, J: float, h: float, K: float = 0.0, c: float = 0.0) -> np.ndarray:
    """The closed loop's matrix over one sample (module docstring): 3x3 on [q, q_dot, I]
    (regulation, e = -q), or 2x2 on [q, q_dot] for a PD (K_I = 0: no integrator in the loop)."""
    Phi, G = _zoh(float(J), float(K), float(c), float(h))
    top = Phi - np.outer(G, (kp, kd))  # u = -K_P q - K_D q_dot + K_I I
    if ki == 0.0:
        return top
    A = np.zeros((3, 3))
    A[:2, :2] = top
    A[:2, 2] = G * ki
    A[2, 0] = -h  # I += h e = -h q
    A[2, 2] = 1.0
    return A


def spectral_radius(kp, ki, kd, J, h, K=0.0, c=0.0) -> float:
    return float(np.max(np.abs(np.linalg.eigvals(loop_matrix(kp, ki, kd, J, h, K, c)))))


def stable(kp, ki, kd, J, h, K=0.0, c=0.0) -> bool:
    return spectral_radius(kp, ki, kd, J, h, K, c) < 1.0


def _bisect(f, lo, hi, n=50):
    """The boundary where f (True below it, False above) changes, between lo and hi."""
    for _ in range(n):
        mid = math.sqrt(lo * hi) if lo > 0 else 0.5 * (lo + hi)
        if f(mid):
            lo = mid
        else:
            hi = mid
    return lo


def kd_bound(kp, ki, J, h, K=0.0, c=0.0) -> tuple[float, float] | None:
    """(lowest, highest) K_D of a stable loop for these K_P, K_I (None: none is stable)."""
    grid = np.concatenate([[0.0], np.geomspace(1e-9 * J / h, 1e3 * J / h, 121)])
    ok = [stable(kp, ki, kd, J, h, K, c) for kd in grid]
    if not any(ok):
        return None
    i = ok.index(True)
    j = len(ok) - 1 - ok[::-1].index(True)
    lo = 0.0 if i == 0 else _bisect(lambda x: not stable(kp, ki, x, J, h, K, c), grid[i - 1], grid[i])
    hi = math.inf if j == len(ok) - 1 else _bisect(lambda x: stable(kp, ki, x, J, h, K, c), grid[j], grid[j + 1])
    return lo, hi


def gain_margin(kp, ki, kd, J, h, K=0.0, c=0.0) -> float:
    """The single loop's gain margin: the factor of all three gains at which it turns
    unstable (> 1 stable, < 1 unstable; see ``_margin``)."""
    return _margin(lambda s: stable(s * kp, s * ki, s * kd, J, h, K, c))


def _quat_level(rpy):
    from uvmms_physics import spatial
    return spatial.quat_from_rpy(*rpy)


@dataclass
class _Loops:
    """The controlled coordinates of a scenario: index into the linearised coordinates,
    gains, and how a finding names it."""

    index: list
    kp: np.ndarray
    ki: np.ndarray
    kd: np.ndarray
    field: list
    what: list
    unit: list


def _closed_loop(Phi, Gam, h, loops, kp, ki, kd):
    """The sampled closed loop's matrix on [x, xdot, I of the loops with K_I != 0]."""
    n2 = Phi.shape[0]
    n = n2 // 2
    F = np.zeros((len(loops.index), n2))  # u_loops = -K_P x - K_D xdot (+ K_I I)
    for r, i in enumerate(loops.index):
        F[r, i], F[r, n + i] = -kp[r], -kd[r]
    Bl = Gam[:, loops.index]  # only the controlled coordinates get a force
    top = Phi + Bl @ F
    integ = [r for r in range(len(loops.index)) if ki[r] != 0.0]
    if not integ:
        return top
    m = len(integ)
    A = np.zeros((n2 + m, n2 + m))
    A[:n2, :n2] = top
    for c, r in enumerate(integ):
        A[:n2, n2 + c] = Bl[:, r] * ki[r]
        A[n2 + c, loops.index[r]] = -h  # I += h e = -h x
        A[n2 + c, n2 + c] = 1.0
    return A


UNSTABLE_RHO = 1.0 + 1e-6  # per-sample growth counted as unstable (marginal modes of free
# coordinates, e.g. an uncontrolled vehicle position or a passive joint, sit at 1 to rounding)


def _rho(A) -> float:
    return float(np.max(np.abs(np.linalg.eigvals(A))))


def check_scenario(sc) -> list[Finding]:
    """Stability findings of a scenario's joint and vehicle-DOF controllers: the whole
    system linearised and sampled (module docstring), each loop's margin in it."""
    from scipy.linalg import expm

    from uvmms_physics.linearise import linearised
    model = sc.model
    h = float(sc.step_size)
    ist = sc.initial_state
    Q0 = _quat_level(ist.rpy)
    q0 = np.asarray(ist.q, dtype=float)
    off = 0 if model.fixed_base else 6
    idx, kp, ki, kd, field, what, unit = [], [], [], [], [], [], []
    for arm in sc.arms:
        if arm.kp is None or arm.mode == "passive":
            continue
        lo = int(model.arm_lo[arm.index]) - 1
        for j in range(len(arm.kp)):
            idx.append(off + lo + j)
            kp.append(float(arm.kp[j]))
            ki.append(0.0 if arm.ki is None else float(arm.ki[j]))
            kd.append(float(arm.kd[j]))
            field.append(f"arms.{arm.name}.gains.kd[{j}]")
            what.append(f"joint {j + 1} of arm {arm.name}")
            unit.append("kg m^2" if model_joint_kind(model, lo + j) == "revolute" else "kg")
    vc = sc.vehicle_controller
    if vc.enabled and not model.fixed_base:
        for d in range(6):
            if not vc.dof_mask[d] or (vc.kp[d] == 0 and vc.kd[d] == 0):
                continue
            idx.append(d + 3 if d < 3 else d - 3)  # x y z are rows 3..5 of [omega; v], roll pitch yaw 0..2
            kp.append(float(vc.kp[d]))
            ki.append(0.0)
            kd.append(float(vc.kd[d]))
            field.append(f"vehicle_controller.kd[{d}]")
            what.append(f"vehicle {DOF_NAMES[d]}")
            unit.append("kg" if d < 3 else "kg m^2")
    if not idx:
        return []
    loops = _Loops(idx, np.array(kp), np.array(ki), np.array(kd), field, what, unit)
    configs = [q0]
    for arm in sc.arms:
        if arm.joint_reference is None or arm.kp is None:
            continue
        lo, hi = int(model.arm_lo[arm.index]) - 1, int(model.arm_hi[arm.index]) - 1
        for t in np.linspace(sc.start_time, sc.stop_time, N_SAMPLES):
            q = q0.copy()
            q[lo:hi] = [r.value(float(t)) for r in arm.joint_reference]
            configs.append(q)
    worst = None
    for q in configs:
        M, K, C = linearised(model, Q0, q)
        n = M.shape[0]
        Minv = np.linalg.inv(M)
        Ac = np.zeros((3 * n, 3 * n))  # [x, xdot, u] with u held
        Ac[:n, n:2 * n] = np.eye(n)
        Ac[n:2 * n, :n] = -Minv @ K
        Ac[n:2 * n, n:2 * n] = -Minv @ C
        Ac[n:2 * n, 2 * n:] = Minv
        E = expm(Ac * h)
        Phi, Gam = E[:2 * n, :2 * n], E[:2 * n, 2 * n:]
        rho = _rho(_closed_loop(Phi, Gam, h, loops, loops.kp, loops.ki, loops.kd))
        if worst is None or rho > worst[0]:
            worst = (rho, Phi, Gam, Minv)
    rho, Phi, Gam, Minv = worst
    J_eff = 1.0 / np.diag(Minv)

    def rho_scaled(r, s_kp, s_ki, s_kd):
        g = [loops.kp.copy(), loops.ki.copy(), loops.kd.copy()]
        g[0][r] *= s_kp
        g[1][r] *= s_ki
        g[2][r] *= s_kd
        return _rho(_closed_loop(Phi, Gam, h, loops, *g))

    out: list[Finding] = []
    unstable = rho > UNSTABLE_RHO
    for r in range(len(loops.index)):
        def ok(s, r=r):
            return rho_scaled(r, s, s, s) <= UNSTABLE_RHO
        margin = _margin(ok)
        blame = (unstable and margin < 1.0) or (not unstable and margin < WARN_GAIN_MARGIN)
        if not blame:
            continue
        def kd_ok(x, r=r):
            g = [loops.kp, loops.ki, loops.kd.copy()]
            g[2][r] = x
            return _rho(_closed_loop(Phi, Gam, h, loops, *g)) <= UNSTABLE_RHO
        J = float(J_eff[loops.index[r]])
        msg = _message(loops.what[r], unstable, h, loops.kd[r], J, loops.unit[r], _kd_range(kd_ok, loops.kd[r], J, h),
                       margin, rho)
        out.append(Finding("error" if unstable else "warning", loops.field[r], msg))
    if unstable and not any(f.severity == "error" for f in out):
        out.append(Finding("error", "arms" if any("arms" in f for f in loops.field) else "vehicle_controller",
                           f"the sampled closed loop is unstable at h = {h:g} s (growth {rho:.6g} per step) and no "
                           "single loop's gains, scaled down, make it stable"))
    return out


def _margin(ok) -> float:
    """The factor of one loop's gains at which the whole system turns unstable: > 1 from a
    stable start, < 1 (the largest stable scaling below) from an unstable one."""
    if ok(1.0):
        hi = 2.0
        while ok(hi):
            hi *= 2.0
            if hi > 1e9:
                return math.inf
        return _bisect(ok, hi / 2.0, hi)
    grid = np.geomspace(1e-6, 1.0, 25)[::-1]
    for lo, hi in zip(grid[1:], grid[:-1]):
        if ok(lo):
            return _bisect(ok, lo, hi)
    return 0.0


def _kd_range(kd_ok, kd, J, h):
    """(lowest, highest) K_D of this loop for which the whole system is stable, the other
    gains as given; None when none is."""
    grid = np.concatenate([[0.0], np.geomspace(1e-7 * J / h, 1e2 * J / h, 61)])
    oks = [kd_ok(x) for x in grid]
    if not any(oks):
        return None
    i = oks.index(True)
    j = len(oks) - 1 - oks[::-1].index(True)
    lo = 0.0 if i == 0 else _bisect(lambda x: not kd_ok(x), grid[i - 1], grid[i])
    hi = math.inf if j == len(oks) - 1 else _bisect(kd_ok, grid[j], grid[j + 1])
    return lo, hi


def _message(what, unstable, h, kd, J, unit_J, rng, margin, rho):
    if rng is None:
        bound = "no K_D of this loop makes the system stable with its K_P, K_I"
    else:
        lo, hi = rng
        parts = []
        if lo > 0:
            parts.append(f"K_D > {lo:.3g} (K_D h/J > {lo * h / J:.3g})")
        if math.isfinite(hi):
            parts.append(f"K_D < {hi:.3g} (K_D h/J < {hi * h / J:.3g})")
        bound = "stable for " + " and ".join(parts) if parts else "stable for every K_D"
    state = f"unstable (growth {rho:.6g} per step)" if unstable else "stable but close to instability"
    return (f"{what}: the sampled loop is {state} at the control step h = {h:g} s: K_D h/J = {kd * h / J:.3g} "
            f"(J = {J:.3g} {unit_J}, its wet effective inertia with everything else free, at the worst case over the "
            f"run); {bound}; gain margin {margin:.3g}" + ("" if unstable else f" (warning below {WARN_GAIN_MARGIN:g})"))


def model_joint_kind(model, j: int) -> str:
    """'revolute' or 'prismatic' of joint j (0-based over all arms; joint j moves body j + 1)."""
    from uvmms_physics.model import PRISMATIC
    return "prismatic" if int(model.jtype[j + 1]) == PRISMATIC else "revolute"
