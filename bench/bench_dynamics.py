#!/usr/bin/env python
"""Forward-dynamics benchmark: uvmms_physics (numba) against Pinocchio's ABA.

    python bench/bench_dynamics.py            # full run (about 1-1.5 min)
    python bench/bench_dynamics.py --quick    # fewer/shorter repeats (about 10 s)

(plus the one-off numba compile, ~20-40 s, when the kernels' on-disk cache is cold)

Part 1 times the paper's system (vehicle + 4 x 3-link arms) four ways, interleaved in the
same run:
  (a) the public API   uvmms_physics.forward_dynamics(model, data, p, Q, nu, q, qd, tau, w_thr)
  (b) the raw kernel   kernels.aba_t(model.kernel, data.kernel, ...) called from Python
  (c) the kernel inside compiled code: kernels.rk4_steps_t(..., n_steps=N) time / (4 N)
  (d) pinocchio.aba on an equivalent Pinocchio model (free flyer + the same tree/inertias)
and, in the same round-robin, (b) and (c) of the kernels as they were at git commit
--baseline (positional arrays; checked out into a temporary module), and (a)-(c) of the
same system with Fossen hydrodynamics (anisotropic 6x6 M_A, D_l, d_q on every body, a
current with an acceleration).
Part 2 times (b), (c) and (d) on synthetic systems with K arms of L links each and fits
cost = alpha + beta * n_links by least squares. See bench/README.md for the columns.

Every figure is the best (minimum) over many short repeats (a few ms each) of a timed loop
(time.perf_counter, gc disabled), after a warm-up call. The methods (and in part 2 all the
systems) are timed round-robin, so a burst of noise from other processes spoils one round
of every series alike and the minimum discards it.
"""
from __future__ import annotations

import argparse
import copy
import gc
import importlib
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import pinocchio as pin  # noqa: E402

import uvmms_physics as up  # noqa: E402
from uvmms_physics import kernels  # noqa: E402
from uvmms_physics._jit import HAVE_NUMBA  # noqa: E402
from uvmms_physics.model import REVOLUTE  # noqa: E402
from tests.random_systems import with_fossen  # noqa: E402

PAPER_YAML = ROOT / "systems" / "paper_uvmms.yaml"
ARM_COUNTS = (1, 2, 4, 8, 16)
LINK_COUNTS = (3, 6, 12)
DT = 1e-3  # RK4 step used for (c); the cost of an evaluation does not depend on the state
BASELINE = "8772df1"  # main before the structured kernel interface (positional kernel arguments)


def legacy_kernels(ref: str):
    """The kernels module as it was at git ``ref``, importable as a temporary package (its
    own numba cache), or None if git cannot show it."""
    files = {}
    for name in ("kernels.py", "_jit.py"):
        r = subprocess.run(["git", "-C", str(ROOT), "show", f"{ref}:uvmms_physics/{name}"], capture_output=True,
                           text=True)
        if r.returncode != 0:
            return None
        files[name] = r.stdout
    pkg = Path(tempfile.mkdtemp(prefix="uvmms_legacy_")) / "uvmms_legacy_kernels"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    for name, text in files.items():
        (pkg / name).write_text(text)
    sys.path.insert(0, str(pkg.parent))
    return importlib.import_module("uvmms_legacy_kernels.kernels")


def legacy_args(m, d):
    """(model arrays, workspace arrays) in the order the legacy kernels took them."""
    return ((m.arm_lo, m.arm_hi, m.jtype, m.Etree, m.rtree, m.I, m.mass, m.m_f, m.r_g, m.r_b, m.d_lin, m.D_ang,
             m.r_ee, m.XA, m.oTA),
            (d.Xup, d.Rw, d.pw, d.v, d.c, d.fext, d.IA, d.pA, d.U, d.Dinv, d.u, d.a, d.f, d.Ma, d.b, d.wA, d.vA,
             d.aA, d.qdd, d.a0, d.w0))


# ----------------------------------------------------------------------------- timing


