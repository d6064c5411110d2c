"""Manipulator FMU: one serial arm on a moving base (a thin adapter over
``uvmms_physics.units.ArmUnit``); one FMU per arm of the system file."""
from __future__ import annotations

import numpy as np

from uvmms_physics.unit_kernels import ARM_BAD_QA, ARM_OK, rot_to_quat_into
from uvmms_physics.units import ArmUnit

from uvmms_environment.link_contact import LinkContact

from ..common.params import body_from_params, body_params, parse_with_fmi_names
from ..common.input_checks import bad_quaternion
from ..common.slave import PlantSlave, UnitError
from ..environment.seabed import seabed_from_params, seabed_params
from ..common.variables import MA6, SPATIAL_ACC, SYM6, TWIST, WRENCH, Table, per_second

_IU = np.array([int(ij[0]) - 1 for ij in SYM6], dtype=np.int64)
_JU = np.array([int(ij[1]) - 1 for ij in SYM6], dtype=np.int64)
_DUMMY_VEHICLE = {"mass": 1.0, "inertia": [1.0, 1.0, 1.0], "center_of_gravity": [0, 0, 0], "volume": 0.0}
NO_LIMIT = 1e30  # tau_max start value of a joint without an effort limit (XML doubles cannot be inf)


# FMI parameter prefix -> (system-file key under the joint, revolute unit, prismatic unit, description)
_JOINT_HW = {
    "q_lo": ("limits.lower", "rad", "m", "lower stop position (-{NO_LIMIT} or less: none)"),
    "q_up": ("limits.upper", "rad", "m", "upper stop position ({NO_LIMIT} or more: none)"),
    "k_stop": ("limits.stiffness", "N.m/rad", "N/m", "stiffness k of the stops (> 0 with a stop)"),
    "c_stop": ("limits.damping", "N.m.s/rad", "N.s/m", "damping c of the stops, in contact only (unilateral)"),
    "b_visc": ("friction.viscous", "N.m.s/rad", "N.s/m", "viscous friction b: -b qd"),
    "tau_c": ("friction.coulomb", "N.m", "N", "Coulomb friction tau_c: -tau_c tanh(qd / v_s)"),
    "v_s": ("friction.smoothing_velocity", "rad/s", "m/s", "Coulomb smoothing velocity v_s (> 0 with tau_c > 0)"),
    "armature": ("armature", "kg.m2", "kg", "armature: reflected rotor inertia on the joint axis"),
}


def joint_hardware_params(l: int, j: dict) -> list[tuple[str, str, str, float]]:
    """(name, unit, description, value) of the stops, friction and armature of joint l
    (system-file dict j; absent keys: no stop, no friction, no armature)."""
    vals = {"limits.lower": -NO_LIMIT, "limits.upper": NO_LIMIT}
    for block in ("limits", "friction"):
        vals.update({f"{block}.{k}": float(v) for k, v in (j.get(block) or {}).items()})
    vals["armature"] = float(j.get("armature", 0.0))
    rev = j["type"] == "revolute"
    return [(f"{pre}_{l}", ru if rev else pu, f"joint {l}: {desc.format(NO_LIMIT=f'{NO_LIMIT:g}')}",
             vals.get(key, 0.0)) for pre, (key, ru, pu, desc) in _JOINT_HW.items()]


def joint_hardware_from_params(l: int, p: dict) -> tuple[dict, dict]:
    """The ``limits``, ``friction`` and ``armature`` keys of joint l from parameter values
    (only those in use: the paper's joint stays the paper's); and field -> FMI name."""
    out: dict = {}
    lo, up = p[f"q_lo_{l}"], p[f"q_up_{l}"]
    if lo > -NO_LIMIT or up < NO_LIMIT:
        lim = out["limits"] = {"stiffness": p[f"k_stop_{l}"], "damping": p[f"c_stop_{l}"]}
        if lo > -NO_LIMIT:
            lim["lower"] = lo
        if up < NO_LIMIT:
            lim["upper"] = up
    if p[f"b_visc_{l}"] != 0.0 or p[f"tau_c_{l}"] != 0.0:
        out["friction"] = {"viscous": p[f"b_visc_{l}"], "coulomb": p[f"tau_c_{l}"]}
        if p[f"v_s_{l}"] != 0.0:
            out["friction"]["smoothing_velocity"] = p[f"v_s_{l}"]
    if p[f"armature_{l}"] != 0.0:
        out["armature"] = p[f"armature_{l}"]
    names = {key: f"{pre}_{l}" for pre, (key, *_) in _JOINT_HW.items()}
    names["limits"] = f"q_lo_{l} / q_up_{l}"
    return out, names


