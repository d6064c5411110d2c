"""Fossen's 6-DOF marine-craft equations, transcribed from the book for the tests.

T. I. Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*, Wiley 2011.
Written independently of ``uvmms_physics`` (nothing is imported from it but the spec
dataclasses that carry the numbers): Fossen's notation and order throughout,

    nu = [nu1; nu2] = [u v w; p q r]   (linear first), body axes at CO (the body origin)
    tau = [X Y Z; K M N]               (force first)
    M_RB nu_dot + C_RB(nu) nu + M_A nu_r_dot + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta) = tau
    nu_r = nu - nu_c, nu_c = [R^T v_c^n; 0]    (irrotational ocean current, Sec. 8.3)

The hydrodynamic matrices are given about a reference frame R of the body (origin r_R,
axes E_R = Rzyx(reference_rpy) from the body axes) and act on the twist of R relative
to the fluid; they are carried to CO by the constant velocity transformation
nu^R = T_R nu (Fossen's system transformation matrix H(r) composed with a rotation of
the axes).

The library's conventions are [angular; linear] for twists and [moment; force] for
wrenches: ``to_fossen`` / ``from_fossen`` swap the halves.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from uvmms_physics.system_file import BodySpec, FossenHydro

I3, Z3 = np.eye(3), np.zeros((3, 3))


def S(a) -> np.ndarray:
    """Skew-symmetric cross-product operator, S(a) b = a x b."""
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def Rzyx(phi, theta, psi) -> np.ndarray:
    """Euler-angle rotation body -> reference, R = Rz(psi) Ry(theta) Rx(phi) (eq. 2.18)."""
    cphi, sphi, cth, sth, cpsi, spsi = np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta), np.cos(psi), np.sin(psi)
    return np.array([
        [cpsi * cth, -spsi * cphi + cpsi * sth * sphi, spsi * sphi + cpsi * cphi * sth],
        [spsi * cth, cpsi * cphi + sphi * sth * spsi, -cpsi * sphi + sth * spsi * cphi],
        [-sth, cth * sphi, cth * cphi]])


def Rquat(qt) -> np.ndarray:
    """Unit-quaternion rotation R(q) = I + 2 eta S(eps) + 2 S(eps)^2, q = [eta, eps] (Sec. 2.2.2)."""
    eta, eps = qt[0], np.asarray(qt[1:])
    Se = S(eps)
    return I3 + 2.0 * eta * Se + 2.0 * Se @ Se


def Tquat(qt) -> np.ndarray:
    """q_dot = T(q) nu2 with T(q) = 1/2 [-eps^T; eta I + S(eps)] (Sec. 2.2.2)."""
    eta, eps = qt[0], np.asarray(qt[1:])
    return 0.5 * np.vstack([-eps[None, :], eta * I3 + S(eps)])


def M_RB(m, r_g, I_g) -> np.ndarray:
    """Rigid-body mass matrix at CO, eq. (3.44), with I_b = I_g - m S(r_g)^2 (parallel axes)."""
    Sg = S(r_g)
    M = np.empty((6, 6))
    M[:3, :3], M[:3, 3:] = m * I3, -m * Sg
    M[3:, :3], M[3:, 3:] = m * Sg, I_g - m * Sg @ Sg
    return M


def coriolis(M, nu) -> np.ndarray:
    """C(nu) from a 6x6 mass matrix by the skew formula (Thm 3.2; for M_A, eq. 6.43):
    C = [[0, -S(M11 nu1 + M12 nu2)], [-S(M11 nu1 + M12 nu2), -S(M21 nu1 + M22 nu2)]].
    Only the symmetric part of M enters (M_A is symmetric by construction here)."""
    M = 0.5 * (M + M.T)
    nu1, nu2 = nu[:3], nu[3:]
    a = S(M[:3, :3] @ nu1 + M[:3, 3:] @ nu2)
    b = S(M[3:, :3] @ nu1 + M[3:, 3:] @ nu2)
    C = np.zeros((6, 6))
    C[:3, 3:], C[3:, :3], C[3:, 3:] = -a, -a, -b
    return C


def T_reference(r_R, E_R) -> np.ndarray:
    """nu^R = T_R nu: twist of frame R (origin r_R, axes E_R in body axes) in R's axes from
    the twist at CO, i.e. v_R = E_R^T (nu1 + nu2 x r_R), omega_R = E_R^T nu2
    (the system transformation matrix H(r) composed with a rotation of the axes)."""
    Et = E_R.T
    T = np.zeros((6, 6))
    T[:3, :3], T[:3, 3:], T[3:, 3:] = Et, -Et @ S(r_R), Et
    return T


def restoring(R, W, B, r_g, r_b) -> np.ndarray:
    """g(eta) = -[f_g + f_b; r_g x f_g + r_b x f_b], f_g = R^T [0,0,W], f_b = -R^T [0,0,B]
    (eq. 4.6; NED, z down)."""
    f_g = R.T @ np.array([0.0, 0.0, W])
    f_b = -R.T @ np.array([0.0, 0.0, B])
    return -np.concatenate([f_g + f_b, S(r_g) @ f_g + S(r_b) @ f_b])


def to_fossen(x6):
    """Library [angular; linear] -> Fossen [linear; angular] (twists and wrenches alike)."""
    x6 = np.asarray(x6, float)
    return np.concatenate([x6[3:], x6[:3]])


from_fossen = to_fossen  # swapping the halves is its own inverse

# the same permutation as a matrix: x_lib = P x_fossen, M_lib = P M_fossen P^T
P_LIB = np.block([[Z3, I3], [I3, Z3]])


@dataclass(frozen=True)
class FossenBody:
    """The numbers of one body in Fossen's terms; ``spec`` makes the library's BodySpec."""

    m: float  # kg
    I_g: np.ndarray  # (3,3) kg m^2 about the CoG
    r_g: np.ndarray  # (3,) m, CoG in body axes
    V: float  # m^3 displaced volume (buoyancy only: rho V is not added mass here)
    r_b: np.ndarray  # (3,) m, CoB
    M_A: np.ndarray  # (6,6) added mass about R, Fossen order, positive convention
    D_l: np.ndarray  # (6,6) linear damping about R
    d_q: np.ndarray  # (6,) quadratic damping coefficients about R
    r_R: np.ndarray  # (3,) m, origin of R in body axes
    rpy_R: np.ndarray  # (3,) rad, axes of R relative to the body axes

    # constant matrices, computed once per body (cached_property writes the instance
    # dict directly, which a frozen dataclass allows)
    @cached_property
    def T_R(self) -> np.ndarray:
        return T_reference(self.r_R, Rzyx(*self.rpy_R))

    @cached_property
    def Mrb(self) -> np.ndarray:
        """M_RB at CO, eq. (3.44)."""
        return M_RB(self.m, self.r_g, self.I_g)

    @cached_property
    def M_A_CO(self) -> np.ndarray:
        """Added mass carried to CO: T_R^T M_A T_R (kinetic energy 1/2 nu_r^T M_A nu_r)."""
        T = self.T_R
        return T.T @ self.M_A @ T

    @cached_property
    def M(self) -> np.ndarray:
        """M = M_RB + M_A at CO, Fossen order."""
        return self.Mrb + self.M_A_CO

    def spec(self) -> BodySpec:
        return BodySpec(mass=self.m, inertia=self.I_g, center_of_gravity=self.r_g, volume=self.V,
                        center_of_buoyancy=self.r_b, added_inertia=np.zeros((3, 3)),
                        linear_damping=np.zeros((3, 3)), angular_damping=np.zeros((3, 3)),
                        hydrodynamics=FossenHydro(added_mass=self.M_A, linear_damping=self.D_l,
                                                  quadratic_damping=self.d_q, reference_point=self.r_R,
                                                  reference_rpy=self.rpy_R))

    def hydro_wrench_R(self, nu_r_R) -> np.ndarray:
        """Wrench on the body about R (R axes) from the fluid except the added-mass
        acceleration term: -C_A(nu_r) nu_r - D_l nu_r - d_q |nu_r| nu_r (eq. 6.43, Sec. 8.3)."""
        return -coriolis(self.M_A, nu_r_R) @ nu_r_R - self.D_l @ nu_r_R - self.d_q * np.abs(nu_r_R) * nu_r_R

    def terms(self, R, nu, v_c, a_c, rho, g):
        """(M, f) with M nu_dot = tau + f for this body alone at body rotation R (body to
        NED), twist nu at CO (Fossen order), current v_c, a_c (NED):
        f = -C_RB(nu) nu - g(eta) + T_R^T [M_A T_R nu_c_dot + hydro(nu_r)] + f_FK, where
        nu_c = [R^T v_c; 0], nu_c_dot = [-S(nu2) R^T v_c + R^T a_c; 0] and f_FK =
        [rho V R^T a_c; r_b x rho V R^T a_c] (beyond the book: Froude-Krylov)."""
        T = self.T_R
        nu_c = np.concatenate([R.T @ v_c, np.zeros(3)])
        nu_c_dot = np.concatenate([-S(nu[3:]) @ R.T @ v_c + R.T @ a_c, np.zeros(3)])
        nu_r_R = T @ (nu - nu_c)
        f_R = self.hydro_wrench_R(nu_r_R) + self.M_A @ (T @ nu_c_dot)
        f = -coriolis(self.Mrb, nu) @ nu - restoring(R, self.m * g, rho * self.V * g, self.r_g, self.r_b) + T.T @ f_R
        # not in the book: the Froude-Krylov force of the accelerating fluid, rho V R^T a_c at
        # the CoB (Morison's inertia term; the library adds it, docs/hydrodynamics.md)
        f_fk = rho * self.V * (R.T @ a_c)
        return self.M, f + np.concatenate([f_fk, S(self.r_b) @ f_fk])

    def nu_dot(self, R, nu, tau, v_c, a_c, rho, g):
        M, f = self.terms(R, nu, v_c, a_c, rho, g)
        return np.linalg.solve(M, tau + f)


def vehicle_rhs(body: FossenBody, rho, g, tau, current):
    """Right-hand side of the vehicle's state x = [p^n (3), q (4), nu (6)] (Fossen order):
    p_dot = R(q) nu1, q_dot = T(q) nu2 (Sec. 2.2.2), nu_dot from the equation above.
    ``current(t) -> (v_c, a_c)`` in NED; ``tau(t)`` the body wrench at CO (Fossen order)."""
    def rhs(t, x):
        qt = x[3:7] / np.linalg.norm(x[3:7])
        R = Rquat(qt)
        nu = x[7:13]
        v_c, a_c = current(t)
        return np.concatenate([R @ nu[:3], Tquat(qt) @ nu[3:], body.nu_dot(R, nu, tau(t), v_c, a_c, rho, g)])
    return rhs


# ------------------------------------------------------------------ random physical bodies
def random_rotation(rng) -> np.ndarray:
    A, Rr = np.linalg.qr(rng.normal(size=(3, 3)))
    A = A * np.sign(np.diag(Rr))
    return A if np.linalg.det(A) > 0 else -A


def random_inertia(rng, scale) -> np.ndarray:
    """A physical inertia about the CoG (principal moments obey the triangle inequality)."""
    a, b, c = rng.uniform(0.3, 1.0, 3) * scale
    Rr = random_rotation(rng)
    I = Rr @ np.diag([b + c, a + c, a + b]) @ Rr.T
    return 0.5 * (I + I.T)


def random_spd6(rng, lin, ang) -> np.ndarray:
    """Full (coupled, anisotropic) symmetric positive-definite 6x6 with linear block
    ~ lin and angular block ~ ang (Fossen order)."""
    s = np.sqrt(np.array([lin] * 3 + [ang] * 3))
    A = rng.normal(size=(6, 6))
    K = A @ A.T / 6.0 + 0.3 * np.eye(6)
    return s[:, None] * K * s[None, :]


def random_fossen_body(rng, m, size, *, damping=True, quadratic=True) -> FossenBody:
    """A body of mass ~m and size ~size (m) with full anisotropic M_A and D_l about a
    reference frame R away from the origin and rotated, CoG != CoB, near-neutral."""
    D_l = np.zeros((6, 6))
    if damping:
        Sk = rng.normal(size=(6, 6)) * 0.3
        s = np.sqrt(np.array([m] * 3 + [m * size**2] * 3))
        D_l = random_spd6(rng, m, m * size**2) + s[:, None] * (Sk - Sk.T) * s[None, :]  # symmetric part PD
    d_q = (np.concatenate([rng.uniform(0.5, 2.0, 3) * m, rng.uniform(0.5, 2.0, 3) * m * size**2])
           if quadratic else np.zeros(6))
    return FossenBody(
        m=m, I_g=random_inertia(rng, m * size**2 / 6), r_g=rng.normal(size=3) * size * 0.2,
        V=m / 1000.0 * rng.uniform(0.95, 1.05), r_b=rng.normal(size=3) * size * 0.2,
        M_A=random_spd6(rng, 0.5 * m, 0.5 * m * size**2 / 6), D_l=D_l, d_q=d_q,
        r_R=rng.normal(size=3) * size * 0.5, rpy_R=rng.uniform(-np.pi, np.pi, 3))


# ------------------------------------------------------------------ library specs
def system_spec(vehicle: FossenBody, *, gravity=9.81, rho=1000.0, arms=(), name="fossen_test"):
    """A SystemSpec of a free vehicle (no thrusters: the wrench is given directly) and arms."""
    from uvmms_physics.system_file import Environment, SystemSpec, VehicleSpec

    env = Environment(gravity=gravity, fluid_density=rho, fluid_velocity=np.zeros(3), fluid_acceleration=np.zeros(3))
    veh = VehicleSpec(vehicle.spec(), fixed=False, thruster_matrix=np.zeros((6, 0)), thruster_min=np.zeros(0),
                      thruster_max=np.zeros(0))
    return SystemSpec(name=name, source=f"<{name}>", environment=env, vehicle=veh, arms=tuple(arms))


def arm_spec(name, links, joint_types, dh, attachment_position, attachment_rpy, end_effector):
    """An ArmSpec from FossenBody links, joint types and (alpha, a, theta, d) rows."""
    from uvmms_physics.system_file import ArmSpec, JointSpec

    joints = tuple(JointSpec(type=jt, alpha=al, a=a, theta=th, d=d, link=body.spec(), effort_limit=np.inf)
                   for body, jt, (al, a, th, d) in zip(links, joint_types, dh))
    return ArmSpec(name=name, attachment_position=np.asarray(attachment_position, float),
                   attachment_rpy=np.asarray(attachment_rpy, float), joints=joints,
                   end_effector=np.asarray(end_effector, float))