class Timer:
    """One timed method: a zero-argument callable doing ``evals_per_call`` evaluations."""

    def __init__(self, name, fn, evals_per_call=1, reset=None):
        self.name, self.fn, self.evals, self.reset = name, fn, evals_per_call, reset
        self.n = 1
        self.samples: list[float] = []

    def calibrate(self, target):
        """Pick the loop count so that one repeat lasts about ``target`` seconds."""
        self.fn()  # warm-up (numba compiles / loads its cache on the first call)
        n = 1
        while True:
            dt = self._run(n)
            if dt >= 0.2 * target or n >= 1 << 24:
                break
            n *= 10 if dt < 0.02 * target else 2
        self.n = max(1, int(round(n * target / max(dt, 1e-9))))

    def _run(self, n):
        if self.reset is not None:
            self.reset()
        fn = self.fn
        gc_was = gc.isenabled()
        gc.disable()
        try:
            t0 = time.perf_counter()
            for _ in range(n):
                fn()
            dt = time.perf_counter() - t0
        finally:
            if gc_was:
                gc.enable()
        return dt

    def sample(self):
        self.samples.append(self._run(self.n) / (self.n * self.evals))

    @property
    def best(self):
        return min(self.samples)


class StepsTimer(Timer):
    """(c): one call of kernels.rk4_steps with n_steps chosen so that it lasts about the
    target time; per evaluation = call time / (4 n_steps) (4 derivative evaluations per
    RK4 step). The state is reset before every call."""

    MIN_STEPS = 2

    def __init__(self, case, legacy=None):
        self.case, self.legacy = case, legacy
        self.n_steps = self.MIN_STEPS
        name = "(c) kernels.aba inside rk4_steps" if legacy is None else "(c) legacy aba inside rk4_steps"
        super().__init__(name, self._make(self.MIN_STEPS),
                         evals_per_call=4 * self.MIN_STEPS, reset=lambda: np.copyto(case.x, case.x0))

    def _make(self, n_steps):
        c = self.case
        m = c.m
        if self.legacy is not None:
            margs, dargs = legacy_args(m, c.data)
            args = (*margs, m.fixed_base, c.x, DT, int(n_steps), c.tau, c.w_thr, c.fee, m.gravity,
                    m.fluid_velocity, m.fluid_acceleration, *dargs)
            rk4 = self.legacy.rk4_steps
        else:
            args = (m.kernel, c.data.kernel, c.x, DT, int(n_steps), c.tau, c.w_thr, c.fee,
                    *up.dynamics._fluid(m, None, None))  # (nb,3): the flow per body
            rk4 = kernels.rk4_steps_t
        return lambda: rk4(*args)

    def calibrate(self, target):
        self.fn()  # warm-up
        per_eval = min(self._run(1) for _ in range(3)) / self.evals
        self.n_steps = max(self.MIN_STEPS, int(target / (4 * per_eval)))
        self.fn, self.evals, self.n = self._make(self.n_steps), 4 * self.n_steps, 1


def measure(timers, repeats, target):
    for t in timers:
        t.calibrate(target)
    for _ in range(repeats):  # round-robin: every method sees the same machine state
        for t in timers:
            t.sample()
    return [t.best for t in timers]


# ----------------------------------------------------------------------------- systems


def synthetic_system_dict(base: dict, n_arms: int, n_links: int) -> dict:
    """The paper's vehicle with ``n_arms`` arms of ``n_links`` revolute links each.

    DH alpha alternates 0, pi/2, a = 0.1 m; every link is the paper's link 2 (Table 2/3);
    the attachment points are spread on a circle under the vehicle."""
    d = copy.deepcopy(base)
    d.pop("definitions", None)
    link = copy.deepcopy(base["manipulators"][0]["joints"][1]["link"])
    arms = []
    for k in range(n_arms):
        ang = 2.0 * math.pi * k / n_arms
        joints = [{"type": "revolute", "dh": {"alpha": 0.0 if j % 2 == 0 else math.pi / 2, "a": 0.1,
                                              "theta": 0.0, "d": 0.0},
                   "effort_limit": 1.1376, "link": copy.deepcopy(link)} for j in range(n_links)]
        arms.append({"name": f"arm{k + 1}",
                     "attachment": {"position": [0.2 * math.cos(ang), 0.2 * math.sin(ang), 0.15],
                                    "rpy": [0.0, 0.0, ang]},
                     "joints": joints, "end_effector": [0.1, 0.0, 0.0]})
    d["manipulators"] = arms
    d["name"] = f"synthetic_K{n_arms}_L{n_links}"
    return d


