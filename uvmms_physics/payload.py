"""A payload or tool: one rigid body with its hydrodynamics, carried at a port frame C of
an arm (its end effector) and released at a stated time or on an input, after which it
is a free 6-DOF body. The same kernels as the vehicle: ``unit_kernels.body_bias`` for
the fluid and restoring wrench and the velocity product, ``VehicleUnit`` (no ports) for
the free motion.

Carried (frame C = the payload's body frame): it has the port's motion, and the parent
must exert w_C = I a_C + b on it, I = I_RB + M_A (wet) and b = v x* (I_vp v) - f_ext:
the port interface's (M_a, b) = (I, b).

Momentum bookkeeping.
  Release: no impulse; the payload leaves with the port's twist, pose and the momentum
  I v_C it had (velocities are continuous; the arm's acceleration jumps as its load
  vanishes).
  Pick-up (attach at t1, inelastic): the payload takes the port's twist at once; its
  momentum changes by J = I (v_C - v_p) (``impulse``, at C, C axes). An exact impulsive
  model would take -J from the arm and the vehicle (their velocities would jump too);
  here their velocities are left as they are, so a pick-up conserves momentum only when
  the payload is picked up at rest relative to the port (J = 0). ``impulse`` says by how
  much a given pick-up departs from that.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from . import spatial, unit_kernels
from .hydro import fossen_at_origin, to_spatial_order
from .layout import SL_NU, SL_P, SL_Q, X_VEHICLE, sl_q, sl_qd
from .system_file import BodySpec, FossenHydro, SystemSpec, VehicleSpec, parse_system
from .units import VehicleUnit

CARRIED, FREE, HELD = 1, 0, 2  # HELD: in a fixture on the vehicle (its port F), before a pick-up


def payload_body(d: dict, source: str = "payload") -> BodySpec:
    """A payload's body from a system-file body mapping (mass, inertia, center_of_gravity,
    volume, and a ``shape`` or the paper's coefficients), validated like a link's."""
    sysd = {"format": "uvmms-system/1", "name": source, "environment": {"gravity": 9.81, "fluid_density": 1000.0},
            "vehicle": {"body": d}}
    return parse_system(sysd, source).vehicle.body


class PayloadUnit:
    """Payload at a port; state x = [p (3), Q (4), nu (6)] of its frame (world, body axes).

    Inputs: the port's motion vA, aA (C axes), QA, pA (like an arm's base), ``release``
    (True: released at the next step); the vehicle fixture's port F motion vF, aF, QF, pF
    (``fixture="vehicle"``). Outputs: Ma, b at C (zero unless carried), MaF, bF at F (zero
    unless held by the vehicle fixture), x."""

    def __init__(self, spec: SystemSpec, body: BodySpec, *, carried: bool = True, release_time: float = math.inf,
                 attach_time: float = math.inf, n_substeps: int = 1, x0=None, fixed: bool = False,
                 held: bool = False, contact=None):
        """``x0``: the free body's initial state [p, Q, nu] (a payload free from the start,
        to be picked up at ``attach_time``); default at the origin, at rest. ``fixed``: not
        carried, it is held where x0 puts it (a fixture in the world), at rest. ``held``:
        not carried, it is held in a fixture on the vehicle: its frame is the vehicle's
        port F (inputs vF, aF, QF, pF), to which it sends (MaF, bF) = (I, b), as it sends
        (Ma, b) to the jaw's port C while carried. ``contact``: the seabed's contact on
        the free body, contact(x) -> wrench (6,) at its origin, body axes (e.g.
        ``uvmms_environment.payload_contact.PayloadContact``), sampled at the step's start
        and held over it; None: no seabed."""
        veh = VehicleSpec(body=body, fixed=False, thruster_matrix=np.zeros((6, 0)), thruster_min=np.zeros(0),
                          thruster_max=np.zeros(0))
        self.free_body = VehicleUnit(dataclasses.replace(spec, vehicle=veh, arms=()), x0, ports=[],
                                     n_substeps=n_substeps)
        self.model = self.free_body.model
        self.P = 0  # no ports of its own: a leaf of the port tree
        self.mode = CARRIED if carried else HELD if held else FREE
        self.fixed = bool(fixed)
        if self.fixed:
            self.free_body.x[SL_NU] = 0.0
        self.release_time, self.attach_time = float(release_time), float(attach_time)
        self.t = 0.0
        self.release = False
        self.t_released = -math.inf  # the last release: a pick-up stated before it is not repeated
        self.vA, self.aA = np.zeros(6), np.zeros(6)
        self.QA, self.pA = np.array([1.0, 0, 0, 0]), np.zeros(3)
        self.vA_rate, self.aA_rate, self.QA_rate = np.zeros(6), np.zeros(6), np.zeros(4)  # unused: no state carried
        self.v_f, self.a_f = self.model.fluid_velocity.copy(), self.model.fluid_acceleration.copy()
        self.Ma, self.b = np.zeros((6, 6)), np.zeros(6)
        self.vF, self.aF = np.zeros(6), np.zeros(6)  # the vehicle fixture's port F (mode HELD)
        self.QF, self.pF = np.array([1.0, 0, 0, 0]), np.zeros(3)
        self.MaF, self.bF = np.zeros((6, 6)), np.zeros(6)
        self.impulse = np.zeros(6)
        self.contact = contact
        self._R, self._fext = np.eye(3), np.zeros(6)

    @property
    def x(self) -> np.ndarray:
        return self.free_body.x

    @property
    def I(self) -> np.ndarray:
        """(6,6) spatial inertia the accelerations see (I_RB + M_A), body frame."""
        return self.model.I[0]

    def cob_position(self) -> np.ndarray:
        """(3,) m: the payload's CoB in the world (NED), p + R r_b (while carried: at the
        port's pose of the last evaluation): where its fluid inputs v_f, a_f are meant."""
        x = self.free_body.x
        return x[SL_P] + spatial.quat_to_rot(x[SL_Q] / np.linalg.norm(x[SL_Q])) @ self.model.r_b[0]

    def _follow_port(self) -> None:
        x = self.free_body.x
        if self.mode == HELD:
            x[SL_P], x[SL_Q], x[SL_NU] = self.pF, self.QF / np.linalg.norm(self.QF), self.vF
        else:
            x[SL_P], x[SL_Q], x[SL_NU] = self.pA, self.QA / np.linalg.norm(self.QA), self.vA

    def _port_load(self, Ma, b) -> None:
        """(Ma, b) = (I, b) of the body moving with the port it follows (C or F)."""
        self._follow_port()
        Ma[:] = self.I
        unit_kernels.body_bias_t(self.model.kernel, spatial.quat_to_rot(self.x[SL_Q]), self.x[SL_NU], np.zeros(6),
                                 self.v_f, self.a_f, self._fext, b)

    def evaluate(self) -> None:
        """Ma, b at the current inputs (carried), or the free body's nu_dot (free)."""
        self.MaF[:] = 0.0
        self.bF[:] = 0.0
        if self.mode == CARRIED:
            self._port_load(self.Ma, self.b)
        elif self.mode == HELD:
            self.Ma[:] = 0.0
            self.b[:] = 0.0
            self._port_load(self.MaF, self.bF)
        else:
            self.Ma[:] = 0.0
            self.b[:] = 0.0
            fb = self.free_body
            fb.v_f[:], fb.a_f[:] = self.v_f, self.a_f
            if self.contact is not None and not self.fixed:
                fb.w_thr[:] = self.contact(fb.x)
            fb.evaluate()

    def step(self, H: float) -> None:
        """Advance over H from self.t: a release (time reached or input) or an attachment
        due at the step's start takes effect there."""
        eps = 1e-9 * max(H, 1e-300)
        if self.mode == CARRIED and (self.release or self.t >= self.release_time - eps):
            self._follow_port()  # leaves with the port's pose and twist: no impulse
            self.mode, self.t_released, self.fixed = FREE, self.t, False
        elif (self.mode in (FREE, HELD) and self.t_released < self.attach_time - eps <= self.t
              and self.t < self.release_time - eps):
            self.impulse[:] = self.I @ (self.vA - self.x[SL_NU])  # inelastic: momentum change of the payload
            self.mode = CARRIED
        if self.mode == FREE and not self.fixed:
            fb = self.free_body
            fb.v_f[:], fb.a_f[:] = self.v_f, self.a_f
            if self.contact is not None:  # the seabed's wrench at the step's start, held (contact.py)
                fb.w_thr[:] = self.contact(fb.x)
            fb.step(H)
        elif self.mode in (CARRIED, HELD):
            self._follow_port()
        self.t += H

    def get_state(self) -> np.ndarray:
        return np.r_[self.x, self.mode, self.t, self.t_released, self.impulse]

    def set_state(self, s) -> None:
        n = X_VEHICLE  # [x (13), mode, t, t_released, impulse (6)], as get_state gives it
        self.x[:] = s[:n]
        self.mode, self.t = int(s[n]), float(s[n + 1])
        self.t_released, self.impulse[:] = float(s[n + 2]), s[n + 3:n + 9]