def manipulator_table(d: dict) -> Table:
    t = Table()
    env, arm = d["environment"], d["arm"]
    joints = arm["joints"]
    L = len(joints)
    rev = [j["type"] == "revolute" for j in joints]
    qu = ["rad" if r else "m" for r in rev]
    tu = ["N.m" if r else "N" for r in rev]
    t.add("g", "g", "parameter", "m/s2", "gravitational acceleration along world z (NED, down)", env["gravity"])
    t.add("rho", "rho", "parameter", "kg/m3", "fluid density", env["fluid_density"])
    for l, j in enumerate(joints, 1):
        dh = j.get("dh", {})
        for key, unit in (("alpha", "rad"), ("a", "m"), ("theta", "rad"), ("d", "m")):
            t.add(f"{key}_{l}", f"{key}_{l}", "parameter", unit,
                  f"modified DH {key} of joint {l} (eq. 19; the joint variable adds to theta or d)",
                  float(dh.get(key, 0.0)))
        t.add(f"tau_max_{l}", f"tau_max_{l}", "parameter", tu[l - 1],
              f"effort limit of joint {l} ({j['type']}; {NO_LIMIT:g} or more: none) for controllers",
              j.get("effort_limit", NO_LIMIT))
        for name, unit, desc, val in joint_hardware_params(l, j):
            t.add(name, name, "parameter", unit, desc, val)
        for name, unit, desc, val in body_params(str(l), j["link"]):
            t.add(name, name, "parameter", unit, f"link {l}: {desc}", val)
    t.add("r_ee", ["r_ee_1", "r_ee_2", "r_ee_3"], "parameter", "m", "end effector in the last link frame",
          list(arm["end_effector"]))
    x0 = d["x0"]
    t.add("q0", [f"q0_{l}" for l in range(1, L + 1)], "parameter", qu, "initial joint position",
          list(x0["q"]))
    t.add("qd0", [f"qd0_{l}" for l in range(1, L + 1)], "parameter", [u + "/s" for u in qu], "initial joint rate",
          list(x0["qd"]))
    t.add("n_substeps", "n_substeps", "parameter", "1", "RK4 steps per communication step", d["n_substeps"],
          type="Integer")
    # ---- inputs
    t.add("vA", [f"vA_{i}" for i in range(1, 7)], "input", TWIST,
          "twist of the attachment frame A in A axes [omega (rad/s); v (m/s)]", kind="twist", frame="attachment")
    t.add("aA", [f"aA_{i}" for i in range(1, 7)], "input", SPATIAL_ACC,
          "spatial acceleration of A in A axes [rad/s2; m/s2]", kind="spatial_acceleration", frame="attachment")
    t.add("QA", [f"QA_{i}" for i in range(1, 5)], "input", "1", "attitude of A, quaternion (w, x, y, z), A to world",
          [1, 0, 0, 0], kind="attitude", frame="attachment")
    t.add("pA", [f"pA_{i}" for i in range(1, 4)], "input", "m", "origin of A in the world",
          kind="position", frame="attachment")
    t.add("tau", [f"tau_{l}" for l in range(1, L + 1)], "input", tu, "joint torque (revolute) or force (prismatic)",
          kind="joint_effort", frame="none")
    t.add("f_ee", [f"f_ee_{i}" for i in range(1, 7)], "input", WRENCH,
          "wrench the end effector exerts on the environment [n (N.m); f (N)], last-link axes (paper's f_ee, n_ee)",
          kind="wrench", frame="end_effector")
    body_flow_inputs(t, L, env)
    t.add("vA_rate", [f"vA_{i}_rate" for i in range(1, 7)], "input", per_second(TWIST), "time rate of vA_* over the coming step",
          kind="twist_rate", frame="attachment")
    t.add("aA_rate", [f"aA_{i}_rate" for i in range(1, 7)], "input", per_second(SPATIAL_ACC), "time rate of aA_* over the coming step",
          kind="spatial_acceleration_rate", frame="attachment")
    t.add("QA_rate", [f"QA_{i}_rate" for i in range(1, 5)], "input", "1/s", "time rate of QA_* over the coming step",
          kind="attitude_rate", frame="attachment")
    ports = d.get("ports") or []
    port_inputs(t, ports)
    Ma_deps = tuple(t.group_names(*[f"MaC{p}" for p in range(1, len(ports) + 1)]))
    b_deps = tuple(t.group_names("vA", "QA", "tau", "f_ee", *FLOW_GROUPS(L))) + tuple(
        t.group_names(*[g for p in range(1, len(ports) + 1) for g in (f"MaC{p}", f"bC{p}")]))
    all_deps = b_deps + tuple(t.names("aA"))
    # ---- outputs
    t.add("q", [f"q_{l}" for l in range(1, L + 1)], "output", qu, "joint position", list(x0["q"]),
          depends_on=(), kind="joint_position", frame="none")
    t.add("qd", [f"qd_{l}" for l in range(1, L + 1)], "output", [u + "/s" for u in qu], "joint rate", list(x0["qd"]),
          depends_on=(), kind="joint_velocity", frame="none")
    t.add("qdd", [f"qdd_{l}" for l in range(1, L + 1)], "output", [u + "/s2" for u in qu], "joint acceleration",
          depends_on=all_deps, kind="joint_acceleration", frame="none")
    t.add("Ma", [f"Ma_{ij}" for ij in SYM6], "output", MA6,
          "articulated inertia M_a at A, A axes (upper triangle; kg, kg.m, kg.m2 blocks)", depends_on=Ma_deps,
          kind="articulated_inertia", frame="attachment")
    t.add("b", [f"b_{i}" for i in range(1, 7)], "output", WRENCH,
          "bias wrench at A: the base exerts M_a aA + b on the arm [n (N.m); f (N)]", depends_on=b_deps,
          kind="wrench", frame="attachment")
    t.add("w", [f"w_{i}" for i in range(1, 7)], "output", WRENCH,
          "reaction wrench of the arm on the vehicle at A, A axes [n (N.m); f (N)] (eq. 32)", depends_on=all_deps,
          kind="wrench", frame="attachment")
    t.add("p_ee", ["p_ee_1", "p_ee_2", "p_ee_3"], "output", "m", "end-effector position, world NED",
          depends_on=tuple(t.group_names("pA", "QA")), kind="position", frame="end_effector")
    t.add("Q_ee", [f"Q_ee_{i}" for i in range(1, 5)], "output", "1",
          "end-effector (last link) attitude quaternion (w, x, y, z)", [1, 0, 0, 0], depends_on=tuple(t.names("QA")),
          kind="attitude", frame="end_effector")
    for l in range(1, L + 1):
        t.add(f"p_b{l}", [f"p_b_{l}_{i}" for i in (1, 2, 3)], "output", "m",
              f"centre of buoyancy of link {l}, world NED: where its fluid inputs v_f_{l}_*, a_f_{l}_* are meant",
              depends_on=tuple(t.group_names("pA", "QA")), kind="position", frame="body")
    for l in range(1, L + 1):
        t.add(f"F{l}", [f"F_{l}_{i}" for i in range(1, 7)], "output", WRENCH,
              f"wrench through joint {l} on link {l} [n (N.m); f (N)], link axes (eq. 30)", depends_on=all_deps,
              kind="wrench", frame="link")
    port_outputs(t, ports, all_deps)
    contact_table(t, d)
    return t


