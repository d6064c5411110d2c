"""Navigation FMU: the scenario's sensors (IMU, depth, compass, DVL, USBL, GNSS, joint
encoders, wrist force/torque; ``uvmms_sensors``) on the control grid with their rates, latencies and seeds, and the
error-state Kalman filter fed by them; the same ``uvmms_sensors.navigation.Navigation``
the monolithic reference runs.

Inputs: the vehicle's p, Q, nu (the true state at t_k) and nu_dot (its acceleration with
the inputs of the coming step); with joint encoders on an arm its joint positions
``q_<arm>_*``, with a force/torque sensor its reaction wrench ``w_<arm>_*`` (at A_k, A_k
axes, as the arm unit outputs it, with the coming step's inputs) or, at joint l, the wrench
through that joint ``F_<arm>_<l>_*`` (the arm unit's F_<l>); with sensors on its links its
``qd_<arm>_*`` and ``qdd_<arm>_*`` too. Outputs at t_k: the estimate p_hat, Q_hat, nu_hat (ports
of the vehicle's kinds: a controller reads them in place of the vehicle's), rpy_hat, the
standard deviations std_*, every measurement ``<sensor>_<value>`` as it is out at t_k and,
for an arm whose controller reads its estimate, q_hat_<arm>_*, qd_hat_<arm>_* (its encoders
through the g-h filter of uvmms_sensors/joint_estimator.py).
The estimate depends on p, Q, nu only: the IMU's sample of tick k is taken in the step
from t_k (with nu_dot then), and the filter integrates it at t_k+1 (docs/sensors.md).
Sensor seeds are Integer parameters ``seed_<sensor>`` (and ``seed_estimator``); the rest
of the suite is the unit's build data."""
from __future__ import annotations

import numpy as np

from ..common import fmu_state
from ..common.input_checks import bad_quaternion
from ..common.slave import BulkSlave, UnitError
from ..common.variables import SPATIAL_ACC, TWIST, WRENCH, Table



def _arms_measured(spec, model) -> tuple[list[str], list[str], list[str]]:
    """(arms whose joints q the unit reads: an encoder's or a sensor's on a link, arms whose wrench a
    force/torque sensor reads, arms whose links carry a sensor: their qd and qdd too)."""
    names = [a.name for a in model.spec.arms]
    on = sorted({names[int(model.arm_of[s.model.mount.body])] for s in spec.sensors
                 if getattr(getattr(s.model, "mount", None), "body", 0) != 0}, key=names.index)
    enc = sorted({s.model.arm for s in spec.sensors if s.model.kind == "encoders"} | set(on), key=names.index)
    ft = sorted({names[s.model.arm_index] for s in spec.sensors if s.model.kind == "force_torque"
                 and s.model.mount.body == 0}, key=names.index)  # (at a joint: from the arm's q, qd, qdd)
    return enc, ft, on


def _joints_measured(spec, model) -> list[tuple[str, int]]:
    """(arm, joint l) of every force/torque sensor at a joint (its link's frame): the arm unit's F<l> in."""
    names = [a.name for a in model.spec.arms]
    out = []
    for s in spec.sensors:
        b = s.model.mount.body if s.model.kind == "force_torque" else 0
        if b:
            k = int(model.arm_of[b])
            if (names[k], b - int(model.arm_lo[k]) + 1) not in out:
                out.append((names[k], b - int(model.arm_lo[k]) + 1))
    return out


def _suite(d: dict):
    """(model, NavigationSpec) of the unit's build data, validated (problems -> UnitError)."""
    from uvmms_physics import build_model, parse_system
    from uvmms_physics.system_file import FieldReader
    from uvmms_sensors.config import read_navigation

    model = build_model(parse_system(d["system"], "navigation system"))
    rd = FieldReader("navigation")
    top = {"sensors": d["sensors"], "vehicle_controller": {"feedback": "estimated" if d["feedback"] else "true"},
           "arms": {a: {"feedback": fb} for a, fb in (d.get("arms_feedback") or {}).items()}}
    if d.get("estimator") is not None:
        top["estimator"] = d["estimator"]
    spec = read_navigation(rd, top, model, float(d["step_size"]))
    if rd.problems:
        raise UnitError("; ".join(f"{f}: {m}" for f, m in rd.problems))
    return model, spec