class MergeRefused(ValueError):
    """``merged_last_link`` / ``merged_vehicle`` cannot merge exactly: ``part`` is what
    causes it ("environment": the system's current; the only one left since each part's
    quadratic damping is kept about its own frame)."""

    def __init__(self, part: str, why: str):
        self.part, self.why = part, why
        super().__init__(f"merged_last_link: {part}: {why}")


def merged_last_link(spec: SystemSpec, arm: int, body: BodySpec, port) -> SystemSpec:
    """The system with ``body`` rigidly merged into the last link of ``arm`` at port frame
    ``port`` = (position, rpy) in that link's frame: the monolithic reference of a carried
    payload. The merged link is a Fossen body (I_RB, M_A and linear damping are 6x6 at the
    link origin and add exactly; gravity and buoyancy add as point forces). Each part's
    quadratic damping (a shape's drag) is kept about that part's own reference frame: the
    first one's frame becomes the merged body's (its M_A and D_l expressed there), the
    other's is one more term (``FossenHydro.extra_quadratic``); the sum of the two wrenches
    is the two parts' exactly. Exact for the paper's and Fossen's fluid models without a
    current (the paper's wet-inertia velocity product equals Fossen's -v x* (M_A v));
    raises MergeRefused naming the environment otherwise."""
    a = spec.arms[arm]
    merged = merged_body(spec, a.joints[-1].link, body, port)
    joints = a.joints[:-1] + (dataclasses.replace(a.joints[-1], link=merged),)
    arms = list(spec.arms)
    arms[arm] = dataclasses.replace(a, joints=joints)
    return dataclasses.replace(spec, arms=tuple(arms))