def pinocchio_model(m: up.Model) -> pin.Model:
    """Free flyer + the same kinematic tree, joint types and (wet) inertias as ``m``.

    Joint placements are the fixed parts of our joint transforms (Etree, rtree), composed
    with the attachment pose oTA for a first link; inertias are recovered from our 6x6
    spatial inertias (mass, CoG, rotational inertia about the CoG, body axes)."""
    pm = pin.Model()
    pm.name = m.spec.name

    def inertia(i):
        M = m.I[i]
        mass = M[3, 3]
        C = M[:3, 3:] / mass  # skew(c)
        c = np.array([C[2, 1], C[0, 2], C[1, 0]])
        return pin.Inertia(mass, c, M[:3, :3] - mass * C @ C.T)

    jid = [0] * m.nb
    jid[0] = pm.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "vehicle")
    pm.appendBodyToJoint(jid[0], inertia(0), pin.SE3.Identity())
    for k in range(m.n_arms):
        for i in range(int(m.arm_lo[k]), int(m.arm_hi[k])):
            T = np.eye(4)
            T[:3, :3] = m.Etree[i].T
            T[:3, 3] = m.rtree[i]
            if i == m.arm_lo[k]:
                T = m.oTA[k] @ T
            joint = pin.JointModelRZ() if m.jtype[i] == REVOLUTE else pin.JointModelPZ()
            jid[i] = pm.addJoint(jid[i - 1] if i > m.arm_lo[k] else jid[0], joint,
                                 pin.SE3(T[:3, :3].copy(), T[:3, 3].copy()), f"j{i}")
            pm.appendBodyToJoint(jid[i], inertia(i), pin.SE3.Identity())
    pm.gravity = pin.Motion(np.array([0.0, 0.0, m.gravity]), np.zeros(3))  # NED: gravity along +z
    assert pm.nv == 6 + m.nq and pm.nq == 7 + m.nq
    return pm


def fossen_model(spec) -> up.Model:
    """``spec`` with random anisotropic Fossen hydrodynamics on every body (seed 0) and a
    current of 0.37 m/s accelerating at 0.06 m/s^2."""
    import dataclasses

    env = dataclasses.replace(spec.environment, fluid_velocity=np.array([0.3, -0.2, 0.1]),
                              fluid_acceleration=np.array([0.05, 0.02, -0.01]))
    return up.build_model(dataclasses.replace(with_fossen(spec, np.random.default_rng(0)), environment=env))


