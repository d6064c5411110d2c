"""The typed specification of a system (what a system file describes, once validated):
the model's parameters, apart from how they are read (``system_file``) and judged
(``plausibility``)."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np


class SystemFileError(ValueError):
    """A system file is malformed. ``problems`` lists ``(field, message)`` pairs."""

    def __init__(self, source: str, problems: list[tuple[str, str]]):
        self.source = source
        self.problems = problems
        lines = [f"{source}: {fld}: {msg}" if fld else f"{source}: {msg}" for fld, msg in problems]
        super().__init__("\n".join(lines))


@dataclass(frozen=True)
class Environment:
    gravity: float  # m/s^2, along +z of the NED world frame
    fluid_density: float  # kg/m^3
    fluid_velocity: np.ndarray  # (3,) m/s, world frame
    fluid_acceleration: np.ndarray  # (3,) m/s^2, world frame


@dataclass(frozen=True)
class FossenHydro:
    """Fossen's 6-DOF hydrodynamics of one body (Handbook of Marine Craft Hydrodynamics and
    Motion Control, 2011, ch. 6-8), about a reference frame R of the body.

    Every matrix and vector is in Fossen's DOF order (surge, sway, heave, roll, pitch, yaw),
    i.e. [linear; angular], in the axes of R, for the twist of R relative to the fluid
    nu_r = nu - nu_c. Signs: positive for physical bodies (M_A = -X_udot, D = -X_u, ...).

    added_mass: (6,6) M_A, symmetric positive semi-definite (kg, kg m, kg m^2).
    linear_damping: (6,6) D_l, symmetric part positive semi-definite; wrench -D_l nu_r.
    quadratic_damping: (6,) d_q >= 0; wrench component i is -d_q[i] |nu_r,i| nu_r,i.
    reference_point: (3,) m, origin of R in the body frame (default the body origin).
    reference_rpy: (3,) rad, roll-pitch-yaw of R's axes relative to the body axes.
    extra_quadratic: more quadratic damping terms, each (d_q (6,), reference_point (3,),
    reference_rpy (3,)) about its own frame: a body merged from parts (a link and the
    payload it carries) keeps each part's term, which the sum of their wrenches makes exact.
    """

    added_mass: np.ndarray
    linear_damping: np.ndarray
    quadratic_damping: np.ndarray
    reference_point: np.ndarray
    reference_rpy: np.ndarray
    extra_quadratic: tuple = ()


@dataclass(frozen=True)
class BodySpec:
    """Rigid-body and fluid parameters of the vehicle or of one link, in its own frame.

    ``hydrodynamics`` None is the paper's model (added mass rho V at the CoG plus
    ``added_inertia``, linear damping at the CoG); a :class:`FossenHydro` replaces those
    three terms (they are then zero), buoyancy stays rho V at the CoB."""

    mass: float  # kg
    inertia: np.ndarray  # (3,3) kg m^2 about the CoG, body axes
    center_of_gravity: np.ndarray  # (3,) m, r_g/l
    volume: float  # m^3, displaced volume (buoyancy and added mass m_f = rho V)
    center_of_buoyancy: np.ndarray  # (3,) m, r_b/l
    added_inertia: np.ndarray  # (3,3) kg m^2, I_a of eq. (35a)
    linear_damping: np.ndarray  # (3,3) kg/s, d of eq. (36b)
    angular_damping: np.ndarray  # (3,3) kg m^2/s, D of eq. (36a)
    hydrodynamics: FossenHydro | None = None  # None: the paper's model


@dataclass(frozen=True)
class VehicleSpec:
    body: BodySpec
    fixed: bool  # held at its initial pose (e.g. a test stand); no vehicle DOF
    thruster_matrix: np.ndarray  # (6, n_thrusters) T(alpha), eq. (38), SI
    thruster_min: np.ndarray  # (n_thrusters,) N
    thruster_max: np.ndarray  # (n_thrusters,) N
    # the hull's box for viewers (animation, URDF export): (size (3,), center (3,)) m in O_0, or None
    geometry: tuple | None = None


@dataclass(frozen=True)
class JointSpec:
    type: str  # "revolute" or "prismatic"
    alpha: float  # rad, modified DH (eq. 19)
    a: float  # m
    theta: float  # rad, offset added to q for a revolute joint
    d: float  # m, offset added to q for a prismatic joint
    link: BodySpec
    effort_limit: float  # N m or N, |tau| bound used by controllers (inf: none)
    # joint hardware (docs/system-file.md, "Joint limits, friction and armature"); the
    # defaults are the paper's ideal joint: no stop, no friction, no rotor inertia
    lower: float = -math.inf  # rad or m, lower stop q_lo
    upper: float = math.inf  # rad or m, upper stop q_up
    stop_stiffness: float = 0.0  # N m/rad or N/m, k of the stop spring
    stop_damping: float = 0.0  # N m s/rad or N s/m, c of the stop damper (in contact only)
    viscous: float = 0.0  # N m s/rad or N s/m, b of tau_f = -b qd - tau_c tanh(qd / v_s)
    coulomb: float = 0.0  # N m or N, tau_c
    smoothing_velocity: float = 0.0  # rad/s or m/s, v_s (> 0 when tau_c > 0; unused otherwise)
    armature: float = 0.0  # kg m^2 or kg, reflected rotor inertia on the joint axis

    @property
    def has_limits(self) -> bool:
        return math.isfinite(self.lower) or math.isfinite(self.upper)

    @property
    def has_friction(self) -> bool:
        return self.viscous != 0.0 or self.coulomb != 0.0


@dataclass(frozen=True)
class ArmSpec:
    name: str
    attachment_position: np.ndarray  # (3,) m, r_1|k/0 in the vehicle frame (eq. 40)
    attachment_rpy: np.ndarray  # (3,) rad, attachment frame axes relative to vehicle axes
    joints: tuple[JointSpec, ...]
    end_effector: np.ndarray  # (3,) m, r_ee/L in the last link frame
    contacts: Any = None  # link_contacts.LinkContacts: contact spheres on the links, or None


@dataclass(frozen=True)
class SystemSpec:
    name: str
    source: str
    environment: Environment
    vehicle: VehicleSpec
    arms: tuple[ArmSpec, ...] = field(default_factory=tuple)
    accept_warnings: tuple[str, ...] = ()  # plausibility warnings silenced, by field (docs/system-file.md)