def merged_vehicle(spec: SystemSpec, body: BodySpec, frame) -> SystemSpec:
    """The system with ``body`` rigidly merged into the vehicle at ``frame`` = (position,
    rpy) in the vehicle's frame (a payload held in a fixture on the vehicle): the
    monolithic reference before its pick-up. As ``merged_last_link``; MergeRefused's part
    "link" is then the vehicle's body."""
    merged = merged_body(spec, spec.vehicle.body, body, frame)
    return dataclasses.replace(spec, vehicle=dataclasses.replace(spec.vehicle, body=merged))


def merged_body(spec: SystemSpec, link: BodySpec, body: BodySpec, port) -> BodySpec:
    """``link`` (the last link, or the vehicle's body) with ``body`` rigidly attached at
    ``port`` = (position, rpy) in its frame, as one Fossen body (``merged_last_link``)."""
    T = spatial.homogeneous(spatial.rot_from_rpy(*port[1]), np.asarray(port[0], float))
    X = spatial.motion_transform(T)  # link -> C
    rho = spec.environment.fluid_density
    if np.any(spec.environment.fluid_velocity) or np.any(spec.environment.fluid_acceleration):
        raise MergeRefused("environment", "exact only without a current (fluid_velocity, fluid_acceleration 0)")
    parts = []  # (I_RB, M_A, D_l at own origin, mass, m_f, r_g, r_b, X to own frame)
    quad = []  # (part, d_q (spatial order, at its R), T_link_R): the parts with quadratic damping
    for part, b, Xb, Tb in (("link", link, np.eye(6), np.eye(4)), ("payload", body, X, T)):
        I_RB = spatial.spatial_inertia(b.mass, b.center_of_gravity, b.inertia)
        if b.hydrodynamics is None:
            M_A = spatial.spatial_inertia(rho * b.volume, b.center_of_gravity, b.added_inertia)
            Xg = spatial.motion_transform(spatial.homogeneous(np.eye(3), b.center_of_gravity))
            D = np.zeros((6, 6))
            D[:3, :3], D[3:, 3:] = b.angular_damping, b.linear_damping
            D_l = Xg.T @ D @ Xg
        else:
            M_A, D_l, _, d_q = fossen_at_origin(b.hydrodynamics)
            if np.any(d_q):  # about the part's own reference frame R: the merged body's R then
                h = b.hydrodynamics
                quad.append((part, d_q, Tb @ spatial.homogeneous(spatial.rot_from_rpy(*h.reference_rpy),
                                                                 np.asarray(h.reference_point, float))))
        parts.append((Xb.T @ I_RB @ Xb, Xb.T @ M_A @ Xb, Xb.T @ D_l @ Xb, b.mass, rho * b.volume,
                      Tb[:3, :3] @ b.center_of_gravity + Tb[:3, 3], Tb[:3, :3] @ b.center_of_buoyancy + Tb[:3, 3]))
    I_RB, M_A, D_l = (sum(p[i] for p in parts) for i in range(3))
    m = sum(p[3] for p in parts)
    mf = sum(p[4] for p in parts)
    r_g = sum(p[3] * p[5] for p in parts) / m
    r_b = sum(p[4] * p[6] for p in parts) / mf if mf > 0 else r_g
    C = spatial.skew(r_g)
    I_c = I_RB[:3, :3] - m * C @ C.T
    fossen_order = np.array([3, 4, 5, 0, 1, 2])  # spatial -> Fossen's [linear; angular]
    d_q, T_R = (np.zeros(6), np.eye(4)) if not quad else quad[0][1:]
    extra = tuple((np.asarray(d)[fossen_order], Tq[:3, 3].copy(), spatial.rpy_from_rot(Tq[:3, :3]))
                  for _, d, Tq in quad[1:])  # the other part's term about its own frame: the sum is exact
    Xi = np.linalg.inv(spatial.motion_transform(T_R))  # R -> link origin; M_A0 = X^T M_R X
    M_R, D_R = Xi.T @ M_A @ Xi, Xi.T @ D_l @ Xi
    hyd = FossenHydro(added_mass=0.5 * (M_R + M_R.T)[np.ix_(fossen_order, fossen_order)],
                      linear_damping=D_R[np.ix_(fossen_order, fossen_order)],
                      quadratic_damping=np.asarray(d_q)[fossen_order], reference_point=T_R[:3, 3].copy(),
                      reference_rpy=spatial.rpy_from_rot(T_R[:3, :3]), extra_quadratic=extra)
    assert np.allclose(fossen_at_origin(hyd)[0], 0.5 * (M_A + M_A.T), atol=1e-12 * max(1.0, np.abs(M_A).max()))
    return BodySpec(mass=m, inertia=0.5 * (I_c + I_c.T), center_of_gravity=r_g, volume=link.volume + body.volume,
                    center_of_buoyancy=r_b, added_inertia=np.zeros((3, 3)), linear_damping=np.zeros((3, 3)),
                    angular_damping=np.zeros((3, 3)), hydrodynamics=hyd)


