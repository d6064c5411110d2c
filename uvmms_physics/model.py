"""Model (built once from a system file, never changed) and Data (per-evaluation workspace).

Body 0 is the vehicle; bodies 1.. are the links, arm after arm (arm k owns bodies
``arm_lo[k] .. arm_hi[k]-1``), each link with one joint, so joint ``j`` moves body ``j+1``
and ``q`` is the arms' joint vectors concatenated. Every arm hangs from an attachment
frame A_k fixed on the vehicle; link 1's joint transform is relative to A_k.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import spatial
from .system_file import BodySpec, SystemSpec

REVOLUTE, PRISMATIC = 0, 1


def _wet_inertia(body: BodySpec, rho: float) -> np.ndarray:
    """Rigid-body plus added inertia (notes: m_f at the CoG and I_a act as inertia)."""
    m_f = rho * body.volume
    return spatial.spatial_inertia(body.mass + m_f, body.center_of_gravity, body.inertia + body.added_inertia)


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
    I: np.ndarray  # (nb,6,6) wet spatial inertia at the body origin, body axes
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
    arm_names: tuple[str, ...] = field(default=())

    def arm_slice(self, k: int) -> slice:
        """Slice of arm k's joints in ``q``."""
        return slice(int(self.arm_lo[k]) - 1, int(self.arm_hi[k]) - 1)

    @property
    def nx(self) -> int:
        """Length of the full state vector ``[p(3), Q(4), nu(6), q, qd]``."""
        return 13 + 2 * self.nq


def build_model(spec: SystemSpec) -> Model:
    rho = spec.environment.fluid_density
    bodies = [spec.vehicle.body]
    parent, jtype, arm_of = [-1], [-1], [-1]
    Etree, rtree = [np.eye(3)], [np.zeros(3)]
    arm_lo, arm_hi, XA, oTA, r_ee, effort = [], [], [], [], [], []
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
        arm_hi.append(len(bodies))
        r_ee.append(arm.end_effector)
    K = len(spec.arms)
    veh = spec.vehicle
    return Model(
        spec=spec, nb=len(bodies), nq=len(bodies) - 1, n_arms=K, fixed_base=veh.fixed,
        parent=np.array(parent, dtype=np.int64), jtype=np.array(jtype, dtype=np.int64),
        arm_of=np.array(arm_of, dtype=np.int64),
        arm_lo=np.array(arm_lo, dtype=np.int64), arm_hi=np.array(arm_hi, dtype=np.int64),
        Etree=np.array(Etree), rtree=np.array(rtree),
        XA=np.array(XA).reshape(K, 6, 6), oTA=np.array(oTA).reshape(K, 4, 4),
        I=np.array([_wet_inertia(b, rho) for b in bodies]),
        mass=np.array([b.mass for b in bodies]), m_f=np.array([rho * b.volume for b in bodies]),
        r_g=np.array([b.center_of_gravity for b in bodies]), r_b=np.array([b.center_of_buoyancy for b in bodies]),
        d_lin=np.array([b.linear_damping for b in bodies]), D_ang=np.array([b.angular_damping for b in bodies]),
        r_ee=np.array(r_ee).reshape(K, 3), gravity=spec.environment.gravity, rho=rho,
        fluid_velocity=spec.environment.fluid_velocity.copy(),
        fluid_acceleration=spec.environment.fluid_acceleration.copy(),
        thruster_matrix=veh.thruster_matrix, thruster_min=veh.thruster_min, thruster_max=veh.thruster_max,
        effort_limit=np.array(effort, dtype=float), arm_names=tuple(a.name for a in spec.arms),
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
    a0: np.ndarray  # (6,) vehicle spatial acceleration d(nu)/dt
    w0: np.ndarray  # (6,) vehicle wrench at O_0 (inverse dynamics: the thrust needed)


def create_data(model: Model) -> Data:
    nb, K, nq = model.nb, model.n_arms, model.nq
    return Data(
        Xup=np.zeros((nb, 6, 6)), Rw=np.zeros((nb, 3, 3)), pw=np.zeros((nb, 3)), v=np.zeros((nb, 6)),
        c=np.zeros((nb, 6)), a=np.zeros((nb, 6)), fext=np.zeros((nb, 6)), IA=np.zeros((nb, 6, 6)),
        pA=np.zeros((nb, 6)), U=np.zeros((nb, 6)), Dinv=np.zeros(nb), u=np.zeros(nb), f=np.zeros((nb, 6)),
        Ma=np.zeros((K, 6, 6)), b=np.zeros((K, 6)), wA=np.zeros((K, 6)), vA=np.zeros((K, 6)),
        aA=np.zeros((K, 6)), qdd=np.zeros(nq), tau=np.zeros(nq), a0=np.zeros(6), w0=np.zeros(6),
    )