def has_contact(d: dict) -> bool:
    """Whether the unit has the seabed (the scenario's, ``d["seabed"]``) and contact spheres on its links."""
    return d.get("seabed") is not None and bool(d["arm"].get("contacts"))


def contact_table(t: Table, d: dict) -> None:
    """The seabed's contact on the links (uvmms_environment.link_contact): the bottom's and
    the contact's parameters, each sphere's centre and radius (its link is structural, in
    the description), and each sphere's normal force and slip (monitors)."""
    if not has_contact(d):
        return
    seabed_params(t, d["seabed"], "seabed_")
    cs = d["arm"]["contacts"]
    for i, c in enumerate(cs, 1):
        t.add(f"contact{i}", [f"contact_{i}_{k}" for k in (1, 2, 3)], "parameter", "m",
              f"centre of contact sphere {i}, frame of link {c['link']}", list(c["position"]))
        t.add(f"contact_radius{i}", f"contact_radius_{i}", "parameter", "m",
              f"radius of contact sphere {i} on link {c['link']} (0: a point)", float(c["radius"]))
    deps = tuple(t.group_names("vA", "QA", "pA"))
    n = len(cs)
    t.add("f_n", [f"f_n_{i}" for i in range(1, n + 1)], "output", "N",
          "seabed normal force on each contact sphere (held over the step)", depends_on=deps)
    t.add("slip", [f"slip_{i}" for i in range(1, n + 1)], "output", "m/s",
          "slip speed of each contact sphere in touch with the seabed", depends_on=deps)