def end_effector_frame(model, x, arm: int) -> np.ndarray:
    """[pC (3), QC (4), vC (6)] of arm ``arm``'s end-effector frame (last-link axes; twist
    in those axes) at the whole-system state x = [p, Q, nu, q, qd]: the port a payload is
    carried at (eqs. 15, 18, 22-24 via ``forward_kinematics``)."""
    from .dynamics import create_data, forward_kinematics

    d = create_data(model)
    nq = model.nq
    forward_kinematics(model, d, x[SL_P], x[SL_Q], x[SL_NU], x[sl_q(nq)], x[sl_qd(nq)])
    i = int(model.arm_hi[arm]) - 1
    r = model.r_ee[arm]
    X = spatial.motion_transform(spatial.homogeneous(np.eye(3), r))
    return np.r_[d.pw[i] + d.Rw[i] @ r, spatial.rot_to_quat(d.Rw[i]), X @ d.v[i]]


class PayloadSpecError(ValueError):
    def __init__(self, problems: list[tuple[str, str]]):
        self.problems = problems
        super().__init__("; ".join(f"{f}: {m}" for f, m in problems))


DEFAULT_TOLERANCE = (0.005, math.radians(5.0))  # m, rad: the jaw's grasp frame vs the payload's
FIXTURES = ("none", "world", "vehicle")  # before the pick-up: a free body, held fixed in the world, or held in a
# frame fixed to the vehicle (a tool holder: it loads the vehicle as a body at a vehicle port)