class Case:
    """A model, a random state and everything the four methods need."""

    def __init__(self, model: up.Model, seed=0, pinocchio=True):
        self.m = m = model
        rng = np.random.default_rng(seed)
        nq = m.nq
        self.p = rng.uniform(-1, 1, 3)
        Q = rng.normal(size=4)
        self.Q = Q / np.linalg.norm(Q)
        self.nu = rng.uniform(-0.2, 0.2, 6)
        self.q = rng.uniform(-1, 1, nq)
        self.qd = rng.uniform(-0.5, 0.5, nq)
        self.tau = rng.uniform(-0.2, 0.2, nq)
        self.w_thr = rng.uniform(-5, 5, 6)
        self.fee = np.zeros((m.n_arms, 6))
        self.data = up.create_data(m)
        self.aba_args = (m.kernel, self.data.kernel, self.p, self.Q, self.nu, self.q, self.qd, self.tau,
                         self.w_thr, self.fee, *up.dynamics._fluid(m, None, None))
        self.x0 = np.concatenate([self.p, self.Q, self.nu, self.q, self.qd])
        self.x = self.x0.copy()
        if not pinocchio:  # (Fossen's added mass is not a rigid-body inertia)
            return
        # Pinocchio: q = [p, (x, y, z, w), q_arms], v = [v0; omega0; qd] local, tau likewise
        self.pm = pinocchio_model(m)
        self.pd = self.pm.createData()
        self.pq = np.concatenate([self.p, self.Q[1:], self.Q[:1], self.q])
        self.pv = np.concatenate([self.nu[3:], self.nu[:3], self.qd])
        self.ptau = np.concatenate([self.w_thr[3:], self.w_thr[:3], self.tau])

    # (a)
    def t_api(self):
        m, d, fd = self.m, self.data, up.forward_dynamics
        p, Q, nu, q, qd, tau, w = self.p, self.Q, self.nu, self.q, self.qd, self.tau, self.w_thr
        return Timer("(a) uvmms_physics.forward_dynamics", lambda: fd(m, d, p, Q, nu, q, qd, tau, w))

    # (b)
    def t_kernel(self, legacy=None):
        if legacy is None:
            aba, args = kernels.aba_t, self.aba_args
            return Timer("(b) kernels.aba called from Python", lambda: aba(*args))
        m = self.m
        margs, dargs = legacy_args(m, self.data)
        aba = legacy.aba
        args = (*margs, m.fixed_base, self.p, self.Q, self.nu, self.q, self.qd, self.tau, self.w_thr, self.fee,
                m.gravity, m.fluid_velocity, m.fluid_acceleration, *dargs)
        return Timer("(b) legacy kernels.aba (positional) from Python", lambda: aba(*args))

    # (c)
    def t_compiled(self, legacy=None):
        return StepsTimer(self, legacy)

    # (d)
    def t_pin(self, convention=None, fext=False):
        pm, pd, q, v, t = self.pm, self.pd, self.pq, self.pv, self.ptau
        aba = pin.aba
        if fext:
            fx = pin.StdVec_Force()
            for _ in range(pm.njoints):
                fx.append(pin.Force(np.full(6, 0.1)))
            return Timer("(d'') pinocchio.aba with fext (per-body forces)", lambda: aba(pm, pd, q, v, t, fx))
        if convention is None:
            return Timer("(d) pinocchio.aba (default, LOCAL)", lambda: aba(pm, pd, q, v, t))
        return Timer("(d') pinocchio.aba convention=WORLD", lambda: aba(pm, pd, q, v, t, convention))

    def mass_matrix_check(self):
        """Same tree and inertias? The joint-space mass matrices (no forces enter them;
        both use the wet inertias) must agree to rounding. Returns max relative deviation."""
        M = up.mass_matrix(self.m, self.data, self.Q, self.q)
        perm = np.r_[3:6, 0:3, 6:6 + self.m.nq]  # ours [omega, v, qd] -> Pinocchio [v, omega, qd]
        Mo = M[np.ix_(perm, perm)]
        Mp = pin.crba(self.pm, self.pd, self.pq)
        Mp = np.triu(Mp) + np.triu(Mp, 1).T
        return float(np.abs(Mo - Mp).max() / np.abs(Mp).max())


# ----------------------------------------------------------------------------- output


def us(t):
    return f"{t * 1e6:9.3f}"