def FLOW_GROUPS(L: int) -> tuple[str, ...]:
    """The per-link fluid input groups: v_f1 .. v_fL, then a_f1 .. a_fL (consecutive in the buffer)."""
    return tuple(f"v_f{l}" for l in range(1, L + 1)) + tuple(f"a_f{l}" for l in range(1, L + 1))


def body_flow_inputs(t: Table, L: int, env: dict) -> None:
    """The fluid at each link's CoB (its output p_b_<l>_*), world frame: v_f_<l>_1..3
    (m/s) and a_f_<l>_1..3 (m/s2), linear over a step (v_f + a_f s); start values the
    system file's uniform current (docs/hydrodynamics.md, "Fluid acceleration")."""
    for l in range(1, L + 1):
        t.add(f"v_f{l}", [f"v_f_{l}_{i}" for i in (1, 2, 3)], "input", "m/s",
              f"fluid velocity at the CoB of link {l}, world frame", list(env["fluid_velocity"]),
              kind="linear_velocity", frame="world")
    for l in range(1, L + 1):
        t.add(f"a_f{l}", [f"a_f_{l}_{i}" for i in (1, 2, 3)], "input", "m/s2",
              f"fluid acceleration at the CoB of link {l}, world frame "
              f"(also the rate of v_f_{l}_* over the coming step)",
              list(env["fluid_acceleration"]), kind="linear_acceleration", frame="world")


def port_inputs(t: Table, ports: list[dict]) -> None:
    """Port p at a frame C of a link: C's pose on the link (parameters) and the child's
    articulated inertia and bias wrench at C (inputs, with their rates)."""
    for p, port in enumerate(ports, 1):
        t.add(f"r_C{p}", [f"r_C{p}_{i}" for i in (1, 2, 3)], "parameter", "m",
              f"origin of port frame C{p} in the frame of link {port['link']}", list(port["position"]))
        t.add(f"rpy_C{p}", [f"rpy_C{p}_{i}" for i in (1, 2, 3)], "parameter", "rad",
              f"axes of port frame C{p}: roll, pitch, yaw relative to link {port['link']}", list(port["rpy"]))
    for p in range(1, len(ports) + 1):
        t.add(f"MaC{p}", [f"MaC_{p}_{ij}" for ij in SYM6], "input", MA6,
              f"articulated inertia M_a of the child at port C{p}, C{p} axes (upper triangle)",
              kind="articulated_inertia", frame="attachment")
        t.add(f"bC{p}", [f"bC_{p}_{i}" for i in range(1, 7)], "input", WRENCH,
              f"bias wrench b of the child at C{p}: this unit exerts M_a aC + b on it [n (N.m); f (N)]",
              kind="wrench", frame="attachment")
    for p in range(1, len(ports) + 1):
        t.add(f"MaC{p}_rate", [f"MaC_{p}_{ij}_rate" for ij in SYM6], "input", per_second(MA6),
              f"time rate of MaC_{p}_* over the coming step (0: held)",
              kind="articulated_inertia_rate", frame="attachment")
        t.add(f"bC{p}_rate", [f"bC_{p}_{i}_rate" for i in range(1, 7)], "input", per_second(WRENCH),
              f"time rate of bC_{p}_* over the coming step (0: held)", kind="wrench_rate", frame="attachment")


