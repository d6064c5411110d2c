"""Checks of a finished (or partial) run that the run itself does not fail on, but that a
user must hear about: a task-space reference the arm cannot reach (the inverse
kinematics then returns the closest configuration and the run "completes"), controller
outputs at their limits, and a master algorithm whose controller delay is known to
destabilise the loops at the run's step."""
from __future__ import annotations

import numpy as np

from uvmms_physics.approach import Approach

# m: an IK miss above this means the reference left the arm's workspace. The IK converges
# to 1e-12 m where the target is reachable (uvmms_control/ik.py, tol); 1 mm is far above
# that and far below any reference a user would call reached.
IK_RESIDUAL_WARN = 1e-3


def task_reach_warnings(scenario, columns: list[str], data: np.ndarray) -> list[str]:
    """One warning per task-space arm whose recorded joint references (the IK's output,
    ``references.<arm>_q_d_<j>``) place the end effector more than IK_RESIDUAL_WARN from
    its task reference: |p(q_d(t)) - p_ref(t)| at the recorded times (eq. 44's target)."""
    if data is None or not len(data):
        return []
    st = TaskReach(scenario, columns)
    st.add(data)
    return st.warnings()


class TaskReach:
    """task_reach_warnings as the rows come (``add(rows)`` in time order, ``warnings()``):
    per task arm the running peak IK miss, its time and the count of misses above the
    threshold."""

    def __init__(self, scenario, columns: list[str]):
        from uvmms_control import signal_names as sn
        from uvmms_control.ik import ArmIK
        from uvmms.running_stats import Running

        self.columns = list(columns)
        self.arms = []  # (name, column indices of q_d, ik, position references, running miss, count)
        for a in scenario.arms:
            if not a.control.task_space:
                continue
            L = len(scenario.model.spec.arms[a.index].joints)
            names = [sn.column(sn.REFERENCES, sn.joint_reference(a.name, j)) for j in range(1, L + 1)]
            if not all(n in self.columns for n in names):
                continue  # references not recorded: nothing to check against
            self.arms.append([a.name, [self.columns.index(n) for n in names], ArmIK(scenario.model, a.index),
                              a.task_reference[:3], Running(), 0])  # (an orientation's miss is in the summary)

    def add(self, data) -> None:
        data = np.asarray(data, float).reshape(-1, len(self.columns))
        t = data[:, 0]
        for arm in self.arms:
            _, idx, ik, pos, run, _ = arm
            miss = np.array([np.linalg.norm(ik.position(q) - np.array([r.value(ti) for r in pos]))
                             for ti, q in zip(t, data[:, idx])])
            run.add(miss, t)
            arm[5] += int(np.count_nonzero(miss > IK_RESIDUAL_WARN))

    def warnings(self) -> list[str]:
        out = []
        for name, _, _, _, run, over in self.arms:
            if run.n and run.max > IK_RESIDUAL_WARN:
                out.append(f"arm {name!r}: the task reference is out of reach: the inverse kinematics missed it by up "
                           f"to {run.max:.3g} m (at t = {run.t_max:g} s; {over / run.n:.0%} of the "
                           "recorded times); the arm tracked the closest configuration found")
        return out


def saturation_warnings(control_peaks: dict) -> list[str]:
    """One warning per controller output that sat at its bound (thrust limits, joint
    effort limits) in some control samples, with the time share of those samples
    (``control_peaks``: orchestrator.peaks.PeakObserver.summary() or the monolithic run's
    equivalent, counted over every control sample)."""
    out = []
    for s, p in control_peaks.items():
        if p.get("at_bound") and p["samples"]:
            share = p["at_bound"] / p["samples"]
            out.append(f"{s} at its limit in {share * 100:.3g} % of the control samples ({p['at_bound']} of "
                       f"{p['samples']}): the controller asked for more than the limit allows")
    return out


# Sampled controllers under a Jacobi master act one step late (every input is the other
# units' output of the previous step). Measured on the paper's scenarios
# (docs/convergence.md, docs/fmi-tools.md): at 10 ms the Table 5 joint loops of 6.5 fall
# into a limit cycle (0.11 rad), 6.6 and 6.4 diverge at 5 ms, and even at 1-2 ms 6.6's
# joints are 0.1-0.2 rad off where Gauss-Seidel stays within 5e-4 rad and the
# predictor-corrector within 5e-6 rad. Above this step the delay is known to destabilise
# them.
JACOBI_UNSTABLE_STEP = 2e-3  # s


def algorithm_warnings(scenario, approach: str, algorithm: str | None) -> list[str]:
    """A warning for a Jacobi run with closed-loop (sampled) controllers: the one-step
    controller delay it adds; what to use instead."""
    if approach != Approach.INTERMEDIATE or algorithm != "jacobi":
        return []
    loops = (["vehicle"] if scenario.vehicle_controller.enabled else []) + \
        [a.name for a in scenario.arms if a.control.controlled]
    if not loops:
        return []
    h = scenario.step_size
    how = ("is known to destabilise them at this step (measured: limit cycles and divergence of the paper's "
           f"loops above {JACOBI_UNSTABLE_STEP * 1e3:g} ms)" if h > JACOBI_UNSTABLE_STEP + 1e-12 else
           "costs accuracy even at this step (measured: 0.1 rad in the joints of scenario 6.6 at 1 ms)")
    return [f"algorithm jacobi at step {h * 1e3:g} ms: every controller ({', '.join(loops)}) acts one step late, "
            f"which {how}; use --algorithm gauss-seidel or predictor-corrector (the default)"]
