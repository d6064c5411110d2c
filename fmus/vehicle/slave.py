"""Vehicle FMU: the 6-DOF vehicle of the intermediate approach (a thin adapter over
``uvmms_physics.units.VehicleUnit``)."""
from __future__ import annotations

import numpy as np

from uvmms_physics import spatial
from uvmms_physics.layout import SL_NU, SL_P, SL_Q, X_VEHICLE
from uvmms_physics.units import VehicleUnit

from ..common.params import body_from_params, body_params, parse_with_fmi_names
from ..common.slave import PlantSlave, UnitError
from ..common.variables import MA6, SPATIAL_ACC, SYM6, TWIST, WRENCH, Table, per_second

_SYM6_IDX = [(int(ij[0]) - 1, int(ij[1]) - 1) for ij in SYM6]


def vehicle_table(d: dict) -> Table:
    t = Table()
    env, veh, ports = d["environment"], d["vehicle"], d["ports"]
    T = np.asarray(veh["thrusters"]["configuration"], float) if veh.get("thrusters") else np.zeros((6, 0))
    n_thr = T.shape[1]
    # ---- parameters
    t.add("g", "g", "parameter", "m/s2", "gravitational acceleration along world z (NED, down)", env["gravity"])
    t.add("rho", "rho", "parameter", "kg/m3", "fluid density", env["fluid_density"])
    for name, unit, desc, val in body_params("0", veh["body"]):
        t.add(name, name, "parameter", unit, desc, val)
    rows = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]
    for i in range(6):
        t.add(f"T_{i + 1}", [f"T_{i + 1}_{j + 1}" for j in range(n_thr)], "parameter", "m" if i >= 3 else "1",
              f"thruster configuration matrix T(alpha), row {rows[i]} (eq. 38)", list(T[i]))
    for k, port in enumerate(ports, 1):
        t.add(f"r_A{k}", [f"r_A{k}_{i}" for i in (1, 2, 3)], "parameter", "m",
              f"attachment point of port {k} ({port['name']}) in the vehicle frame, r_1|k/0 (eq. 40)",
              list(port["position"]))
        t.add(f"rpy_A{k}", [f"rpy_A{k}_{i}" for i in (1, 2, 3)], "parameter", "rad",
              f"attachment frame {k} axes: roll, pitch, yaw relative to the vehicle axes", list(port["rpy"]))
    x0 = d["x0"]
    t.add("p0", ["p0_1", "p0_2", "p0_3"], "parameter", "m", "initial position of O_0, world NED", list(x0["p"]))
    t.add("rpy0", ["rpy0_1", "rpy0_2", "rpy0_3"], "parameter", "rad", "initial roll, pitch, yaw (ZYX)",
          list(x0["rpy"]))
    t.add("nu0", [f"nu0_{i}" for i in range(1, 7)], "parameter", TWIST,
          "initial body twist [omega (rad/s); v (m/s)]", list(x0["nu"]))
    t.add("n_substeps", "n_substeps", "parameter", "1", "RK4 steps per communication step", d["n_substeps"],
          type="Integer")
    t.add("coupling", "coupling", "parameter", "1",
          "0: articulated (uses Ma, b: exact, stable); 1: wrench (uses w: the naive exchange, unstable)", 0,
          type="Integer")
    t.add("fixed", "fixed", "parameter", "1", "1: vehicle held at its initial pose", int(bool(veh.get("fixed"))),
          type="Integer")
    # ---- inputs
    t.add("u", [f"u_{j + 1}" for j in range(n_thr)], "input", "N", "thruster force", 0.0,
          kind="thruster_force", frame="thruster")
    t.add("v_f", ["v_f_1", "v_f_2", "v_f_3"], "input", "m/s",
          "fluid velocity at the vehicle's CoB (p_b_*), world frame", list(env["fluid_velocity"]),
          kind="linear_velocity", frame="world")
    t.add("a_f", ["a_f_1", "a_f_2", "a_f_3"], "input", "m/s2",
          "fluid acceleration at the vehicle's CoB, world frame (also the rate of v_f_* over the coming step)",
          list(env["fluid_acceleration"]), kind="linear_acceleration", frame="world")
    coupling_in = []
    for k, port in enumerate(ports, 1):
        t.add(f"Ma{k}", [f"Ma_{k}_{ij}" for ij in SYM6], "input", MA6,
              f"articulated inertia M_a of arm {k} at A_{k}, A_{k} axes (upper triangle; kg, kg.m, kg.m2 blocks)",
              kind="articulated_inertia", frame="attachment")
        t.add(f"b{k}", [f"b_{k}_{i}" for i in range(1, 7)], "input", WRENCH,
              f"bias wrench b of arm {k} at A_{k}: vehicle exerts M_a aA + b on the arm [n (N.m); f (N)]",
              kind="wrench", frame="attachment")
        t.add(f"w{k}", [f"w_{k}_{i}" for i in range(1, 7)], "input", WRENCH,
              f"reaction wrench of arm {k} on the vehicle at A_{k} [n (N.m); f (N)] (coupling=1 only)",
              kind="wrench", frame="attachment")
        coupling_in += t.group_names(f"Ma{k}", f"b{k}", f"w{k}")
    for k, port in enumerate(ports, 1):
        t.add(f"Ma{k}_rate", [f"Ma_{k}_{ij}_rate" for ij in SYM6], "input", per_second(MA6),
              f"time rate of Ma_{k}_* over the coming step (0: held)",
              kind="articulated_inertia_rate", frame="attachment")
        t.add(f"b{k}_rate", [f"b_{k}_{i}_rate" for i in range(1, 7)], "input", per_second(WRENCH),
              f"time rate of b_{k}_* over the coming step (0: held)", kind="wrench_rate", frame="attachment")
        t.add(f"w{k}_rate", [f"w_{k}_{i}_rate" for i in range(1, 7)], "input", per_second(WRENCH),
              f"time rate of w_{k}_* over the coming step (0: held)", kind="wrench_rate", frame="attachment")
    feed = tuple(t.group_names("u", "v_f", "a_f") + coupling_in)
    # ---- outputs
    t.add("p", ["p_1", "p_2", "p_3"], "output", "m", "position of O_0, world NED", list(x0["p"]), depends_on=(),
          kind="position", frame="body")
    t.add("Q", ["Q_1", "Q_2", "Q_3", "Q_4"], "output", "1", "attitude quaternion (w, x, y, z), vehicle to world",
          [1, 0, 0, 0], depends_on=(), kind="attitude", frame="body")
    t.add("rpy", ["roll", "pitch", "yaw"], "output", "rad", "{name} (ZYX Euler angles, eq. 11)", depends_on=(),
          kind="euler_angles", frame="body")
    t.add("nu", [f"nu_{i}" for i in range(1, 7)], "output", TWIST,
          "body twist [omega (rad/s); v (m/s)] in vehicle axes at O_0", depends_on=(), kind="twist", frame="body")
    t.add("nu_dot", [f"nu_dot_{i}" for i in range(1, 7)], "output", SPATIAL_ACC,
          "time derivative of the body twist [rad/s2; m/s2]", depends_on=feed,
          kind="spatial_acceleration", frame="body")
    t.add("w_thr", [f"w_thr_{i}" for i in range(1, 7)], "output", WRENCH,
          "thruster wrench T(alpha) u at O_0 [n (N.m); f (N)]", depends_on=tuple(t.names("u")),
          kind="wrench", frame="body")
    t.add("p_b", ["p_b_1", "p_b_2", "p_b_3"], "output", "m",
          "centre of buoyancy of the vehicle, world NED: where its fluid inputs v_f_*, a_f_* are meant",
          depends_on=(), kind="position", frame="body")
    for k, port in enumerate(ports, 1):
        t.add(f"vA{k}", [f"vA_{k}_{i}" for i in range(1, 7)], "output", TWIST,
              f"twist of attachment frame A_{k} in its axes [rad/s; m/s]", depends_on=(),
              kind="twist", frame="attachment")
        t.add(f"aA{k}", [f"aA_{k}_{i}" for i in range(1, 7)], "output", SPATIAL_ACC,
              f"spatial acceleration of A_{k} in its axes [rad/s2; m/s2]", depends_on=feed,
              kind="spatial_acceleration", frame="attachment")
        t.add(f"QA{k}", [f"QA_{k}_{i}" for i in range(1, 5)], "output", "1",
              f"attitude of A_{k}, quaternion (w, x, y, z), A_{k} to world", [1, 0, 0, 0], depends_on=(),
              kind="attitude", frame="attachment")
        t.add(f"pA{k}", [f"pA_{k}_{i}" for i in range(1, 4)], "output", "m", f"origin of A_{k} in the world",
              depends_on=(), kind="position", frame="attachment")
    return t


