"""References FMU: the reference trajectories of a scenario (vehicle pose and every
controlled arm's joints, with analytic rates), including the inverse kinematics of
task-space arms (eq. 44; with an orientation for arms of six or more joints). The
references depend on time only; a task arm's end-effector tracking error (outputs
``<arm>_e_ee_*``) depends on its measured joints (inputs ``<arm>_q_*``)."""
from __future__ import annotations

import json

import numpy as np

from uvmms_control.references import make_reference
from uvmms_control import signal_names as sn
from uvmms_control.task_space import TaskSpaceReference
from uvmms_physics import build_model, parse_system

from ..common.slave import BulkSlave
from ..common.variables import Table
from .vehicle_controller import DOFS, POSE_UNITS, RATE_UNITS


def references_table(d: dict) -> Table:
    t = Table()
    t.add("eta_d", [sn.vehicle_reference(x) for x in DOFS], "output", POSE_UNITS, "reference pose (world position, ZYX angles)",
          depends_on=(), kind="pose", frame="body")
    t.add("eta_d_dot", [sn.vehicle_reference_rate(x) for x in DOFS], "output", RATE_UNITS, "reference pose rate (analytic)",
          depends_on=(), kind="pose_rate", frame="body")
    for arm in d["arms"]:
        qu = ["rad" if j == "revolute" else "m" for j in arm["joint_types"]]
        L = len(qu)
        k = arm["name"]
        t.add(f"{k}_q_d", [sn.joint_reference(k, l) for l in range(1, L + 1)], "output", qu,
              f"reference joint position of {k}" + (" (inverse kinematics of eq. 44)" if arm["mode"] == "task" else ""),
              depends_on=(), kind="joint_position", frame="none")
        t.add(f"{k}_qd_d", [sn.joint_reference_rate(k, l) for l in range(1, L + 1)], "output", [u + "/s" for u in qu],
              f"reference joint rate of {k}", depends_on=(), kind="joint_velocity", frame="none")
        if arm["mode"] == "task":
            _task_variables(t, k, qu, len(arm["task_reference"]) == 6)
    return t


def _task_variables(t: Table, k: str, qu: list[str], orientation: bool) -> None:
    """A task arm's measured joints (in) and end-effector reference, error, IK residual (out)."""
    names = sn.task_signals(k, orientation)
    L = len(qu)
    t.add(f"{k}_q", [sn.measured_joint(k, l) for l in range(1, L + 1)], "input", qu, f"measured joint position of {k}",
          kind="joint_position", frame="none")
    deps = tuple(t.names(f"{k}_q"))
    t.add(f"{k}_p_ee_d", names["p_ee_d"], "output", "m", f"end-effector position reference of {k}, A axes",
          depends_on=())
    t.add(f"{k}_ik_residual", names["ik_residual"], "output", "m",
          f"|p_ref - p(q_d)|: the inverse kinematics' position miss ({k})", depends_on=())
    t.add(f"{k}_e_ee", names["e_ee"], "output", "m", f"end-effector position error p_ref - p(q) of {k}, A axes",
          depends_on=deps)
    if orientation:
        t.add(f"{k}_rpy_ee_d", names["rpy_ee_d"], "output", "rad",
              f"end-effector orientation reference of {k} (ZYX roll pitch yaw relative to A)", depends_on=())
        t.add(f"{k}_ik_residual_rot", names["ik_residual_rot"], "output", "rad",
              f"|rotation vector of R_ref R(q_d)^T|: the inverse kinematics' orientation miss ({k})", depends_on=())
        t.add(f"{k}_e_ee_rot", names["e_ee_rot"], "output", "rad",
              f"end-effector orientation error of {k}: rotation vector of R_ref R(q)^T, A axes", depends_on=deps)