def navigation_table(d: dict) -> Table:
    model, spec = _suite(d)
    t = Table()
    t.add("step_size", "step_size", "parameter", "s", "control step: the sensors' clock", d["step_size"])
    for s in spec.sensors:
        t.add(f"seed_{s.name}", f"seed_{s.name}", "parameter", "1", f"seed of sensor {s.name} ({s.model.kind}; PCG64)",
              s.timing.seed, type="Integer")
    if spec.estimator is not None:
        t.add("seed_estimator", "seed_estimator", "parameter", "1", "seed of the initial estimate's error",
              spec.estimator.seed, type="Integer")
    x0 = d["x0"]
    t.add("p", ["p_1", "p_2", "p_3"], "input", "m", "true position of O_0, world NED", x0[0:3],
          kind="position", frame="body")
    t.add("Q", ["Q_1", "Q_2", "Q_3", "Q_4"], "input", "1", "true attitude quaternion (w, x, y, z), vehicle to world",
          x0[3:7], kind="attitude", frame="body")
    t.add("nu", [f"nu_{i}" for i in range(1, 7)], "input", TWIST, "true body twist [omega; v], vehicle axes at O_0",
          x0[7:13], kind="twist", frame="body")
    t.add("nu_dot", [f"nu_dot_{i}" for i in range(1, 7)], "input", SPATIAL_ACC,
          "time derivative of the body twist with the coming step's inputs (the IMU's acceleration)",
          kind="spatial_acceleration", frame="body")
    enc, ft, on = _arms_measured(spec, model)
    for a in enc:
        arm = model.spec.arms[[x.name for x in model.spec.arms].index(a)]
        qu = ["rad" if j.type == "revolute" else "m" for j in arm.joints]
        t.add(f"q_{a}", [f"q_{a}_{l}" for l in range(1, len(qu) + 1)], "input", qu,
              f"true joint positions of arm {a}", kind="joint_position", frame="none")
        if a in on:  # sensors on its links: the links' velocities and accelerations
            t.add(f"qd_{a}", [f"qd_{a}_{l}" for l in range(1, len(qu) + 1)], "input", [u + "/s" for u in qu],
                  f"true joint velocities of arm {a}", kind="joint_velocity", frame="none")
            t.add(f"qdd_{a}", [f"qdd_{a}_{l}" for l in range(1, len(qu) + 1)], "input", [u + "/s2" for u in qu],
                  f"joint accelerations of arm {a} with the coming step's inputs (IMUs on its links)",
                  kind="joint_acceleration", frame="none")
    for a, l in _joints_measured(spec, model):
        t.add(f"F{l}_{a}", [f"F_{a}_{l}_{i}" for i in range(1, 7)], "input", WRENCH,
              f"wrench through joint {l} of arm {a} on link {l} [n; f], link axes (eq. 30; the arm unit's F_{l})",
              kind="wrench", frame="link")
    for a in ft:
        t.add(f"w_{a}", [f"w_{a}_{i}" for i in range(1, 7)], "input", WRENCH,
              f"reaction wrench of arm {a} on the vehicle at A, A axes [n; f] (the arm unit's w)", kind="wrench",
              frame="attachment")
    deps = tuple(t.group_names("p", "Q", "nu", *[f"q_{a}" for a in enc], *[f"qd_{a}" for a in on]))
    if spec.estimator is not None:
        t.add("p_hat", ["p_hat_1", "p_hat_2", "p_hat_3"], "output", "m", "estimated position of O_0, world NED",
              x0[0:3], depends_on=deps, kind="position", frame="body")
        t.add("Q_hat", [f"Q_hat_{i}" for i in range(1, 5)], "output", "1",
              "estimated attitude quaternion (w, x, y, z), vehicle to world", x0[3:7], depends_on=deps,
              kind="attitude", frame="body")
        t.add("nu_hat", [f"nu_hat_{i}" for i in range(1, 7)], "output", TWIST,
              "estimated body twist [omega; v], vehicle axes at O_0", x0[7:13], depends_on=deps, kind="twist",
              frame="body")
        t.add("rpy_hat", ["roll_hat", "pitch_hat", "yaw_hat"], "output", "rad", "estimated {name} (ZYX)",
              depends_on=deps)
        t.add("std", [f"std_{s}" for s in ("x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw")], "output",
              ["m"] * 3 + ["m/s"] * 3 + ["rad"] * 3,
              "standard deviation of the estimate's error (position world, velocity world, attitude vehicle axes)",
              depends_on=deps)
    for s in spec.sensors:
        t.add(f"m_{s.name}", [f"{s.name}_{o}" for o in s.model.outputs], "output", list(s.model.units),
              f"measurement of sensor {s.name} ({s.model.kind}) out at this point", depends_on=deps)
    arms = {a.name: a for a in model.spec.arms}
    for j in spec.joints:  # arms.<arm>.feedback: estimated (uvmms_sensors/joint_estimator.py)
        qu = ["rad" if jt.type == "revolute" else "m" for jt in arms[j.arm].joints]
        L = range(1, len(qu) + 1)
        q0 = np.asarray(x0, float)[13:]
        nq = len(q0) // 2
        t.add(f"q_hat_{j.arm}", [f"q_hat_{j.arm}_{l}" for l in L], "output", qu,
              f"estimated joint positions of arm {j.arm} (its encoders through a g-h filter)",
              q0[j.joints].tolist(), depends_on=deps, kind="joint_position", frame="none")
        t.add(f"qd_hat_{j.arm}", [f"qd_hat_{j.arm}_{l}" for l in L], "output", [u + "/s" for u in qu],
              f"estimated joint velocities of arm {j.arm} (its encoders through a g-h filter)",
              q0[nq:][j.joints].tolist(), depends_on=deps, kind="joint_velocity", frame="none")
    return t