class VehicleSlave(PlantSlave):
    """UVMMS vehicle (intermediate approach): 6-DOF rigid body with added mass, hydrostatics
    and damping, coupled to K arms through their articulated inertia and bias wrench."""

    STATE_OUTPUTS = True
    MONITOR_GROUPS = ("p_b",)  # computed when read: the flow field's input, free without one

    @property
    def STATE_GROUPS(self):  # p, Q, rpy, nu and every port's vA, QA, pA (unit_kernels.vehicle_io)
        K = len(self.DEFAULTS["ports"])
        return ("p", "Q", "rpy", "nu") + tuple(f"{g}{k}" for k in range(1, K + 1) for g in ("vA", "QA", "pA"))

    @classmethod
    def table(cls, defaults):
        return vehicle_table(defaults)

    def initialize(self):
        d = self.DEFAULTS
        p = {v.name: float(self.r[i]) for i, v in enumerate(self.tab.reals()) if v.causality == "parameter"}
        body, names = body_from_params("0", p)
        K = len(d["ports"])
        n_thr = len(self.tab.names("u"))
        T = [[p[f"T_{i}_{j}"] for j in range(1, n_thr + 1)] for i in range(1, 7)]
        system = {"format": "uvmms-system/1", "name": self.instance_name,
                  "environment": {"gravity": p["g"], "fluid_density": p["rho"]},
                  "vehicle": {"fixed": bool(self.ints["fixed"]), "body": body}}
        if n_thr:
            system["vehicle"]["thrusters"] = {"configuration": T}
        fieldmap = {f"vehicle.body.{k}": v for k, v in names.items()}
        fieldmap.update({"environment.gravity": "g", "environment.fluid_density": "rho",
                         "vehicle.thrusters.configuration": "T_*"})
        spec = parse_with_fmi_names(system, fieldmap, f"{self.instance_name} parameters")
        ports = [([p[f"r_A{k}_{i}"] for i in (1, 2, 3)], [p[f"rpy_A{k}_{i}"] for i in (1, 2, 3)]) for k in range(1, K + 1)]
        if self.ints["coupling"] not in (0, 1):
            raise UnitError(f"parameter coupling: expected 0 (articulated) or 1 (wrench), got {self.ints['coupling']}")
        if self.ints["n_substeps"] < 1:
            raise UnitError(f"parameter n_substeps: expected >= 1, got {self.ints['n_substeps']}")
        x0 = np.zeros(X_VEHICLE)
        x0[SL_P] = self.g("p0")
        x0[SL_Q] = spatial.quat_from_rpy(*self.g("rpy0"))
        x0[SL_NU] = self.g("nu0")
        self.unit = VehicleUnit(spec, x0, ports=ports, coupling=("articulated", "wrench")[self.ints["coupling"]],
                                n_substeps=self.ints["n_substeps"])
        self.T = np.asarray(T, float).reshape(6, n_thr)
        # index arrays: symmetric 6x6 from the 21 upper-triangle inputs, per port
        self._ma_idx, self._ma_rate_idx = [], []
        for k in range(1, K + 1):
            for grp, store in ((f"Ma{k}", self._ma_idx), (f"Ma{k}_rate", self._ma_rate_idx)):
                base = self.tab.groups[grp].start
                M = np.zeros((6, 6), dtype=np.intp)
                for n, (i, j) in enumerate(_SYM6_IDX):
                    M[i, j] = M[j, i] = base + n
                store.append(M)
        self._ma_idx = np.array(self._ma_idx, dtype=np.intp).reshape(K, 6, 6)
        self._ma_rate_idx = np.array(self._ma_rate_idx, dtype=np.intp).reshape(K, 6, 6)
        self._b_idx = np.array([np.arange(self.tab.groups[f"b{k}"].start, self.tab.groups[f"b{k}"].stop)
                                for k in range(1, K + 1)], dtype=np.intp).reshape(K, 6)
        self._b_rate_idx = self._b_idx + (self.tab.groups["b1_rate"].start - self.tab.groups["b1"].start if K else 0)
        self._w_idx = np.array([np.arange(self.tab.groups[f"w{k}"].start, self.tab.groups[f"w{k}"].stop)
                                for k in range(1, K + 1)], dtype=np.intp).reshape(K, 6)
        self._w_rate_idx = self._w_idx + (self.tab.groups["w1_rate"].start - self.tab.groups["w1"].start if K else 0)
        grp = self.tab.groups
        self._in_lo = np.array([grp[g].start for g in ("u", "v_f", "a_f")], dtype=np.int64)
        self._gather = np.concatenate([a.reshape(-1) for a in (self._ma_idx, self._b_idx, self._w_idx, self._ma_rate_idx,
                                                               self._b_rate_idx, self._w_rate_idx)]).astype(np.int64)
        # output offsets as unit_kernels.vehicle_io takes them: p, Q, nu, rpy, nu_dot, w_thr, then per port
        self._out_pos = np.array([grp[g].start for g in ("p", "Q", "nu", "rpy", "nu_dot", "w_thr")]
                                 + [grp[f"{g}{k}"].start for k in range(1, K + 1) for g in ("vA", "aA", "QA", "pA")],
                                 dtype=np.int64)
        self.unit.bind_outputs(self.r, self._out_pos)

    def _load_inputs(self, rates: bool):
        self.unit.gather_inputs(self.r, self.T, self._in_lo, self._gather, rates)  # one compiled call

    @property
    def PARTIAL_GROUPS(self):  # no input moves p, Q, rpy, nu, vA, QA, pA: those follow the state alone
        return tuple(g for g, sl in self.tab.groups.items() if self.tab.reals()[sl.start].causality == "input")

    def compute_outputs(self):
        """Every output from the state and the inputs, in one compiled call (into the buffer)."""
        self._load_inputs(rates=False)
        try:
            finite = self.unit.evaluate_bound()
        except np.linalg.LinAlgError:  # the compiled solve refuses a non-finite or singular system
            finite = False
        if not finite:
            raise UnitError("vehicle acceleration is not finite (diverging coupling?)")

    def compute_monitors(self):
        self.g("p_b")[:] = self.unit.cob_position()

    def compute_state_outputs(self):
        """The outputs of the state alone (p, Q, rpy, nu, vA, QA, pA) in one compiled call,
        without an evaluation (nu_dot, aA and w_thr are written too, from the last
        evaluation: they stay stale and are evaluated when read)."""
        self.unit.state_bound()

    def compute_outputs_partial(self):
        """After an input change alone: nu_dot, aA and w_thr change (the state-only outputs
        are written again with the values they had)."""
        self.compute_outputs()