def fit_line(x, y):
    A = np.column_stack([np.ones_like(x), x])
    (alpha, beta), *_ = np.linalg.lstsq(A, y, rcond=None)
    pred = alpha + beta * x
    rel = np.abs(pred - y) / y
    ss_res = float(((y - pred) ** 2).sum())
    ss_tot = float(((y - y.mean()) ** 2).sum())
    return alpha, beta, float(rel.max()), int(rel.argmax()), 1.0 - ss_res / ss_tot


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer, shorter repeats (under ~30 s)")
    ap.add_argument("--baseline", default=BASELINE,
                    help=f"git commit whose positional-argument kernels are timed alongside (default {BASELINE})")
    ap.add_argument("--part1", action="store_true", help="part 1 only (the paper system)")
    args = ap.parse_args(argv)
    if args.quick:
        rep1, tgt1, rep2, tgt2 = 100, 0.003, 40, 0.002
    else:
        rep1, tgt1, rep2, tgt2 = 300, 0.005, 200, 0.005
    t_start = time.perf_counter()

    print("uvmms_physics forward-dynamics benchmark" + (" (--quick)" if args.quick else ""))
    print(f"python {sys.version.split()[0]}, numpy {np.__version__}, pinocchio {pin.__version__}, "
          f"numba {'on' if HAVE_NUMBA else 'OFF (plain Python kernels!)'}")
    print(f"repeats: part 1 best of {rep1} x ~{tgt1 * 1e3:.0f} ms, part 2 best of {rep2} x ~{tgt2 * 1e3:.0f} ms "
          "per method; times are per forward-dynamics evaluation")

    # ------------------------------------------------------------------ part 1
    base = yaml.safe_load(PAPER_YAML.read_text())
    case = Case(up.build_model(up.parse_system(base, str(PAPER_YAML))))
    m = case.m
    t0 = time.perf_counter()
    up.forward_dynamics(m, case.data, case.p, case.Q, case.nu, case.q, case.qd, case.tau, case.w_thr)
    case.t_compiled().fn()
    np.copyto(case.x, case.x0)
    t_warm = time.perf_counter() - t0
    print(f"\nwarm-up (numba compile or cache load of aba + rk4_steps): {t_warm:.2f} s")
    dev = case.mass_matrix_check()
    print(f"tree check: max |M_ours - M_pinocchio| / max|M| = {dev:.1e} (same tree, joints, inertias)")

    floor = Case(up.build_model(up.parse_system({**synthetic_system_dict(base, 1, 1), "manipulators": []})))
    fossen = Case(fossen_model(m.spec), pinocchio=False)
    legacy = legacy_kernels(args.baseline)
    timers = [case.t_api(), case.t_kernel(), case.t_compiled(), case.t_pin(), case.t_pin(pin.Convention.WORLD),
              case.t_pin(fext=True), floor.t_pin(), floor.t_kernel(),
              fossen.t_api(), fossen.t_kernel(), fossen.t_compiled()]
    timers[6].name = "pinocchio.aba, vehicle-only model: call floor"
    timers[7].name = "kernels.aba from Python, vehicle-only model"
    for t in timers[8:]:
        t.name = t.name.replace("(a) uvmms_physics.", "(a) ").replace(")", ") Fossen:", 1)
    if legacy is not None:
        timers += [case.t_kernel(legacy), case.t_compiled(legacy)]
    res = measure(timers, rep1, tgt1)
    ref = res[3]
    print(f"\nPart 1: paper system '{m.spec.name}': vehicle + {m.n_arms} arms x 3 links "
          f"({m.nq} joints, {6 + m.nq} DOF)")
    print("  ratio = our time / Pinocchio time (d); < 1 means ours is faster")
    print(f"  {'method':<52}{'us/eval':>10}{'evals/s':>13}{'ratio':>8}")
    for i, (t, r) in enumerate(zip(timers, res)):
        ratio = f"{r / ref:8.2f}" if i < 3 else ("    1.00" if i == 3 else "")
        print(f"  {t.name:<52}{us(r):>10}{1.0 / r:13,.0f}{ratio}")
        if i == 5:
            print("  " + "-" * 83)
    print(f"  => Python call overhead: API (a)-(c) = {(res[0] - res[2]) * 1e6:.2f} us, "
          f"raw kernel (b)-(c) = {(res[1] - res[2]) * 1e6:.2f} us per call")
    pin_core = res[3] - res[6]
    print(f"  => (d) minus Pinocchio's call floor ~ {pin_core * 1e6:.2f} us of compiled ABA; "
          f"(c) / that = {res[2] / pin_core:.2f} (estimate of compiled vs compiled)")

    print(f"\n  the same system, Fossen hydrodynamics on all {m.nb} bodies (6x6 M_A, D_l, d_q at an offset"
          " frame R) and a current v_f + a_f t")
    print(f"  {'method':<52}{'us/eval':>10}{'evals/s':>13}{'/ paper':>8}")
    for i in range(8, 11):
        print(f"  {timers[i].name:<52}{us(res[i]):>10}{1.0 / res[i]:13,.0f}{res[i] / res[i - 8]:8.2f}")
    if legacy is not None:
        print(f"\n  the kernels at {args.baseline} (positional arguments), same run")
        print(f"  {'method':<52}{'us/eval':>10}{'evals/s':>13}{'now/then':>9}")
        for i, j in ((11, 1), (12, 2)):
            print(f"  {timers[i].name:<52}{us(res[i]):>10}{1.0 / res[i]:13,.0f}{res[j] / res[i]:9.2f}")
    else:
        print(f"\n  (git show {args.baseline} failed: no comparison with the positional-argument kernels)")
    if args.part1:
        print(f"\ntotal wall time {time.perf_counter() - t_start:.1f} s")
        return

    # ------------------------------------------------------------------ part 2
    print(f"\nPart 2: scaling, K arms x L revolute links (DH alpha 0/pi/2 alternating, a = 0.1 m)")
    print("  (c) compiled per evaluation, (b) kernel called from Python, (d) pinocchio.aba (LOCAL)")
    hdr = (f"  {'K':>3}{'L':>4}{'links':>7}{'DOF':>5}{'(c) us':>10}{'(c)/link ns':>13}{'(b) us':>10}"
           f"{'(d) pin us':>12}{'pin/link ns':>13}{'(c)/(d)':>9}{'(b)/(d)':>9}")
    print(hdr)
    cases = []
    for K in ARM_COUNTS:
        for L in LINK_COUNTS:
            spec = up.parse_system(synthetic_system_dict(base, K, L), f"K{K}_L{L}")
            cases.append((K, L, Case(up.build_model(spec), seed=K * 100 + L)))
    # one round-robin over all systems and methods: a burst of machine noise spoils one
    # round of every series, which the minimum over rounds then discards
    timers = [t for _, _, c in cases for t in (c.t_compiled(), c.t_kernel(), c.t_pin())]
    res = measure(timers, rep2, tgt2)
    rows = []
    for i, (K, L, c) in enumerate(cases):
        n = c.m.nq
        tc, tb, td = res[3 * i:3 * i + 3]
        rows.append((K, L, n, tc, tb, td))
        print(f"  {K:>3}{L:>4}{n:>7}{6 + n:>5}{us(tc):>10}{tc / n * 1e9:13.1f}{us(tb):>10}{us(td):>12}"
              f"{td / n * 1e9:13.1f}{tc / td:9.2f}{tb / td:9.2f}")
    arr = np.array(rows, dtype=float)
    x = arr[:, 2]
    print(f"\n  least-squares fit  cost = alpha + beta * n_links  over the {len(rows)} systems "
          f"(n_links {int(x.min())}..{int(x.max())})")
    print(f"  {'series':<34}{'alpha us':>10}{'beta ns/link':>14}{'R^2':>10}{'max rel resid':>15}  at")
    series = (("(c) ours, compiled", 3), ("(b) ours, kernel from Python", 4), ("(d) pinocchio.aba", 5))
    for name, col in series:
        a_, b_, rmax, imax, r2 = fit_line(x, arr[:, col])
        K, L = int(arr[imax, 0]), int(arr[imax, 1])
        print(f"  {name:<34}{a_ * 1e6:10.3f}{b_ * 1e9:14.1f}{r2:10.5f}{rmax * 100:14.1f}%  K={K},L={L}")
    print("\n  diagnostic fit  cost = alpha + beta * n_links + gamma * n_arms  (per-arm overhead separated)")
    print(f"  {'series':<34}{'alpha us':>10}{'beta ns/link':>14}{'gamma ns/arm':>14}{'max rel resid':>15}")
    for name, col in series:
        A = np.column_stack([np.ones_like(x), x, arr[:, 0]])
        coef, *_ = np.linalg.lstsq(A, arr[:, col], rcond=None)
        rel = np.abs(A @ coef - arr[:, col]) / arr[:, col]
        print(f"  {name:<34}{coef[0] * 1e6:10.3f}{coef[1] * 1e9:14.1f}{coef[2] * 1e9:14.1f}{rel.max() * 100:14.1f}%")
    print(f"\ntotal wall time {time.perf_counter() - t_start:.1f} s")


if __name__ == "__main__":
    main()