def port_outputs(t: Table, ports: list[dict], acc_deps: tuple) -> None:
    """The motion of every port frame C, sent down to the child hanging there."""
    for p in range(1, len(ports) + 1):
        t.add(f"vC{p}", [f"vC_{p}_{i}" for i in range(1, 7)], "output", TWIST,
              f"twist of port frame C{p} in its axes [rad/s; m/s]", depends_on=tuple(t.names("vA")),
              kind="twist", frame="attachment")
        t.add(f"aC{p}", [f"aC_{p}_{i}" for i in range(1, 7)], "output", SPATIAL_ACC,
              f"spatial acceleration of C{p} in its axes [rad/s2; m/s2]", depends_on=acc_deps,
              kind="spatial_acceleration", frame="attachment")
        t.add(f"QC{p}", [f"QC_{p}_{i}" for i in range(1, 5)], "output", "1",
              f"attitude of C{p}, quaternion (w, x, y, z), C{p} to world", [1, 0, 0, 0],
              depends_on=tuple(t.names("QA")), kind="attitude", frame="attachment")
        t.add(f"pC{p}", [f"pC_{p}_{i}" for i in range(1, 4)], "output", "m", f"origin of C{p} in the world",
              depends_on=tuple(t.group_names("pA", "QA")), kind="position", frame="attachment")