@dataclasses.dataclass(frozen=True)
class PayloadSpec:
    """A scenario's payload: ``body`` at the end effector of arm ``arm``: carried, the
    jaw's frame E (the end-effector frame, last-link axes) coincides with the payload's
    grasp frame G (``grasp`` = (position, rpy) of G in the payload's body frame; default
    its origin and axes). Carried from the start, or, with ``pickup_time`` t1, a free body
    (or one held by a world ``fixture``) from ``initial_state`` (what it does not give:
    the carried pose at the scenario's initial state, at rest) picked up (an inelastic
    impact, ``uvmms_physics.impulse``) at t1 if E is within ``tolerance`` = (m, rad) of G
    then, or (``pickup_after``) at the first communication point from t1 on where it is;
    otherwise not, said once (``strict``: an error). Released at ``release_time`` t2
    (inf: never) or when the unit output ``release_signal`` ("unit.variable",
    co-simulation only) exceeds 0.5, whichever comes first."""

    arm: int
    arm_name: str
    body: BodySpec
    body_dict: dict  # the system-file mapping (what the payload FMU carries)
    release_time: float = math.inf
    pickup_time: float = math.inf
    release_signal: tuple[str, str] | None = None  # (unit, output variable)
    initial_state: dict | None = None  # any of position (3,) m, rpy (3,) rad, twist (6,) body axes; before a pick-up
    grasp: tuple = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))  # G in the body frame: position (m), rpy (rad)
    tolerance: tuple = DEFAULT_TOLERANCE  # (position m, angle rad)
    pickup_after: bool = False  # True: the first point from pickup_time on within tolerance
    strict: bool = False  # a pick-up that does not happen is an error
    fixture: str = "none"  # before the pick-up: "none" (a free body), "world" (held where it starts) or
    # "vehicle" (held in the frame fixed to the vehicle where it starts: ``fixture_frame``)
    feedforward: bool = True  # the carrying arm's gravity feed-forward includes it while carried

    @property
    def carried_at_start(self) -> bool:
        return not math.isfinite(self.pickup_time)

    def port(self, model) -> tuple:
        """(link l, position, rpy) of the port frame C on the arm's last link: the
        payload's body frame while carried, T_C = T_E T_G^-1 (E: the end effector)."""
        a = model.spec.arms[self.arm]
        T_G = spatial.homogeneous(spatial.rot_from_rpy(*self.grasp[1]), np.asarray(self.grasp[0], float))
        T_E = spatial.homogeneous(np.eye(3), np.asarray(a.end_effector, float))
        T = T_E @ np.linalg.inv(T_G)
        return len(a.joints), T[:3, 3].copy(), spatial.rpy_from_rot(T[:3, :3])

    def grasp_offset(self, model, x, x_p) -> tuple[float, float]:
        """(distance m, angle rad) between the jaw's frame E at whole-system state x and the
        payload's grasp frame G at its state x_p = [p, Q, ...]."""
        from .impulse import port_pose

        a = model.spec.arms[self.arm]
        pE, RE, _ = port_pose(model, x, self.arm, (np.asarray(a.end_effector, float), np.zeros(3)))
        R_p = spatial.quat_to_rot(np.asarray(x_p[SL_Q]) / np.linalg.norm(x_p[SL_Q]))
        pG = x_p[SL_P] + R_p @ np.asarray(self.grasp[0], float)
        RG = R_p @ spatial.rot_from_rpy(*self.grasp[1])
        c = (np.trace(RE.T @ RG) - 1.0) / 2.0
        return float(np.linalg.norm(pE - pG)), float(math.acos(min(1.0, max(-1.0, c))))

    def within(self, dist: float, angle: float) -> bool:
        return dist <= self.tolerance[0] and angle <= self.tolerance[1]

    def fixture_frame(self, model, x0) -> tuple:
        """(position (3,) m, rpy (3,) rad) of the vehicle fixture's frame F in the vehicle's
        frame: where the payload's frame is at the whole-system initial state x0."""
        x = self.free_start(model, x0)
        R0 = spatial.quat_to_rot(x0[SL_Q] / np.linalg.norm(x0[SL_Q]))
        R = R0.T @ spatial.quat_to_rot(x[SL_Q])
        return R0.T @ (x[SL_P] - x0[SL_P]), spatial.rpy_from_rot(R)

    @staticmethod
    def held_state(x, frame) -> np.ndarray:
        """(13,) [p, Q, nu] of the payload held in the vehicle fixture at whole-system
        state x: the pose and twist (its own axes) of the fixture frame F, ``frame`` =
        (position, rpy) in the vehicle's frame (``fixture_frame``)."""
        pos, rpy = np.asarray(frame[0], float), frame[1]
        R0 = spatial.quat_to_rot(x[SL_Q] / np.linalg.norm(x[SL_Q]))
        RF = spatial.rot_from_rpy(*rpy)
        X = spatial.motion_transform(spatial.homogeneous(RF, np.asarray(pos, float)))  # vehicle -> F
        return np.r_[x[SL_P] + R0 @ pos, spatial.rot_to_quat(R0 @ RF), X @ x[SL_NU]]

    def free_start(self, model, x0) -> np.ndarray:
        """(13,) [p, Q, nu] of the payload free from the start (before its pick-up), at the
        whole-system initial state x0."""
        from .impulse import port_pose

        pC, RC, _ = port_pose(model, x0, self.arm, self.port(model)[1:])  # what is not given: there, at rest
        x = np.r_[pC, spatial.rot_to_quat(RC), np.zeros(6)]
        s = self.initial_state or {}
        if "position" in s:
            x[SL_P] = s["position"]
        if "rpy" in s:
            x[SL_Q] = spatial.quat_from_rpy(*s["rpy"])
        if "twist" in s:
            x[SL_NU] = s["twist"]
        return x


