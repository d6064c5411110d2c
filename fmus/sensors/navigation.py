"""Navigation FMU: the scenario's sensors (IMU, depth, compass, DVL, USBL, GNSS, joint
encoders, wrist force/torque; ``uvmms_sensors``) on the control grid with their rates, latencies and seeds, and the
error-state Kalman filter fed by them; the same ``uvmms_sensors.navigation.Navigation``
the monolithic reference runs.

Inputs: the vehicle's p, Q, nu (the true state at t_k) and nu_dot (its acceleration with
the inputs of the coming step); with joint encoders on an arm its joint positions
``q_<arm>_*``, with a force/torque sensor its reaction wrench ``w_<arm>_*`` (at A_k, A_k
axes, as the arm unit outputs it, with the coming step's inputs). Outputs at t_k: the estimate p_hat, Q_hat, nu_hat (ports
of the vehicle's kinds: a controller reads them in place of the vehicle's), rpy_hat, the
standard deviations std_*, and every measurement ``<sensor>_<value>`` as it is out at t_k.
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



def _arms_measured(spec, model) -> tuple[list[str], list[str]]:
    """(arms whose joints an encoder reads, arms whose wrench a force/torque sensor reads)."""
    names = [a.name for a in model.spec.arms]
    enc = sorted({s.model.arm for s in spec.sensors if s.model.kind == "encoders"}, key=names.index)
    ft = sorted({names[s.model.arm_index] for s in spec.sensors if s.model.kind == "force_torque"}, key=names.index)
    return enc, ft


def _suite(d: dict):
    """(model, NavigationSpec) of the unit's build data, validated (problems -> UnitError)."""
    from uvmms_physics import build_model, parse_system
    from uvmms_physics.system_file import FieldReader
    from uvmms_sensors.config import read_navigation

    model = build_model(parse_system(d["system"], "navigation system"))
    rd = FieldReader("navigation")
    top = {"sensors": d["sensors"], "vehicle_controller": {"feedback": "estimated" if d["feedback"] else "true"}}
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
    enc, ft = _arms_measured(spec, model)
    for a in enc:
        arm = model.spec.arms[[x.name for x in model.spec.arms].index(a)]
        qu = ["rad" if j.type == "revolute" else "m" for j in arm.joints]
        t.add(f"q_{a}", [f"q_{a}_{l}" for l in range(1, len(qu) + 1)], "input", qu,
              f"true joint positions of arm {a}", kind="joint_position", frame="none")
    for a in ft:
        t.add(f"w_{a}", [f"w_{a}_{i}" for i in range(1, 7)], "input", WRENCH,
              f"reaction wrench of arm {a} on the vehicle at A, A axes [n; f] (the arm unit's w)", kind="wrench",
              frame="attachment")
    deps = tuple(t.group_names("p", "Q", "nu", *[f"q_{a}" for a in enc]))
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
        self._enc, self._ft = _arms_measured(spec, self.model)
        names = [a.name for a in self.model.spec.arms]
        self._q = np.zeros(self.model.nq)
        self._w = np.zeros((1, len(names), 6))
        self._arm_index = {a: names.index(a) for a in self._enc + self._ft}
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
        w_arm = None
        if with_acc and self._ft:
            for a in self._ft:  # at A_k in A_k axes -> at O_0 in vehicle axes: w_0 = XA^T w_A
                k = self._arm_index[a]
                self._w[0, k] = self.model.XA[k].T @ self.g(f"w_{a}")
            w_arm = self._w.copy()
        return Motion(p=self.g("p").copy()[None], R=rot_from_quat((Q / n)[None]), nu=self.g("nu").copy()[None],
                      nu_dot=self.g("nu_dot").copy()[None] if with_acc else None, q=self._q.copy()[None], w_arm=w_arm)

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

    def extra_state(self):
        import copy

        nav = self.nav
        f = nav.filter
        tree = {"sensors": {n: s.get_state() for n, s in nav.sensors.items()}, "k": nav.k,
                "imu_last": None if nav._imu_last is None else nav._imu_last.copy(),
                "nis": copy.deepcopy(nav.nis),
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
        if s["filter"] is not None:
            f = nav.filter
            f.p, f.v, f.Q, f.b_a, f.b_g, f.P, f.w, hist = (copy.deepcopy(x) for x in s["filter"])
            f.history = deque(hist, maxlen=f.history.maxlen)
