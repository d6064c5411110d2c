"""Hand-made mutations of the compiled physics kernels, as a test of the tests.

mutmut cannot mutate the numba kernels usefully: every mutant would be recompiled (about
30 s each here) and most of mutmut's operators produce code numba rejects. So this list
keeps the plausible physics bugs by hand: each is put into a copy of the project, the
kernel-guarding tests run on it with a cold numba cache, and each must fail them.

    python scripts/kernel_mutations.py            # all; exit 1 if one survives
    python scripts/kernel_mutations.py buoyancy   # the named ones only

Run by `make mutation`; the result goes into docs/testing.md by hand (the list is short).
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
K = "uvmms_physics/kernels.py"
# The tests that guard the kernels: the independent rigid-body library (Pinocchio) on the
# paper system and random systems, the paper's equations transcribed, analytic cases.
GUARDS = ["tests/test_oracle_pinocchio.py", "tests/test_paper_equations.py", "tests/test_analytic.py"]
# The joint hardware (stops, friction, armature: kernels.joint_passive_forces) has its own:
# the force laws point by point and in analytic motions, then the energy and unit tests.
HW_GUARDS = ["tests/test_joint_hardware_laws.py", "tests/test_joints.py"]

MUTATIONS = {  # name -> (file, original text (exactly once), mutated text, what it models[, guards])
    "buoyancy_sign": (K, "Fb0, Fb1, Fb2 = -m_f * g * zb0, -m_f * g * zb1, -m_f * g * zb2",
                      "Fb0, Fb1, Fb2 = m_f * g * zb0, m_f * g * zb1, m_f * g * zb2",
                      "buoyancy pointing down (sign of eq. 34b)"),
    "damping_sign": (K, "- (d_lin[0, 0] * vr0 + d_lin[0, 1] * vr1 + d_lin[0, 2] * vr2)",
                     "+ (d_lin[0, 0] * vr0 + d_lin[0, 1] * vr1 + d_lin[0, 2] * vr2)",
                     "linear damping adds energy along body x (sign of eq. 36b)"),
    "weight_uses_displaced_mass": (K, "Fg0 = mass * g * zb0", "Fg0 = m_f * g * zb0",
                                   "weight from the displaced fluid's mass on one axis"),
    "cog_cob_swapped": (K, "fluid_wrench(Rw[i], v[i], mass[i], m_f[i], r_g[i], r_b[i],",
                        "fluid_wrench(Rw[i], v[i], mass[i], m_f[i], r_b[i], r_g[i],",
                        "centres of gravity and buoyancy swapped for the links"),
    "bias_term_lost": (K, "out[0] = a0 + b0 - fext[0]", "out[0] = a0 - fext[0]",
                       "the v x* (I v) velocity-product term loses its linear-momentum part"),
    "attitude_transposed": (K, "zb0, zb1, zb2 = R[2, 0], R[2, 1], R[2, 2]",
                            "zb0, zb1, zb2 = R[0, 2], R[1, 2], R[2, 2]",
                            "world down in body axes taken from R instead of R^T"),
    # issue 31: the joint hardware (each passed the whole suite before test_joint_hardware_laws.py)
    "upper_stop_pulls": (K, "t += min(0.0, -k * delta - c * w)", "t += -k * delta - c * w",
                         "the upper stop's damper pulls while the joint leaves it (clamp removed)", HW_GUARDS),
    "lower_stop_pulls": (K, "t += max(0.0, k * delta - c * w)", "t += k * delta - c * w",
                         "the lower stop's damper pulls while the joint leaves it (clamp removed)", HW_GUARDS),
    "coulomb_width_inverted": (K, "np.tanh(w / hw[j, JH_VS])", "np.tanh(w * hw[j, JH_VS])",
                               "Coulomb friction smoothed with tanh(qd v_s) instead of tanh(qd / v_s)", HW_GUARDS),
    "coulomb_sign": (K, "t -= hw[j, JH_TC] * np.tanh", "t += hw[j, JH_TC] * np.tanh",
                     "Coulomb friction driving the motion instead of opposing it", HW_GUARDS),
    "stop_damping_sign": (K, "t += min(0.0, -k * delta - c * w)", "t += min(0.0, -k * delta + c * w)",
                          "the upper stop's damper with the wrong sign (it pushes harder leaving)", HW_GUARDS),
    "lower_stop_uses_upper_limit": (K, "delta = hw[j, JH_LO] - q[j]", "delta = hw[j, JH_UP] - q[j]",
                                    "the lower stop measured from the upper limit", HW_GUARDS),
}


def _copy_project(dst: Path) -> None:
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    for f in files:
        src = ROOT / f
        if src.is_file():
            (dst / f).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst / f)


def run_one(name: str, python: str = sys.executable) -> tuple[bool, float, str]:
    """(killed, seconds, last line of pytest) for one mutation."""
    path, old, new, _, *guards = MUTATIONS[name]
    guards = guards[0] if guards else GUARDS
    with tempfile.TemporaryDirectory(prefix=f"kmut-{name}-") as tmp:
        tmp = Path(tmp)
        _copy_project(tmp)
        src = (tmp / path).read_text()
        if src.count(old) != 1:
            raise SystemExit(f"{name}: the original text occurs {src.count(old)} times in {path} (expected once): "
                             "update scripts/kernel_mutations.py to the current kernel")
        (tmp / path).write_text(src.replace(old, new))
        env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp / ".numba"), "UVMMS_CACHE_DIR": str(tmp / ".cache"),
               "PYTHONPATH": str(tmp)}
        t = time.perf_counter()
        r = subprocess.run([python, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", *guards],
                           cwd=tmp, env=env, capture_output=True, text=True)
        lines = [ln for ln in r.stdout.splitlines() if ln.strip()]
        return r.returncode != 0, time.perf_counter() - t, lines[-1] if lines else r.stderr[-200:]


def main(argv=None) -> int:
    names = (argv if argv is not None else sys.argv[1:]) or list(MUTATIONS)
    unknown = [n for n in names if n not in MUTATIONS]
    if unknown:
        print(f"unknown mutation(s) {unknown}; known: {', '.join(MUTATIONS)}", file=sys.stderr)
        return 2
    survived = []
    for n in names:
        killed, dt, last = run_one(n)
        print(f"{n:<28} {'killed' if killed else 'SURVIVED':<9} {dt:6.1f} s  {MUTATIONS[n][3]}  [{last}]", flush=True)
        if not killed:
            survived.append(n)
    return 1 if survived else 0


if __name__ == "__main__":
    sys.exit(main())