PAYLOAD_KEYS = ("arm", "body", "release_time", "pickup_time", "pickup", "grasp", "fixture", "release_signal",
                "initial_state", "feedforward")
PICKUP_KEYS = ("at", "after", "tolerance", "strict")


def _time(d, key, path, problems):
    t = d.get(key, math.inf)
    if not isinstance(t, (int, float)) or isinstance(t, bool) or not t > 0:
        problems.append((f"{path}.{key}", f"expected a time > 0 (s), got {t!r}"))
        return math.inf
    return float(t)


def _initial_state(d, path, problems) -> dict | None:
    if d is None:
        return None
    if not isinstance(d, dict) or set(d) - {"position", "rpy", "twist"}:
        problems.append((path, f"expected a mapping with position (3, m), rpy (3, rad), twist (6: "
                               f"[omega; v] body axes), got {d!r}"))
        return None
    out = {}
    for key, n in (("position", 3), ("rpy", 3), ("twist", 6)):
        if key not in d:
            continue
        v = d[key]
        try:
            a = np.asarray(v, float)
        except (TypeError, ValueError):
            a = None
        if a is None or a.shape != (n,) or not np.all(np.isfinite(a)):
            problems.append((f"{path}.{key}", f"expected {n} finite numbers, got {v!r}"))
            continue
        out[key] = a
    return out


