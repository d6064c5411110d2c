"""Model (built once from a system file, never changed) and Data (per-evaluation workspace).

Body 0 is the vehicle; bodies 1.. are the links, arm after arm (arm k owns bodies
``arm_lo[k] .. arm_hi[k]-1``), each link with one joint, so joint ``j`` moves body ``j+1``
and ``q`` is the arms' joint vectors concatenated. Every arm hangs from an attachment
frame A_k fixed on the vehicle; link 1's joint transform is relative to A_k.

Each body has the paper's fluid model (``hydrodynamics`` None: wet inertia with rho V at
the CoG and I_a, damping at the CoG) or Fossen's (a ``FossenHydro``: I_RB + M_A, see
``hydro``). ``Model.kernel`` and ``Data.kernel`` are what the compiled kernels receive:
``layout.KModel`` / ``KData`` packed into buffers of which the arrays here are views.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import hydro, spatial
from .layout import HYDRO_FOSSEN, HYDRO_PAPER, JH_ARM, KData, KModel, pack_data, pack_model
from .system_file import BodySpec, SystemSpec

REVOLUTE, PRISMATIC = 0, 1


def _wet_inertia(body: BodySpec, rho: float) -> np.ndarray:
    """Rigid-body plus added inertia (notes: m_f at the CoG and I_a act as inertia)."""
    m_f = rho * body.volume
    return spatial.spatial_inertia(body.mass + m_f, body.center_of_gravity, body.inertia + body.added_inertia)


class _BodyFluid:
    """Per-body arrays of the fluid model: I, I_vp, hydro flag and the Fossen matrices."""

    def __init__(self, bodies, rho):
        nb = len(bodies)
        P = max([1] + [1 + len(b.hydrodynamics.extra_quadratic) for b in bodies if b.hydrodynamics is not None])
        self.I, self.I_vp = np.zeros((nb, 6, 6)), np.zeros((nb, 6, 6))
        self.hydro = np.full(nb, HYDRO_PAPER, dtype=np.int64)
        self.M_A, self.D_l, self.d_q = np.zeros((nb, 6, 6)), np.zeros((nb, 6, 6)), np.zeros((nb, 6 * P))
        self.X_R = np.tile(np.eye(6), (nb, P, 1))  # P quadratic damping terms per body (hydro.quadratic_parts)
        for i, b in enumerate(bodies):
            if b.hydrodynamics is None:
                self.I[i] = self.I_vp[i] = _wet_inertia(b, rho)
                continue
            I_RB = spatial.spatial_inertia(b.mass, b.center_of_gravity, b.inertia)
            self.M_A[i], self.D_l[i] = hydro.fossen_at_origin(b.hydrodynamics)[:2]
            X, d = hydro.quadratic_parts(b.hydrodynamics)
            self.X_R[i, :len(X)], self.d_q[i, :len(d)] = X, d
            self.I[i] = I_RB + self.M_A[i]
            self.I_vp[i] = I_RB
            self.hydro[i] = HYDRO_FOSSEN


@dataclass(frozen=True, eq=False)
class Model:
    spec: SystemSpec
    nb: int  # bodies, vehicle included
    nq: int  # joints (= nb - 1)
    n_arms: int
    fixed_base: bool
    parent: np.ndarray  # (nb,) int, -1 for the vehicle, 0 for a first link
    jtype: np.ndarray  # (nb,) int, REVOLUTE / PRISMATIC (-1 for the vehicle)
    arm_of: np.ndarray  # (nb,) int, -1 for the vehicle
    arm_lo: np.ndarray  # (K,) first body of each arm
    arm_hi: np.ndarray  # (K,) one past the last body
    Etree: np.ndarray  # (nb,3,3) rotation (child-from-parent) of the joint's fixed part
    rtree: np.ndarray  # (nb,3) m, origin of the joint's fixed part in parent-frame coords
    XA: np.ndarray  # (K,6,6) motion transform vehicle frame -> attachment frame A_k
    oTA: np.ndarray  # (K,4,4) pose of A_k in the vehicle frame
    I: np.ndarray  # (nb,6,6) spatial inertia at the body origin, body axes: wet (paper), I_RB + M_A (Fossen)
    mass: np.ndarray  # (nb,) kg, dry mass m (gravity acts on it)
    m_f: np.ndarray  # (nb,) kg, displaced fluid mass rho*V (buoyancy, added mass)
    r_g: np.ndarray  # (nb,3) m, CoG in the body frame
    r_b: np.ndarray  # (nb,3) m, CoB in the body frame
    d_lin: np.ndarray  # (nb,3,3) kg/s, linear damping at the CoG (eq. 36b)
    D_ang: np.ndarray  # (nb,3,3) kg m^2/s, angular damping (eq. 36a)
    r_ee: np.ndarray  # (K,3) m, end effector in the last link frame
    gravity: float  # m/s^2
    rho: float  # kg/m^3
    fluid_velocity: np.ndarray  # (3,) default fluid velocity (world)
    fluid_acceleration: np.ndarray  # (3,) default fluid acceleration (world)
    thruster_matrix: np.ndarray  # (6, n_thr)
    thruster_min: np.ndarray
    thruster_max: np.ndarray
    effort_limit: np.ndarray  # (nq,)
    I_vp: np.ndarray  # (nb,6,6) inertia of the velocity product v x* (I_vp v): I (paper), I_RB (Fossen)
    hydro: np.ndarray  # (nb,) int, layout.HYDRO_PAPER / HYDRO_FOSSEN
    M_A: np.ndarray  # (nb,6,6) Fossen added mass at the body origin, spatial order, body axes (0: paper)
    D_l: np.ndarray  # (nb,6,6) Fossen linear damping at the body origin, spatial order (0: paper)
    X_R: np.ndarray  # (nb,6P,6) motion transforms body -> Fossen reference frames R_p (P quadratic terms)
    d_q: np.ndarray  # (nb,6P) Fossen quadratic damping at each R_p, spatial order [angular; linear]
    joint_hw: np.ndarray  # (nq,8) stops, friction, armature of each joint (columns layout.JH_*)
    km: KModel  # the kernels' view of the arrays above
    arm_names: tuple[str, ...] = field(default=())
    packed: tuple = ()  # km packed (``layout.pack_model``; its arrays, and the ones above, are views of it)

    @property
    def kernel(self) -> tuple:
        """``km`` as the ``*_t`` kernels take it: ``packed`` (see ``layout``)."""
        return self.packed

    def arm_slice(self, k: int) -> slice:
        """Slice of arm k's joints in ``q``."""
        return slice(int(self.arm_lo[k]) - 1, int(self.arm_hi[k]) - 1)

    @property
    def armature(self) -> np.ndarray:
        """(nq,) kg m^2 or kg, each joint's reflected rotor inertia."""
        return self.joint_hw[:, JH_ARM]

    @property
    def nx(self) -> int:
        """Length of the full state vector ``[p(3), Q(4), nu(6), q, qd]``."""
        return 13 + 2 * self.nq