class ReferencesSlave(BulkSlave):
    """UVMMS scenario references: windowed sines, ramps, waypoints, tables, sequences, the
    6.6 spiral and task-space IK."""

    @classmethod
    def table(cls, defaults):
        return references_table(defaults)

    def initialize(self):
        d = self.DEFAULTS
        self.vref = [make_reference(d["vehicle"][x], f"vehicle_reference.{x}") for x in DOFS]
        self.arms = []
        self._samples = {}  # task arm -> (t, TaskSample): one IK solve per time
        model = None
        # The time-only outputs (eta_d, eta_d_dot, every joint arm's q_d, qd_d) as one
        # gather: each distinct reference definition is evaluated once per time (the
        # paper's arms share theirs), its value and rate written by index into the buffer.
        distinct: dict[str, int] = {}
        self._refs: list = []
        src, dst = [], []

        def share(spec, ref, value_i, rate_i):
            key = json.dumps(spec, sort_keys=True, default=repr)  # the definition: equal ones evaluate equally
            if key not in distinct:
                distinct[key] = len(self._refs)
                self._refs.append(ref)
            src.append(distinct[key])
            dst.append((value_i, rate_i))

        grp = self.tab.groups
        for j, x in enumerate(DOFS):
            share(d["vehicle"][x], self.vref[j], grp["eta_d"].start + j, grp["eta_d_dot"].start + j)
        for a in d["arms"]:
            if a["mode"] == "task":
                if model is None:
                    model = build_model(parse_system(d["system"], f"{self.instance_name} system"))
                refs = [make_reference(r, f"arms.{a['name']}.reference") for r in a["task_reference"]]
                ts = TaskSpaceReference(model, a["index"], refs, q0=np.array(a["q0"]), ik_options=a.get("ik_options", {}))
                self.arms.append((a["name"], "task", refs, ts))
            else:
                refs = [make_reference(r, f"arms.{a['name']}.reference") for r in a["joint_reference"]]
                q_d, qd_d = grp[f"{a['name']}_q_d"], grp[f"{a['name']}_qd_d"]
                for l, (spec, ref) in enumerate(zip(a["joint_reference"], refs)):
                    share(spec, ref, q_d.start + l, qd_d.start + l)
                self.arms.append((a["name"], "joint", refs, None))
        self._ref_src = np.array(src, dtype=np.intp)
        self._value_dst = np.array([v for v, _ in dst], dtype=np.intp)
        self._rate_dst = np.array([r for _, r in dst], dtype=np.intp)
        self._tasks = [arm for arm in self.arms if arm[1] == "task"]

    def step(self, t, dt):
        pass

    def compute_outputs(self):
        t = self._time
        refs = self._refs
        self.r[self._value_dst] = np.array([r.value(t) for r in refs])[self._ref_src]
        self.r[self._rate_dst] = np.array([r.rate(t) for r in refs])[self._ref_src]
        for name, _, _, ts in self._tasks:
            cached = self._samples.get(name)
            smp = cached[1] if cached is not None and cached[0] == t else ts.evaluate(t)
            self._samples[name] = (t, smp)
            e_p, e_R = ts.error(self.g(f"{name}_q"), smp)
            self.g(f"{name}_p_ee_d")[:] = smp.p_ref
            self.g(f"{name}_ik_residual")[:] = smp.residual
            self.g(f"{name}_e_ee")[:] = e_p
            if ts.orientation:
                self.g(f"{name}_rpy_ee_d")[:] = smp.rpy_ref
                self.g(f"{name}_ik_residual_rot")[:] = smp.residual_rotation
                self.g(f"{name}_e_ee_rot")[:] = e_R
            self.g(f"{name}_q_d")[:] = smp.q_ref
            self.g(f"{name}_qd_d")[:] = smp.qd_ref

    def extra_state(self):
        return [ts.get_state() for _, _, _, ts in self.arms if ts is not None]

    def restore_extra_state(self, s):
        self._samples = {}
        tasks = [ts for _, _, _, ts in self.arms if ts is not None]
        for ts, st in zip(tasks, s or []):
            ts.set_state(st)