def parse_payload(d, model, path: str = "payload") -> PayloadSpec:
    """A scenario's ``payload`` mapping: {arm: NAME, body: {...}, release_time: s,
    pickup_time: s, release_signal: "unit.variable", initial_state: {...}}."""
    problems = []
    if not isinstance(d, dict):
        raise PayloadSpecError([(path, f"expected a mapping with {', '.join(PAYLOAD_KEYS)}, got {d!r}")])
    extra = set(d) - set(PAYLOAD_KEYS)
    if extra:
        problems.append((path, f"unknown key(s) {sorted(extra)}; expected {', '.join(PAYLOAD_KEYS)}"))
    names = [a.name for a in model.spec.arms]
    arm = d.get("arm")
    if arm not in names:
        problems.append((f"{path}.arm", f"expected one of the system's arms {names}, got {arm!r}"))
    t2 = _time(d, "release_time", path, problems)
    t1 = _time(d, "pickup_time", path, problems)
    after, tol, strict = False, DEFAULT_TOLERANCE, False
    pk = d.get("pickup")
    if pk is not None:
        t1, after, tol, strict = _pickup(pk, d, f"{path}.pickup", problems)
    grasp = _pose(d.get("grasp"), f"{path}.grasp", problems)
    fixture = d.get("fixture", "none")
    if fixture not in FIXTURES:
        problems.append((f"{path}.fixture", f"expected one of {', '.join(FIXTURES)}, got {fixture!r}"))
        fixture = "none"
    if math.isfinite(t1) and not t1 < t2:
        problems.append((f"{path}.release_time", f"expected a time after pickup_time {t1:g} s, got {t2:g} s"))
    signal = d.get("release_signal")
    if signal is not None:
        parts = signal.split(".") if isinstance(signal, str) else []
        if len(parts) != 2 or not all(parts):
            problems.append((f"{path}.release_signal", f"expected 'unit.variable' (an output of a unit of the "
                                                       f"run; > 0.5 releases), got {signal!r}"))
            signal = None
        else:
            signal = tuple(parts)
    ff = d.get("feedforward", True)
    if not isinstance(ff, bool):
        problems.append((f"{path}.feedforward", f"expected true (the carrying arm's gravity feed-forward includes the "
                                                f"payload while carried) or false, got {ff!r}"))
        ff = True
    if fixture != "none" and not math.isfinite(t1):
        problems.append((f"{path}.fixture", "given, but the payload is carried from the start; expected a pickup "
                                            "with it"))
    init = d.get("initial_state")
    if init is not None and not math.isfinite(t1):
        problems.append((f"{path}.initial_state", "given, but the payload is carried from the start; "
                                                  "expected a pickup_time with it (the free payload's start)"))
    init = _initial_state(init, f"{path}.initial_state", problems)
    if fixture == "vehicle" and init and "twist" in init:
        problems.append((f"{path}.initial_state.twist", "given, but the payload is held in the vehicle fixture "
                                                        "until its pick-up (it moves with the vehicle); expected "
                                                        "position and rpy only"))
    body = None
    try:
        body = payload_body(d.get("body"), path)
    except Exception as exc:  # SystemFileError: name the payload's fields
        for f, msg in getattr(exc, "problems", [("body", str(exc))]):
            problems.append((f"{path}.body" + f.removeprefix("vehicle.body"), msg))
    if problems:
        raise PayloadSpecError(problems)
    return PayloadSpec(arm=names.index(arm), arm_name=arm, body=body, body_dict=d["body"], release_time=t2,
                       pickup_time=t1, release_signal=signal, initial_state=init, grasp=grasp, tolerance=tol,
                       pickup_after=after, strict=strict, fixture=fixture, feedforward=ff)