class ManipulatorSlave(PlantSlave):
    """UVMMS manipulator (intermediate approach): a serial arm on a moving base; sends its
    articulated inertia and bias wrench up to the vehicle, and every joint wrench out."""

    STATE_OUTPUTS = True
    STATE_GROUPS = ("q", "qd")  # (M_a of an arm without ports depends on no input either, but needs the evaluation)
    PARTIAL_GROUPS = ("aA", "vA_rate", "aA_rate", "QA_rate")  # M_a and b do not depend on aA; rates on nothing

    @classmethod
    def table(cls, defaults):
        return manipulator_table(defaults)

    @property
    def MONITOR_GROUPS(self):
        L = len(self.DEFAULTS["arm"]["joints"])
        return ("p_ee", "Q_ee") + tuple(f"F{l}" for l in range(1, L + 1)) + tuple(f"p_b{l}" for l in range(1, L + 1)) \
            + (("f_n", "slip") if has_contact(self.DEFAULTS) else ())

    def initialize(self):
        d = self.DEFAULTS
        p = {v.name: float(self.r[i]) for i, v in enumerate(self.tab.reals()) if v.causality == "parameter"}
        L = len(d["arm"]["joints"])
        joints, fieldmap = [], {"environment.gravity": "g", "environment.fluid_density": "rho"}
        for l in range(1, L + 1):
            body, names = body_from_params(str(l), p)
            jt = 0 if d["arm"]["joints"][l - 1]["type"] == "revolute" else 1  # structural: fixed at build
            lim = p[f"tau_max_{l}"]
            joint = {"type": ("revolute", "prismatic")[jt], "link": body,
                     "dh": {k: p[f"{k}_{l}"] for k in ("alpha", "a", "theta", "d")}}
            if np.isfinite(lim) and lim < NO_LIMIT:
                joint["effort_limit"] = lim
            hw, hw_names = joint_hardware_from_params(l, p)
            joint.update(hw)
            joints.append(joint)
            fieldmap.update({f"manipulators[0].joints[{l - 1}].{k}": v for k, v in hw_names.items()})
            fieldmap.update({f"manipulators[0].joints[{l - 1}].link.{k}": v for k, v in names.items()})
            fieldmap.update({f"manipulators[0].joints[{l - 1}].dh.{k}": f"{k}_{l}" for k in ("alpha", "a", "theta", "d")})
            fieldmap[f"manipulators[0].joints[{l - 1}].effort_limit"] = f"tau_max_{l}"
        fieldmap["manipulators[0].end_effector"] = "r_ee_*"
        system = {"format": "uvmms-system/1", "name": self.instance_name,
                  "environment": {"gravity": p["g"], "fluid_density": p["rho"]},
                  "vehicle": {"body": _DUMMY_VEHICLE},
                  "manipulators": [{"name": d["arm"].get("name", "arm"), "joints": joints,
                                    "end_effector": [p[f"r_ee_{i}"] for i in (1, 2, 3)]}]}
        spec = parse_with_fmi_names(system, fieldmap, f"{self.instance_name} parameters")
        if self.ints["n_substeps"] < 1:
            raise UnitError(f"parameter n_substeps: expected >= 1, got {self.ints['n_substeps']}")
        x0 = np.concatenate([self.g("q0"), self.g("qd0")])
        ports = [(int(pt["link"]), self.g(f"r_C{p}").copy(), self.g(f"rpy_C{p}").copy())
                 for p, pt in enumerate(d.get("ports") or [], 1)]
        self.unit = u = ArmUnit(spec, 0, x0, n_substeps=self.ints["n_substeps"], ports=ports)
        # the unit's base inputs are views of this FMU's buffer: loading them costs nothing
        for name in ("vA", "aA", "QA", "pA", "tau", "f_ee", "vA_rate", "aA_rate", "QA_rate"):
            setattr(u, name, self.g(name))
        grp = self.tab.groups  # the per-link fluid inputs: (L,3) views of consecutive groups
        for name in ("v_f", "a_f"):
            lo, hi = grp[f"{name}1"].start, grp[f"{name}{L}"].stop
            if hi - lo != 3 * L:
                raise UnitError(f"internal: the {name}_<l>_* inputs are not consecutive in the variable table")
            setattr(u, name, self.r[lo:hi].reshape(L, 3))
        self._pb_idx = np.array([np.arange(grp[f"p_b{l}"].start, grp[f"p_b{l}"].stop) for l in range(1, L + 1)],
                                dtype=np.intp).reshape(L, 3)
        self._F_idx = np.array([np.arange(self.tab.groups[f"F{l}"].start, self.tab.groups[f"F{l}"].stop)
                                for l in range(1, L + 1)], dtype=np.intp).reshape(L, 6)
        P = len(ports)
        self._maC_idx = np.array([self._sym_idx(f"MaC{p}") for p in range(1, P + 1)], dtype=np.intp).reshape(P, 6, 6)
        self._maC_rate_idx = np.array([self._sym_idx(f"MaC{p}_rate") for p in range(1, P + 1)],
                                      dtype=np.intp).reshape(P, 6, 6)
        grp = self.tab.groups
        self._bC_idx = np.array([np.arange(grp[f"bC{p}"].start, grp[f"bC{p}"].stop) for p in range(1, P + 1)],
                                dtype=np.intp).reshape(P, 6)
        self._bC_rate_idx = np.array([np.arange(grp[f"bC{p}_rate"].start, grp[f"bC{p}_rate"].stop)
                                      for p in range(1, P + 1)], dtype=np.intp).reshape(P, 6)
        grp = self.tab.groups
        lo, hi = grp["q"].start, grp["w"].stop  # q, qd, qdd, Ma, b, w: consecutive, as arm_io writes them
        if hi - lo != 3 * L + len(SYM6) + 12 or [grp[g].start for g in ("qd", "qdd", "Ma", "b", "w")] != \
                [lo + L, lo + 2 * L, lo + 3 * L, lo + 3 * L + len(SYM6), lo + 3 * L + len(SYM6) + 6]:
            raise UnitError("internal: the plant outputs q .. w are not consecutive in the variable table")
        self._io = self.r[lo:hi]  # a view: the compiled evaluation writes the outputs in place
        self._Q_ee = self.g("Q_ee")  # (4,) view the compiled rot_to_quat_into writes
        u.bind_outputs(self._io, _IU, _JU)
        if has_contact(d):
            u.set_contact(self._link_contact(d))
        self._load_inputs(rates=False)  # a bad input is reported now

    def _link_contact(self, d: dict) -> LinkContact:
        bed, cm = seabed_from_params(self.g, d["seabed"], "seabed_")
        cs = d["arm"]["contacts"]
        pts = np.array([self.g(f"contact{i}") for i in range(1, len(cs) + 1)], float).reshape(-1, 3)
        rad = np.array([self.g(f"contact_radius{i}")[0] for i in range(1, len(cs) + 1)], float)
        for i in range(len(cs)):
            if not (np.all(np.isfinite(pts[i])) and np.isfinite(rad[i]) and rad[i] >= 0):
                raise UnitError(f"parameter contact_{i + 1}_* / contact_radius_{i + 1}: expected finite numbers "
                                f"and a radius >= 0 (m), got {pts[i].tolist()}, {rad[i]!r}")
        return LinkContact(bed, cm, [self.unit.lo + int(c["link"]) - 1 for c in cs], pts, rad)

    def step(self, t, dt):
        self._load_inputs(rates=True)
        self.unit.update_contact()  # the links' contact wrench at the step's start, held over it
        self.unit.step(dt)

    def _sym_idx(self, group: str) -> np.ndarray:
        """(6,6) buffer indices of a symmetric matrix given by its 21 upper-triangle inputs."""
        base = self.tab.groups[group].start
        M = np.zeros((6, 6), dtype=np.intp)
        M[_IU, _JU] = M[_JU, _IU] = base + np.arange(len(SYM6))
        return M

    def _load_inputs(self, rates: bool):
        """The base inputs are views of the buffer (initialize): only checked here; the
        ports' (M_a, b) are gathered from their upper-triangle inputs."""
        u = self.unit
        if not float(u.QA @ u.QA) > 0.25:
            raise UnitError(bad_quaternion("QA", u.QA, "the attitude of the attachment frame A",
                                           "the vehicle's (or the parent link's) QA<k>_* output"))
        if u.P:
            u.Ma_c[:], u.b_c[:] = self.r[self._maC_idx], self.r[self._bC_idx]
            if rates:
                u.Ma_c_rate[:], u.b_c_rate[:] = self.r[self._maC_rate_idx], self.r[self._bC_rate_idx]

    def compute_outputs(self):
        u = self.unit
        if u.P:
            self._load_inputs(rates=False)
        if u.contact is not None and float(u.QA @ u.QA) > 0.25:
            u.update_contact()
        status = u.evaluate_bound()  # q, qd, qdd, Ma, b, w written in place (self._io)
        if status == ARM_BAD_QA:
            raise UnitError(bad_quaternion("QA", u.QA, "the attitude of the attachment frame A",
                                           "the vehicle's (or the parent link's) QA<k>_* output"))
        if status != ARM_OK:
            raise UnitError("joint acceleration is not finite (diverging coupling?)")
        if u.P:
            vC, aC, QC, pC = u.port_motion()
            for p in range(u.P):
                self.g(f"vC{p + 1}")[:], self.g(f"aC{p + 1}")[:] = vC[p], aC[p]
                self.g(f"QC{p + 1}")[:], self.g(f"pC{p + 1}")[:] = QC[p], pC[p]

    def compute_state_outputs(self):
        """q and qd (the first 2L of the plant outputs) from the state."""
        x = self.unit.x
        self._io[:x.size] = x

    def compute_outputs_partial(self):
        """After a change of aA alone: the forward pass (qdd, w, joint wrenches); M_a, b stand."""
        u = self.unit  # its aA is a view of the buffer
        if u.P:  # the ports' motion outputs depend on aA too: the whole evaluation
            self.compute_outputs()
            return
        if not u.forward_bound():
            raise UnitError("joint acceleration is not finite (diverging coupling?)")

    def compute_monitors(self):
        u = self.unit
        p_ee, R_ee = u.end_effector()
        self.g("p_ee")[:] = p_ee
        rot_to_quat_into(R_ee, self._Q_ee)  # spatial.rot_to_quat's bits, compiled (in Python about half of this call)
        self.r[self._F_idx] = u.data.f[u.lo:u.hi]  # (L, 6) joint wrenches (ArmUnit.joint_wrenches without its copy)
        self.r[self._pb_idx] = u.cob_positions()  # (L, 3)
        if u.contact is not None:
            self.g("f_n")[:], self.g("slip")[:] = u.contact.fn, u.contact.slip


class LinkSlave(ManipulatorSlave):
    """UVMMS link (refined approach): one link with its joint and hydrodynamics on a moving
    parent frame; sends its articulated inertia and bias wrench up, the motion of its port
    frame down to the next link, whose (M_a, b) it folds into its own; F_1 is the joint
    wrench exchanged with the parent."""