_KERNEL_FLAGS = ("fixed_base", "any_fossen", "joint_passive", "any_armature")  # KModel scalars not in Model

# JointSpec attributes in the column order of KModel.joint_hw (layout.JH_*)
_JOINT_HW = ("lower", "upper", "stop_stiffness", "stop_damping", "viscous", "coulomb", "smoothing_velocity",
             "armature")


def build_model(spec: SystemSpec) -> Model:
    rho = spec.environment.fluid_density
    bodies = [spec.vehicle.body]
    parent, jtype, arm_of = [-1], [-1], [-1]
    Etree, rtree = [np.eye(3)], [np.zeros(3)]
    arm_lo, arm_hi, XA, oTA, r_ee, effort, joints = [], [], [], [], [], [], []
    for k, arm in enumerate(spec.arms):
        T_att = spatial.homogeneous(spatial.rot_from_rpy(*arm.attachment_rpy), arm.attachment_position)
        oTA.append(T_att)
        XA.append(spatial.motion_transform(T_att))
        arm_lo.append(len(bodies))
        for j, joint in enumerate(arm.joints):
            # eq. (19): T = Rx(alpha) Tx(a) Rz(theta) Tz(d); the joint variable adds to theta
            # (revolute) or d (prismatic); the rest is the fixed part pTj, then Rz(q) / Tz(q).
            pTj = spatial.dh_modified(joint.alpha, joint.a, joint.theta, joint.d)
            Etree.append(pTj[:3, :3].T)
            rtree.append(pTj[:3, 3].copy())
            parent.append(0 if j == 0 else len(bodies) - 1)
            jtype.append(REVOLUTE if joint.type == "revolute" else PRISMATIC)
            arm_of.append(k)
            bodies.append(joint.link)
            effort.append(joint.effort_limit)
            joints.append(joint)
        arm_hi.append(len(bodies))
        r_ee.append(arm.end_effector)
    K = len(spec.arms)
    veh = spec.vehicle
    fl = _BodyFluid(bodies, rho)
    km = KModel(
        arm_lo=np.array(arm_lo, dtype=np.int64), arm_hi=np.array(arm_hi, dtype=np.int64),
        jtype=np.array(jtype, dtype=np.int64), Etree=np.array(Etree), rtree=np.array(rtree),
        XA=np.array(XA).reshape(K, 6, 6), oTA=np.array(oTA).reshape(K, 4, 4), r_ee=np.array(r_ee).reshape(K, 3),
        I=fl.I, I_vp=fl.I_vp,
        mass=np.array([b.mass for b in bodies], dtype=float), m_f=np.array([rho * b.volume for b in bodies]),
        r_g=np.array([b.center_of_gravity for b in bodies]), r_b=np.array([b.center_of_buoyancy for b in bodies]),
        d_lin=np.array([b.linear_damping for b in bodies]), D_ang=np.array([b.angular_damping for b in bodies]),
        hydro=fl.hydro, M_A=fl.M_A, D_l=fl.D_l, X_R=fl.X_R, d_q=fl.d_q,
        joint_hw=np.array([[getattr(j, attr) for attr in _JOINT_HW] for j in joints], dtype=float).reshape(-1, 8),
        gravity=float(spec.environment.gravity), fixed_base=bool(veh.fixed),
        any_fossen=bool((fl.hydro == HYDRO_FOSSEN).any()),
        joint_passive=any(j.has_limits or j.has_friction for j in joints),
        any_armature=any(j.armature != 0.0 for j in joints),
    )
    km = KModel(*(np.ascontiguousarray(a) if isinstance(a, np.ndarray) else a for a in km))
    packed, km = pack_model(km)
    return Model(
        spec=spec, nb=len(bodies), nq=len(bodies) - 1, n_arms=K, fixed_base=veh.fixed,
        parent=np.array(parent, dtype=np.int64), arm_of=np.array(arm_of, dtype=np.int64),
        rho=rho, fluid_velocity=spec.environment.fluid_velocity.copy(),
        fluid_acceleration=spec.environment.fluid_acceleration.copy(),
        thruster_matrix=veh.thruster_matrix, thruster_min=veh.thruster_min, thruster_max=veh.thruster_max,
        effort_limit=np.array(effort, dtype=float), arm_names=tuple(a.name for a in spec.arms),
        km=km, packed=packed, **{f: getattr(km, f) for f in KModel._fields if f not in _KERNEL_FLAGS},
    )