def missed_pickup_message(p: PayloadSpec, t: float, dist: float, angle: float) -> str:
    """The one line a run says when a pick-up does not happen (the jaw out of tolerance)."""
    return (f"payload: not picked up at t = {t:g} s: the jaw ({p.arm_name}'s end effector) is {dist:.4g} m and "
            f"{math.degrees(angle):.3g} deg from the payload's grasp frame (tolerance {p.tolerance[0]:g} m, "
            f"{math.degrees(p.tolerance[1]):g} deg)" + (" (the closest it came from pickup.after on)"
                                                         if p.pickup_after else ""))


def _pose(d, path, problems) -> tuple:
    """A frame {position (3) m, rpy (3) rad} (absent parts zero)."""
    if d is None:
        return ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    s = _initial_state(d, path, problems) if isinstance(d, dict) and "twist" not in d else None
    if s is None:
        if not any(f == path or f.startswith(path + ".") for f, _ in problems):
            problems.append((path, f"expected a mapping with position (3, m) and rpy (3, rad), got {d!r}"))
        return ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    return (tuple(s.get("position", np.zeros(3)).tolist()), tuple(s.get("rpy", np.zeros(3)).tolist()))


def _pickup(pk, d, path, problems):
    """``pickup: {at: s | after: s, tolerance: {position: m, angle: rad}, strict: bool}``:
    (t1, after, (position, angle) tolerance, strict)."""
    timed = ("at" in pk or "after" in pk) if isinstance(pk, dict) else False
    if not isinstance(pk, dict) or set(pk) - set(PICKUP_KEYS) or ("at" in pk and "after" in pk) \
            or (not timed and "pickup_time" not in d):
        problems.append((path, f"expected a mapping with one of at / after (s; or a pickup_time beside it) and "
                               f"optional tolerance {{position: m, angle: rad}} and strict (true: a pick-up that "
                               f"does not happen is an error), got {pk!r}"))
        return math.inf, False, DEFAULT_TOLERANCE, False
    if "pickup_time" in d and timed:
        problems.append((path, "at / after given with pickup_time; expected one of them"))
    key = "at" if "at" in pk else "after"
    t1 = _time(pk, key, path, problems) if timed else _time(d, "pickup_time", "payload", [])
    tol = list(DEFAULT_TOLERANCE)
    tv = pk.get("tolerance", {})
    if not isinstance(tv, dict) or set(tv) - {"position", "angle"}:
        problems.append((f"{path}.tolerance", f"expected a mapping with position (m) and angle (rad), got {tv!r}"))
        tv = {}
    for i, k in enumerate(("position", "angle")):
        if k in tv:
            v = tv[k]
            if not isinstance(v, (int, float)) or isinstance(v, bool) or not v >= 0 or not math.isfinite(v):
                problems.append((f"{path}.tolerance.{k}", f"expected a finite number >= 0 ({'m' if i == 0 else 'rad'}), "
                                                          f"got {v!r}"))
            else:
                tol[i] = float(v)
    strict = pk.get("strict", False)
    if not isinstance(strict, bool):
        problems.append((f"{path}.strict", f"expected true or false, got {strict!r}"))
        strict = False
    return t1, key == "after", tuple(tol), strict