class NavigationSlave(BulkSlave):
    """UVMMS navigation: vehicle sensors with rates, latencies and seeded noise, and the
    error-state Kalman filter's pose and twist with their standard deviations."""

    @classmethod
    def table(cls, defaults):
        return navigation_table(defaults)

    def initialize(self):
        import dataclasses

        d = self.DEFAULTS
        self.model, spec = _suite(d)
        h = float(self.g("step_size")[0])
        if abs(h - float(d["step_size"])) > 1e-12 * h:
            raise UnitError(f"parameter step_size: {h!r} s differs from the {d['step_size']!r} s the sensors' rates "
                            "and latencies were checked on (rebuild the unit for another step)")
        sensors = []
        for s in spec.sensors:
            seed = self.ints[f"seed_{s.name}"]
            if seed < 0:
                raise UnitError(f"parameter seed_{s.name}: expected a non-negative integer, got {seed}")
            sensors.append(dataclasses.replace(s, timing=dataclasses.replace(s.timing, seed=seed)))
        est = spec.estimator
        if est is not None:
            est = dataclasses.replace(est, seed=self.ints["seed_estimator"])
        self.h = h
        self._enc, self._ft, self._on = _arms_measured(spec, self.model)
        names = [a.name for a in self.model.spec.arms]
        self._q = np.zeros(self.model.nq)
        self._qd, self._qdd = np.zeros(self.model.nq), np.zeros(self.model.nq)
        self._w = np.zeros((1, len(names), 6))
        self._arm_index = {a: names.index(a) for a in self._enc + self._ft}
        self._joints = [(a, l, int(self.model.arm_lo[names.index(a)]) + l - 1) for a, l in
                        _joints_measured(spec, self.model)]
        self._fj = np.zeros((1, self.model.nb, 6))
        self.nav = dataclasses.replace(spec, sensors=tuple(sensors), estimator=est).build(
            np.asarray(d["x0"], float), h)

    def _motion(self, with_acc: bool):
        from uvmms_sensors.kinematics import rot_from_quat
        from uvmms_sensors.models import Motion

        Q = self.g("Q")
        n = float(np.linalg.norm(Q))
        if not (np.isfinite(n) and n > 0):
            raise UnitError(bad_quaternion("Q", Q, "the vehicle's attitude", "the vehicle's Q_* output"))
        for a in self._enc:
            self._q[self.model.arm_slice(self._arm_index[a])] = self.g(f"q_{a}")
        for a in self._on:
            sl = self.model.arm_slice(self._arm_index[a])
            self._qd[sl] = self.g(f"qd_{a}")
            if with_acc:
                self._qdd[sl] = self.g(f"qdd_{a}")
        w_arm = None
        if with_acc and self._ft:
            for a in self._ft:  # at A_k in A_k axes -> at O_0 in vehicle axes: w_0 = XA^T w_A
                k = self._arm_index[a]
                self._w[0, k] = self.model.XA[k].T @ self.g(f"w_{a}")
            w_arm = self._w.copy()
        f_joint = None
        if with_acc and self._joints:
            for a, l, b in self._joints:
                self._fj[0, b] = self.g(f"F{l}_{a}")
            f_joint = self._fj.copy()
        return Motion(f_joint=f_joint, p=self.g("p").copy()[None], R=rot_from_quat((Q / n)[None]), nu=self.g("nu").copy()[None],
                      nu_dot=self.g("nu_dot").copy()[None] if with_acc else None, q=self._q.copy()[None], w_arm=w_arm,
                      qd=self._qd.copy()[None], qdd=self._qdd.copy()[None] if with_acc else None)

    def _k(self, t):
        return int(round((t - self._t_start) / self.h))

    def step(self, t, dt):
        if abs(dt - self.h) > 1e-9 * self.h:
            raise UnitError(f"communication step {dt!r} s differs from parameter step_size {self.h!r} s (the sensors "
                            "are sampled on that grid)")
        k = self._k(t)
        self.nav.observe(k, self._motion(False))  # (already done when the outputs were read at t)
        self.nav.sample_inertial(k, self._motion(True))

    def compute_outputs(self):
        self.nav.observe(self._k(self._time), self._motion(False))
        if self.nav.filter is not None:
            p, Q, nu = self.nav.estimate()
            row = self.nav.estimate_row()
            self.g("p_hat")[:] = p
            self.g("Q_hat")[:] = Q
            self.g("nu_hat")[:] = nu
            self.g("rpy_hat")[:] = row[3:6]
            self.g("std")[:] = row[12:21]
        for name, s in self.nav.sensors.items():
            self.g(f"m_{name}")[:] = s.y
        for arm, j in self.nav.joints.items():
            self.g(f"q_hat_{arm}")[:] = j.q
            self.g(f"qd_hat_{arm}")[:] = j.qd

    def extra_state(self):
        import copy

        nav = self.nav
        f = nav.filter
        tree = {"sensors": {n: s.get_state() for n, s in nav.sensors.items()}, "k": nav.k,
                "imu_last": None if nav._imu_last is None else nav._imu_last.copy(),
                "nis": copy.deepcopy(nav.nis), "joints": {a: j.get_state() for a, j in nav.joints.items()},
                "filter": None if f is None else (f.p.copy(), f.v.copy(), f.Q.copy(), f.b_a.copy(), f.b_g.copy(),
                                                  f.P.copy(), f.w.copy(), copy.deepcopy(list(f.history)))}
        return [fmu_state.pack_tree(tree)]  # nested values as one float64 array: serialisable, no pickle

    def restore_extra_state(self, s):
        if s is None:
            return
        s = fmu_state.unpack_tree(s[0])
        import copy
        from collections import deque

        nav = self.nav
        for n, st in s["sensors"].items():
            nav.sensors[n].set_state(st)
        nav.k, nav._imu_last, nav.nis = s["k"], s["imu_last"], copy.deepcopy(s["nis"])
        for a, st in s.get("joints", {}).items():
            nav.joints[a].set_state(st)
        if s["filter"] is not None:
            f = nav.filter
            f.p, f.v, f.Q, f.b_a, f.b_g, f.P, f.w, hist = (copy.deepcopy(x) for x in s["filter"])
            f.history = deque(hist, maxlen=f.history.maxlen)