@dataclass(eq=False)
class Data:
    """Workspace written by the algorithms; one per thread of evaluation."""

    Xup: np.ndarray  # (nb,6,6) parent (or A_k) -> body motion transforms
    Rw: np.ndarray  # (nb,3,3) world-from-body rotations
    pw: np.ndarray  # (nb,3) body origins in the world frame (m)
    v: np.ndarray  # (nb,6) body twists, body frame
    c: np.ndarray  # (nb,6) velocity-product accelerations
    a: np.ndarray  # (nb,6) body spatial accelerations
    fext: np.ndarray  # (nb,6) fluid, gravity and end-effector wrenches, body frame
    IA: np.ndarray  # (nb,6,6) articulated inertias
    pA: np.ndarray  # (nb,6) articulated bias forces
    U: np.ndarray  # (nb,6)
    Dinv: np.ndarray  # (nb,)
    u: np.ndarray  # (nb,)
    f: np.ndarray  # (nb,6) wrench on each body through its joint ([n_l, f_l], paper eq. 30), body frame
    Ma: np.ndarray  # (K,6,6) articulated inertia of each arm at A_k, A_k axes
    b: np.ndarray  # (K,6) bias wrench of each arm at A_k
    wA: np.ndarray  # (K,6) wrench the vehicle exerts on each arm at A_k (= Ma a_A + b)
    vA: np.ndarray  # (K,6) twist of each attachment frame
    aA: np.ndarray  # (K,6) spatial acceleration of each attachment frame
    qdd: np.ndarray  # (nq,)
    tau: np.ndarray  # (nq,)
    tau_p: np.ndarray  # (nq,) passive joint forces: stop + friction (kernels.joint_passive_forces)
    a0: np.ndarray  # (6,) vehicle spatial acceleration d(nu)/dt
    w0: np.ndarray  # (6,) vehicle wrench at O_0 (inverse dynamics: the thrust needed)
    # (nb,6) a wrench held on each link [n; f] at its origin, body axes (the seabed's contact,
    # uvmms_environment.link_contact), added to fext when n_held[0] != 0 (row 0: unused)
    w_held: np.ndarray
    n_held: np.ndarray  # (1,) 0: no held link wrench (the paper's system, bit for bit)
    kernel: tuple = ()  # ``layout.KData`` packed (``layout.pack_data``): (buffer, table); the fields are views of it


def create_data(model: Model) -> Data:
    nb, K, nq = model.nb, model.n_arms, model.nq
    kd = KData(
        Xup=np.zeros((nb, 6, 6)), Rw=np.zeros((nb, 3, 3)), pw=np.zeros((nb, 3)), v=np.zeros((nb, 6)),
        c=np.zeros((nb, 6)), fext=np.zeros((nb, 6)), IA=np.zeros((nb, 6, 6)),
        pA=np.zeros((nb, 6)), U=np.zeros((nb, 6)), Dinv=np.zeros(nb), u=np.zeros(nb), a=np.zeros((nb, 6)),
        f=np.zeros((nb, 6)), Ma=np.zeros((K, 6, 6)), b=np.zeros((K, 6)), wA=np.zeros((K, 6)), vA=np.zeros((K, 6)),
        aA=np.zeros((K, 6)), qdd=np.zeros(nq), tau=np.zeros(nq), tau_p=np.zeros(nq), a0=np.zeros(6), w0=np.zeros(6),
        w_held=np.zeros((nb, 6)), n_held=np.zeros(1),
    )
    packed, kd = pack_data(kd)
    return Data(**kd._asdict(), kernel=packed)
