"""A lumped-mass tether: N straight elastic segments between N + 1 nodes.

The model of Buckham et al. (lumped-mass cable, "Development of a finite element cable
model for use in low-tension dynamics simulation", J. Appl. Mech. 2004) and of Hall and
Goupee's MoorDyn (Ocean Eng. 2015), with OrcaFlex's names for the terms:

* node 0 is the surface point (fixed, or moving with a prescribed velocity), node N the
  attachment on the vehicle; nodes 1 .. N-1 are free point masses;
* segment j (nodes j, j+1) has unstretched length l0 = L / N, stretched length l, unit
  tangent t = (x_{j+1} - x_j) / l, strain eps = (l - l0) / l0 and tension
  T = max(0, EA eps + c eps_dot) when l > l0, else 0 (slack never pushes);
* each node carries half of each adjacent segment: mass mu l0, weight mu l0 g and
  buoyancy rho A l0 g (A: displaced volume per length), the Morison drag of the segment
  in the flow v_f (relative velocity v_r = v_f - (v_j + v_{j+1}) / 2 split into normal
  v_n and tangential v_t parts):  f_d = 1/2 rho d l (C_dn |v_n| v_n + pi C_dt |v_t| v_t),
  and its added mass  m_a = rho (pi d^2 / 4) l0 (C_an (I - t t^T) + C_at t t^T); in a flow
  that accelerates (a_f, the material acceleration of the fluid, mean of the segment's two
  nodes) the segment also feels the Morison inertia force (rho A l0 I + m_a) a_f (the
  Froude-Krylov part on the displaced volume A l0, the buoyancy's volume, and the
  added-mass reaction; OrcaFlex's "fluid inertia" term), half to each node;
* world frame NED (z down, gravity +z), SI units.

One implementation serves the tether FMU (``fmus/environment/tether.py``), the monolithic
reference (``uvmms_control.environment_step``) and the tests. The model (``TetherModel``,
frozen, validated once) is apart from the state (``TetherData``: node positions and
velocities). The integrator is the discrete-gradient midpoint scheme of Gonzalez
("Time integration and discrete Hamiltonian systems", J. Nonlinear Sci. 6, 1996; the
axial springs' force from the difference of their energy, the other forces at the
midpoint), solved by Newton's method with a block-tridiagonal Jacobian: the elastic and
gravity-buoyancy energy of the undamped, drag-free cable with a constant mass matrix is
kept exactly at any substep. The default substep is chosen for accuracy, half of
``substep_limit``: l0 / (2 c), c = sqrt(EA / mu).

The flow enters as one velocity (3,) per node (``v_f`` of shape (N+1, 3), or (3,) for a
uniform current) and optionally one acceleration per node (``a_f``, same shapes; None: no
fluid inertia force, the kernel then adds nothing): a scenario's flow field evaluated at
the node positions (``uvmms_environment.attached.TetherRun``).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from uvmms_physics._jit import njit


@dataclasses.dataclass(frozen=True)
class TetherModel:
    """Parameters of the cable (SI). ``validate()`` lists every problem as (field, message)."""

    length: float  # m, unstretched length L
    n_segments: int  # N
    EA: float  # N, axial stiffness
    damping: float = 0.0  # N s, axial damping c (tension c * strain rate)
    mass_per_length: float = 0.1  # kg/m, mu
    volume_per_length: float = 0.0  # m^3/m, A (displaced volume per unstretched length)
    diameter: float = 0.01  # m, d: drag and added-mass reference
    Cdn: float = 1.2  # normal drag coefficient (on d l)
    Cdt: float = 0.008  # tangential drag coefficient (on pi d l)
    Can: float = 1.0  # normal added-mass coefficient (on rho pi d^2/4)
    Cat: float = 0.0  # tangential added-mass coefficient
    fluid_density: float = 1000.0  # kg/m^3
    gravity: float = 9.81  # m/s^2
    substep: float = 0.0  # s, integration substep; 0: the accuracy default, half ``substep_limit``

    @property
    def l0(self) -> float:
        return self.length / self.n_segments

    @property
    def wave_speed(self) -> float:
        """c = sqrt(EA / mu) (m/s): the axial wave speed in unstretched arc length."""
        return math.sqrt(self.EA / self.mass_per_length)

    @property
    def wet_weight_per_length(self) -> float:
        """w = (mu - rho A) g (N/m), positive when the cable sinks."""
        return (self.mass_per_length - self.fluid_density * self.volume_per_length) * self.gravity

    def substep_limit(self) -> float:
        """The largest substep (s) the model accepts: the highest axial mode of the chain has
        omega = 2 sqrt(k / m) = 2 c / l0 (k = EA / l0, m = mu l0) and needs omega h <= 2 (at
        most pi substeps per period; the midpoint scheme is stable at any h, the limit is
        one of accuracy), the axial damping's rate 4 c_d / (mu l0^2) of that mode the same.
        The default substep is half of it: omega h = 1, so the scheme's frequency of the
        highest mode is 2 atan(omega h / 2) / h, 7 % low, and of a mode at a fifth of it
        (omega h)^2 / 12 = 0.3 % low; the damping's decay of that mode is resolved alike."""
        dt = self.l0 / self.wave_speed
        if self.damping > 0:
            dt = min(dt, self.mass_per_length * self.l0 ** 2 / (2.0 * self.damping))
        return dt

    def dt(self) -> float:
        return self.substep if self.substep > 0 else 0.5 * self.substep_limit()

    def validate(self) -> list[tuple[str, str]]:
        p = []
        for name in ("length", "EA", "mass_per_length", "diameter", "fluid_density"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                p.append((name, f"expected a positive number, got {v!r}"))
        for name in ("damping", "volume_per_length", "Cdn", "Cdt", "Can", "Cat", "gravity", "substep"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                p.append((name, f"expected a number >= 0, got {v!r}"))
        if not (isinstance(self.n_segments, int) and not isinstance(self.n_segments, bool) and self.n_segments >= 1):
            p.append(("segments", f"expected a whole number >= 1, got {self.n_segments!r}"))
        if not p and self.substep > self.substep_limit():
            p.append(("substep", f"{self.substep:g} s exceeds the accuracy limit {self.substep_limit():.3g} s "
                                 "(l0 / sqrt(EA / mu): pi substeps per period of the highest axial mode)"))
        return p

    def params(self) -> np.ndarray:
        """The kernel's parameter vector (see ``_forces``)."""
        return np.array([self.l0, self.EA, self.damping, self.mass_per_length, self.volume_per_length,
                         self.diameter, self.Cdn, self.Cdt, self.Can, self.Cat, self.fluid_density, self.gravity])


@dataclasses.dataclass
class TetherData:
    """State and workspace: node positions x (N+1, 3) m and velocities v (N+1, 3) m/s,
    world NED; segment tensions T (N,) N and node forces f (N+1, 3) N of the last
    evaluation (f[0]: the cable's force on the anchor, f[N]: on the attachment)."""

    x: np.ndarray
    v: np.ndarray
    a: np.ndarray
    f: np.ndarray
    T: np.ndarray


def create_data(model: TetherModel, x0=None) -> TetherData:
    n = model.n_segments + 1
    x = np.zeros((n, 3)) if x0 is None else np.array(x0, dtype=float).reshape(n, 3)
    return TetherData(x=x, v=np.zeros((n, 3)), a=np.zeros((n, 3)), f=np.zeros((n, 3)), T=np.zeros(n - 1))


@njit
def _forces(x, v, vf, af, inertia, prm, f, a, T):
    """Node forces f (N+1, 3) N, accelerations a of the free nodes 1..N-1 (m/s^2) and
    segment tensions T (N,) N at positions x and velocities v (N+1, 3), flow vf (N+1, 3)
    and, when ``inertia``, the flow's acceleration af (N+1, 3) (the Morison inertia force).
    prm = [l0, EA, c, mu, A, d, Cdn, Cdt, Can, Cat, rho, g]."""
    l0, EA, cd, mu, A, d, Cdn, Cdt, Can, Cat, rho, g = (prm[0], prm[1], prm[2], prm[3], prm[4], prm[5],
                                                        prm[6], prm[7], prm[8], prm[9], prm[10], prm[11])
    n = x.shape[0]
    ns = n - 1
    M = np.zeros((n, 6))  # symmetric 3x3 node mass matrices: xx yy zz xy xz yz
    half_w = 0.5 * (mu - rho * A) * l0 * g
    half_m = 0.5 * mu * l0
    am = 0.5 * rho * math.pi * d * d * 0.25 * l0
    for i in range(n):
        f[i, 0] = 0.0
        f[i, 1] = 0.0
        f[i, 2] = 0.0
    for j in range(ns):
        dx = x[j + 1, 0] - x[j, 0]
        dy = x[j + 1, 1] - x[j, 1]
        dz = x[j + 1, 2] - x[j, 2]
        ll = math.sqrt(dx * dx + dy * dy + dz * dz)
        tx, ty, tz = dx / ll, dy / ll, dz / ll
        ten = 0.0
        if ll > l0:  # eq. tension: T = EA eps + c eps_dot, never compressive
            rate = (tx * (v[j + 1, 0] - v[j, 0]) + ty * (v[j + 1, 1] - v[j, 1]) + tz * (v[j + 1, 2] - v[j, 2])) / l0
            ten = EA * (ll - l0) / l0 + cd * rate
            if ten < 0.0:
                ten = 0.0
        T[j] = ten
        # Morison drag on the segment, half to each node
        rx = vf[j, 0] * 0.5 + vf[j + 1, 0] * 0.5 - 0.5 * (v[j, 0] + v[j + 1, 0])
        ry = vf[j, 1] * 0.5 + vf[j + 1, 1] * 0.5 - 0.5 * (v[j, 1] + v[j + 1, 1])
        rz = vf[j, 2] * 0.5 + vf[j + 1, 2] * 0.5 - 0.5 * (v[j, 2] + v[j + 1, 2])
        vt = rx * tx + ry * ty + rz * tz
        nx, ny, nz = rx - vt * tx, ry - vt * ty, rz - vt * tz
        vn = math.sqrt(nx * nx + ny * ny + nz * nz)
        kn = 0.25 * rho * d * ll * Cdn * vn
        kt = 0.25 * rho * d * ll * math.pi * Cdt * abs(vt)
        fx = ten * tx + kn * nx + kt * vt * tx
        fy = ten * ty + kn * ny + kt * vt * ty
        fz = ten * tz + kn * nz + kt * vt * tz
        f[j, 0] += fx
        f[j, 1] += fy
        f[j, 2] += fz + half_w
        f[j + 1, 0] += -ten * tx + kn * nx + kt * vt * tx
        f[j + 1, 1] += -ten * ty + kn * ny + kt * vt * ty
        f[j + 1, 2] += -ten * tz + kn * nz + kt * vt * tz + half_w
        # added mass of the segment, half to each node
        an, at = am * Can, am * Cat
        da = at - an
        for k in (j, j + 1):
            M[k, 0] += half_m + an + da * tx * tx
            M[k, 1] += half_m + an + da * ty * ty
            M[k, 2] += half_m + an + da * tz * tz
            M[k, 3] += da * tx * ty
            M[k, 4] += da * tx * tz
            M[k, 5] += da * ty * tz
        if inertia:  # Morison inertia (rho A l0 I + m_a) a_f of the segment, half to each node
            ax = 0.5 * (af[j, 0] + af[j + 1, 0])
            ay = 0.5 * (af[j, 1] + af[j + 1, 1])
            az = 0.5 * (af[j, 2] + af[j + 1, 2])
            at_ = ax * tx + ay * ty + az * tz
            fk = 0.5 * rho * A * l0
            gx = fk * ax + an * (ax - at_ * tx) + at * at_ * tx
            gy = fk * ay + an * (ay - at_ * ty) + at * at_ * ty
            gz = fk * az + an * (az - at_ * tz) + at * at_ * tz
            for k in (j, j + 1):
                f[k, 0] += gx
                f[k, 1] += gy
                f[k, 2] += gz
    for i in range(1, n - 1):  # a = M^-1 f (3x3 symmetric, by cofactors)
        m00, m11, m22, m01, m02, m12 = M[i, 0], M[i, 1], M[i, 2], M[i, 3], M[i, 4], M[i, 5]
        c00 = m11 * m22 - m12 * m12
        c01 = m02 * m12 - m01 * m22
        c02 = m01 * m12 - m02 * m11
        c11 = m00 * m22 - m02 * m02
        c12 = m01 * m02 - m00 * m12
        c22 = m00 * m11 - m01 * m01
        det = m00 * c00 + m01 * c01 + m02 * c02
        a[i, 0] = (c00 * f[i, 0] + c01 * f[i, 1] + c02 * f[i, 2]) / det
        a[i, 1] = (c01 * f[i, 0] + c11 * f[i, 1] + c12 * f[i, 2]) / det
        a[i, 2] = (c02 * f[i, 0] + c12 * f[i, 1] + c22 * f[i, 2]) / det
    a[0, 0] = a[0, 1] = a[0, 2] = 0.0
    a[n - 1, 0] = a[n - 1, 1] = a[n - 1, 2] = 0.0


@njit
def _inv3(A, out):
    """out = A^-1 (3x3, general) by cofactors."""
    c00 = A[1, 1] * A[2, 2] - A[1, 2] * A[2, 1]
    c01 = A[1, 2] * A[2, 0] - A[1, 0] * A[2, 2]
    c02 = A[1, 0] * A[2, 1] - A[1, 1] * A[2, 0]
    det = A[0, 0] * c00 + A[0, 1] * c01 + A[0, 2] * c02
    out[0, 0] = c00 / det
    out[1, 0] = c01 / det
    out[2, 0] = c02 / det
    out[0, 1] = (A[0, 2] * A[2, 1] - A[0, 1] * A[2, 2]) / det
    out[1, 1] = (A[0, 0] * A[2, 2] - A[0, 2] * A[2, 0]) / det
    out[2, 1] = (A[0, 1] * A[2, 0] - A[0, 0] * A[2, 1]) / det
    out[0, 2] = (A[0, 1] * A[1, 2] - A[0, 2] * A[1, 1]) / det
    out[1, 2] = (A[0, 2] * A[1, 0] - A[0, 0] * A[1, 2]) / det
    out[2, 2] = (A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]) / det


@njit
def _block_factor(Dg, Lo, Up, Si, Cp):
    """Block LU of the block-tridiagonal matrix (nf blocks of 3x3: diagonal Dg, below Lo
    (row i couples node i to i-1), above Up): Si[i] = S_i^-1 with S_i = Dg_i - Lo_i Cp_{i-1},
    Cp_i = S_i^-1 Up_i (the block Thomas algorithm; the matrix is M + O(h) and well
    conditioned, no pivoting)."""
    nf = Dg.shape[0]
    S = np.empty((3, 3))
    for i in range(nf):
        for a in range(3):
            for b in range(3):
                S[a, b] = Dg[i, a, b]
        if i > 0:
            for a in range(3):
                for b in range(3):
                    s = 0.0
                    for c in range(3):
                        s += Lo[i, a, c] * Cp[i - 1, c, b]
                    S[a, b] -= s
        _inv3(S, Si[i])
        if i < nf - 1:
            for a in range(3):
                for b in range(3):
                    s = 0.0
                    for c in range(3):
                        s += Si[i, a, c] * Up[i, c, b]
                    Cp[i, a, b] = s


@njit
def _block_solve(Lo, Si, Cp, r, out, dp):
    """out = the solution for the right-hand side r (nf, 3) with ``_block_factor``'s Si, Cp."""
    nf = r.shape[0]
    w = np.empty(3)
    for i in range(nf):
        for a in range(3):
            w[a] = r[i, a]
            if i > 0:
                for c in range(3):
                    w[a] -= Lo[i, a, c] * dp[i - 1, c]
        for a in range(3):
            dp[i, a] = Si[i, a, 0] * w[0] + Si[i, a, 1] * w[1] + Si[i, a, 2] * w[2]
    for a in range(3):
        out[nf - 1, a] = dp[nf - 1, a]
    for i in range(nf - 2, -1, -1):
        for a in range(3):
            out[i, a] = dp[i, a] - (Cp[i, a, 0] * out[i + 1, 0] + Cp[i, a, 1] * out[i + 1, 1]
                                    + Cp[i, a, 2] * out[i + 1, 2])


@njit
def _dg_residual(x0, v0, x1, v1, vf, af, inertia, prm, h, R, Dg, Lo, Up, jac):
    """The discrete-gradient midpoint step's residual R (nf, 3) of the free nodes,
    R_i = M_i (v1_i - v0_i) - h F_i, and (``jac``) its Jacobian in v1 (blocks Dg, Lo, Up;
    left as they are without ``jac``)."""
    l0, EA, cd, mu, A, d, Cdn, Cdt, Can, Cat, rho, g = (prm[0], prm[1], prm[2], prm[3], prm[4], prm[5],
                                                        prm[6], prm[7], prm[8], prm[9], prm[10], prm[11])
    n = x0.shape[0]
    nf = n - 2
    half_w = 0.5 * (mu - rho * A) * l0 * g
    half_m = 0.5 * mu * l0
    am = 0.5 * rho * math.pi * d * d * 0.25 * l0
    an, at = am * Can, am * Cat
    da = at - an
    k_e = EA / l0
    for i in range(nf):
        R[i, 0] = 0.0
        R[i, 1] = 0.0
        R[i, 2] = -h * 2.0 * half_w
        if jac:
            for a in range(3):
                for b in range(3):
                    Dg[i, a, b] = 0.0
                    Lo[i, a, b] = 0.0
                    Up[i, a, b] = 0.0
    e = np.empty(3)
    t1 = np.empty(3)
    tm = np.empty(3)
    dv = np.empty(3)
    P = np.empty(3)  # the segment's force on node j (minus it on node j + 1)
    B = np.empty((3, 3))  # d P / d v1_{j+1} (= - d P / d v1_j)
    Dd = np.empty((3, 3))  # d (node share of the drag) / d v1 of either node
    Ms = np.empty((3, 3))  # the segment's half of a node's mass matrix
    fo = np.empty(3)  # the segment's other forces on each node (drag, fluid inertia)
    nv = np.empty(3)
    for j in range(n - 1):
        l0s = 0.0
        l1s = 0.0
        for c in range(3):
            a0 = x0[j + 1, c] - x0[j, c]
            a1 = x1[j + 1, c] - x1[j, c]
            e[c] = a0 + a1
            t1[c] = a1
            l0s += a0 * a0
            l1s += a1 * a1
            dv[c] = 0.5 * (v0[j + 1, c] + v1[j + 1, c] - v0[j, c] - v1[j, c])
        la = math.sqrt(l0s)
        lb = math.sqrt(l1s)
        ls = la + lb
        for c in range(3):
            e[c] /= ls  # e = (d0 + d1) / (l0 + l1): e . (d1 - d0) = l1 - l0 exactly
            t1[c] /= lb
        # the elastic tension's discrete gradient (U(l1) - U(l0)) / (l1 - l0), U = EA/(2 l0) max(l - l0, 0)^2
        if la > l0 and lb > l0:
            Te = k_e * (0.5 * ls - l0)
            gT = 0.5 * k_e
        elif la <= l0 and lb <= l0:
            Te = 0.0
            gT = 0.0
        else:
            sa = la - l0 if la > l0 else 0.0
            sb = lb - l0 if lb > l0 else 0.0
            dl = lb - la
            Te = 0.5 * k_e * (sb * sb - sa * sa) / dl
            gT = (k_e * sb - Te) / dl
        ten = Te
        damped = False
        if Te > 0.0 and cd > 0.0:  # axial damping on the midpoint strain rate e . (v_{j+1} - v_j) / l0
            ten = Te + cd * (e[0] * dv[0] + e[1] * dv[1] + e[2] * dv[2]) / l0
            if ten < 0.0:
                ten = 0.0
            else:
                damped = True
        for c in range(3):
            P[c] = ten * e[c]
        en = math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
        for c in range(3):
            tm[c] = e[c] / en
        # Morison drag at the midpoint, half to each node
        rx = 0.5 * (vf[j, 0] + vf[j + 1, 0]) - 0.25 * (v0[j, 0] + v1[j, 0] + v0[j + 1, 0] + v1[j + 1, 0])
        ry = 0.5 * (vf[j, 1] + vf[j + 1, 1]) - 0.25 * (v0[j, 1] + v1[j, 1] + v0[j + 1, 1] + v1[j + 1, 1])
        rz = 0.5 * (vf[j, 2] + vf[j + 1, 2]) - 0.25 * (v0[j, 2] + v1[j, 2] + v0[j + 1, 2] + v1[j + 1, 2])
        vt = rx * tm[0] + ry * tm[1] + rz * tm[2]
        nx, ny, nz = rx - vt * tm[0], ry - vt * tm[1], rz - vt * tm[2]
        vn = math.sqrt(nx * nx + ny * ny + nz * nz)
        lm = 0.5 * ls
        kn = 0.25 * rho * d * lm * Cdn * vn
        kt = 0.25 * rho * d * lm * math.pi * Cdt * abs(vt)
        fd0 = kn * nx + kt * vt * tm[0]
        fd1 = kn * ny + kt * vt * tm[1]
        fd2 = kn * nz + kt * vt * tm[2]
        gx = gy = gz = 0.0
        if inertia:  # Morison inertia (rho A l0 I + m_a) a_f, half to each node
            ax = 0.5 * (af[j, 0] + af[j + 1, 0])
            ay = 0.5 * (af[j, 1] + af[j + 1, 1])
            az = 0.5 * (af[j, 2] + af[j + 1, 2])
            at_ = ax * tm[0] + ay * tm[1] + az * tm[2]
            fk = 0.5 * rho * A * l0
            gx = fk * ax + an * (ax - at_ * tm[0]) + at * at_ * tm[0]
            gy = fk * ay + an * (ay - at_ * tm[1]) + at * at_ * tm[1]
            gz = fk * az + an * (az - at_ * tm[2]) + at * at_ * tm[2]
        fo[0], fo[1], fo[2] = fd0 + gx, fd1 + gy, fd2 + gz
        # the node mass matrices (mass and added mass about the midpoint tangent) times v1 - v0
        for a in range(3):
            for b in range(3):
                Ms[a, b] = da * tm[a] * tm[b]
            Ms[a, a] += half_m + an
        for k in (j, j + 1):
            if 1 <= k <= n - 2:
                i = k - 1
                sg = 1.0 if k == j else -1.0
                w0, w1, w2 = v1[k, 0] - v0[k, 0], v1[k, 1] - v0[k, 1], v1[k, 2] - v0[k, 2]
                for a in range(3):
                    R[i, a] += Ms[a, 0] * w0 + Ms[a, 1] * w1 + Ms[a, 2] * w2 - h * (sg * P[a] + fo[a])
                    if jac:
                        for b in range(3):
                            Dg[i, a, b] += Ms[a, b]
        if not jac:
            continue
        # B = d P / d v1_{j+1} = (h/2) d(T_e e)/d d1 + damping, d(T_e e)/d d1 = e gT t1^T + T_e (I - e t1^T) / (l0 + l1)
        for a in range(3):
            for b in range(3):
                B[a, b] = 0.5 * h * (e[a] * gT * t1[b] + Te * (((1.0 if a == b else 0.0) - e[a] * t1[b]) / ls))
                if damped:
                    B[a, b] += 0.5 * cd / l0 * e[a] * e[b]
        # the drag's derivative: a node's half of the drag by v_r is kn (P_n + n n^T / vn^2) + 2 kt t t^T; v_r by v1: -1/4
        nv[0], nv[1], nv[2] = nx, ny, nz
        iv2 = 1.0 / (vn * vn) if vn > 0.0 else 0.0
        for a in range(3):
            for b in range(3):
                q = ((1.0 if a == b else 0.0) - tm[a] * tm[b]) + nv[a] * nv[b] * iv2
                Dd[a, b] = -0.25 * (kn * q + 2.0 * kt * tm[a] * tm[b])
        ia, ib = j - 1, j  # rows of nodes j and j + 1 (free when 0 <= row < nf)
        for a in range(3):
            for b in range(3):
                if 0 <= ia < nf:  # node j: R_j -= h (P + drag): dP/dv1_j = -B, dP/dv1_{j+1} = B
                    Dg[ia, a, b] += h * B[a, b] - h * Dd[a, b]
                    if ib < nf:
                        Up[ia, a, b] += -h * B[a, b] - h * Dd[a, b]
                if 0 <= ib < nf:  # node j + 1: R_{j+1} -= h (-P + drag)
                    Dg[ib, a, b] += h * B[a, b] - h * Dd[a, b]
                    if ia >= 0:
                        Lo[ib, a, b] += -h * B[a, b] - h * Dd[a, b]


@njit
def _advance(x, v, a, f, T, vf, af, inertia, prm, p0, v0, pN, vN, h, n_sub):
    """n_sub steps of length h of the discrete-gradient midpoint scheme (Gonzalez 1996):
    x1 = x0 + h (v0 + v1) / 2, M (v1 - v0) = h F, F with the axial springs' discrete
    gradient (so the elastic and gravity-buoyancy energy is exact) and the other forces at
    the midpoint; solved for v1 by Newton's method (block-tridiagonal Jacobian). Node 0 moves
    from p0 at v0, node N from pN at vN (linear over the interval). Ends with x, v, a, f, T
    at the end (a: the last step's mean acceleration of the free nodes)."""
    n = x.shape[0]
    nf = n - 2
    for c in range(3):
        x[0, c], v[0, c], x[n - 1, c], v[n - 1, c] = p0[c], v0[c], pN[c], vN[c]
    if nf > 0:
        xo = x.copy()
        vo = v.copy()
        R = np.empty((nf, 3))
        Dg = np.empty((nf, 3, 3))
        Lo = np.empty((nf, 3, 3))
        Up = np.empty((nf, 3, 3))
        Cp = np.empty((nf, 3, 3))
        Si = np.empty((nf, 3, 3))
        dp = np.empty((nf, 3))
        dv = np.empty((nf, 3))
        _forces(x, v, vf, af, inertia, prm, f, a, T)  # the predictor's acceleration
        scale = 0.0
        for s in range(n_sub):
            tau = (s + 1) * h
            for i in range(n):
                for c in range(3):
                    xo[i, c] = x[i, c]
                    vo[i, c] = v[i, c]
            for c in range(3):
                x[0, c] = p0[c] + tau * v0[c]
                x[n - 1, c] = pN[c] + tau * vN[c]
            for i in range(1, n - 1):  # predictor: v1 = v0 + h a
                for c in range(3):
                    v[i, c] = vo[i, c] + h * a[i, c]
                    x[i, c] = xo[i, c] + 0.5 * h * (vo[i, c] + v[i, c])
            scale = 0.0
            for i in range(n):
                for c in range(3):
                    scale = max(scale, abs(vo[i, c]))
            prev = np.inf
            # Newton: converged when the remaining error the last correction predicts at the
            # observed contraction r (|dv| r / (1 - r), Hairer & Wanner IV.8) is below 1e-15 m/s
            # (relative to the speeds), or where rounding stops the corrections (below 1e-12)
            for it in range(30):
                # the Jacobian at the predictor, factored once per step (the chord method: the
                # first correction is Newton's, the next ones reuse it)
                _dg_residual(xo, vo, x, v, vf, af, inertia, prm, h, R, Dg, Lo, Up, it == 0)
                if it == 0:
                    _block_factor(Dg, Lo, Up, Si, Cp)
                _block_solve(Lo, Si, Cp, R, dv, dp)
                big = 0.0
                for i in range(nf):
                    for c in range(3):
                        v[i + 1, c] -= dv[i, c]
                        x[i + 1, c] = xo[i + 1, c] + 0.5 * h * (vo[i + 1, c] + v[i + 1, c])
                        big = max(big, abs(dv[i, c]))
                tol = 1e-15 * (1.0 + scale)
                r = big / prev
                if big == 0.0 or (it > 0 and ((r < 0.5 and big * r / (1.0 - r) <= tol) or (r >= 0.5 and big <= 1e3 * tol))):
                    break
                prev = big
            for i in range(1, n - 1):  # the next predictor's acceleration: this step's mean
                for c in range(3):
                    a[i, c] = (v[i, c] - vo[i, c]) / h
    else:  # one segment: no free node, the ends only
        for c in range(3):
            x[0, c] = p0[c] + n_sub * h * v0[c]
            x[n - 1, c] = pN[c] + n_sub * h * vN[c]
    _forces(x, v, vf, af, inertia, prm, f, a, T)


def evaluate(model: TetherModel, data: TetherData, v_f, a_f=None) -> TetherData:
    """Forces, accelerations and tensions at the data's state (written into ``data``) in the
    flow v_f and, if given, its acceleration a_f ((3,) or (N+1, 3) each)."""
    vf = _flow(model, v_f)
    _forces(data.x, data.v, vf, vf if a_f is None else _flow(model, a_f), a_f is not None, model.params(),
            data.f, data.a, data.T)
    return data


def _flow(model: TetherModel, v_f) -> np.ndarray:
    vf = np.asarray(v_f, dtype=float)
    if vf.shape == (3,):  # a uniform current: the seam where a flow field per node plugs in
        vf = np.broadcast_to(vf, (model.n_segments + 1, 3))
    return np.ascontiguousarray(vf)


def advance(model: TetherModel, data: TetherData, dt: float, *, anchor, anchor_velocity, attachment,
            attachment_velocity, v_f, a_f=None) -> TetherData:
    """Advance the cable by dt (s) with node 0 at ``anchor`` (3,) m moving at
    ``anchor_velocity`` (3,) m/s and node N at ``attachment`` (3,) moving at
    ``attachment_velocity`` (both linear over the interval, as held inputs of a
    co-simulation step), in the flow v_f ((3,) uniform or (N+1, 3) per node, m/s) held
    over dt, with its acceleration a_f (same shapes, m/s^2; None: no fluid inertia force).
    Substeps: ceil(dt / model.dt()) of equal length."""
    n_sub = max(1, int(math.ceil(dt / model.dt() - 1e-9)))
    vf = _flow(model, v_f)
    _advance(data.x, data.v, data.a, data.f, data.T, vf, vf if a_f is None else _flow(model, a_f),
             a_f is not None, model.params(),
             np.asarray(anchor, float), np.asarray(anchor_velocity, float), np.asarray(attachment, float),
             np.asarray(attachment_velocity, float), dt / n_sub, n_sub)
    return data


def set_ends(model: TetherModel, data: TetherData, anchor, attachment, v_f,
             anchor_velocity=(0.0, 0.0, 0.0), attachment_velocity=(0.0, 0.0, 0.0)) -> TetherData:
    """Put the end nodes at ``anchor`` / ``attachment`` (3,) m and evaluate the forces there."""
    data.x[0], data.x[-1] = anchor, attachment
    data.v[0], data.v[-1] = anchor_velocity, attachment_velocity
    return evaluate(model, data, v_f)


def energy(model: TetherModel, data: TetherData) -> float:
    """Mechanical energy (J) of the free nodes: kinetic 1/2 v^T M v with each node's mass
    matrix M (its mass and the added mass of its two half segments about their tangents, as
    the integrator has it), the gravity-buoyancy potential (NED: -w l0 z) and the elastic
    1/2 (EA / l0) (l - l0)^2 of the taut segments. The integrator keeps it exactly (to
    Newton's tolerance) without damping and drag when M is constant: no added mass or an
    isotropic one (C_an = C_at); with C_an != C_at, M changes with the tangents and the
    Morison model itself (M(x) a = F, without dM/dt) does not conserve it."""
    x, v = data.x, data.v
    d = np.diff(x, axis=0)
    ll = np.linalg.norm(d, axis=1)
    t = d / np.where(ll > 0, ll, 1.0)[:, None]
    am = 0.5 * model.fluid_density * math.pi * model.diameter ** 2 / 4 * model.l0
    half = 0.5 * model.mass_per_length * model.l0 + am * model.Can  # isotropic part, per half segment
    ke = 0.0
    for j in range(len(d)):  # each half segment's mass on its two nodes' velocities (free nodes only)
        for k in (j, j + 1):
            if 0 < k < len(x) - 1:
                vt = float(v[k] @ t[j])
                ke += 0.5 * (half * float(v[k] @ v[k]) + am * (model.Cat - model.Can) * vt * vt)
    w = model.wet_weight_per_length * model.l0
    pe = -w * (float(np.sum(x[1:-1, 2])) + 0.5 * (x[0, 2] + x[-1, 2]))
    s = np.maximum(ll - model.l0, 0.0)
    return ke + pe + 0.5 * model.EA / model.l0 * float(np.sum(s * s))


def end_force(data: TetherData) -> np.ndarray:
    """The cable's force (3,) N, world, on the attachment (node N) at the last evaluation."""
    return data.f[-1].copy()


def static_shape(model: TetherModel, anchor, attachment, v_f=(0.0, 0.0, 0.0), x_guess=None,
                 tol: float = 1e-9, max_iter: int = 100, continuation: bool = True) -> np.ndarray:
    """The equilibrium node positions (N+1, 3) m of the cable at rest between ``anchor`` and
    ``attachment`` in the steady flow v_f (the flow's drag on the resting cable): Newton's
    method with backtracking on the free nodes' force balance (the kernel's forces; the
    Jacobian: each segment's stiffness (EA/l0) t t^T + (T/l)(I - t t^T) and its drag's
    derivative by differences), started from a parabola of the cable's length sagging
    along the load. When Newton's method stalls (a stiff cable under a light load), it is
    continued in EA: solved for a soft cable (EA ten times the total load) and then for
    stiffer ones, each from the last shape, up to the cable's EA. ValueError when it does not converge (a cable
    with no load and slack has no unique equilibrium)."""
    from scipy.linalg import solve_banded

    n = model.n_segments + 1
    nf = n - 2
    pa, pb = np.asarray(anchor, float), np.asarray(attachment, float)
    vf = _flow(model, v_f)
    data = create_data(model)
    x = np.array(_sag_guess(model, pa, pb, vf) if x_guess is None else x_guess, dtype=float)
    x[0], x[-1] = pa, pb
    prm = model.params()
    if nf == 0:
        return x

    def resid(xx):
        data.x[:] = xx
        data.v[:] = 0.0
        _forces(data.x, data.v, vf, vf, False, prm, data.f, data.a, data.T)
        return data.f[1:-1].ravel().copy()

    def seg_drag(d):  # (N, 3) drag on each resting segment of chord d
        ll = np.linalg.norm(d, axis=1)[:, None]
        t = d / ll
        vr = 0.5 * (vf[:-1] + vf[1:])
        vt = np.sum(vr * t, axis=1)[:, None]
        vn = vr - vt * t
        return 0.5 * model.fluid_density * model.diameter * ll * (
            model.Cdn * np.linalg.norm(vn, axis=1)[:, None] * vn + math.pi * model.Cdt * np.abs(vt) * vt * t)

    thr = tol * max(1.0, 0.1 * model.EA)  # N: a thousandth of a micro-strain's tension at the default tol
    r = resid(x)
    for _ in range(max_iter):
        if np.max(np.abs(r)) < thr:
            break
        d = np.diff(x, axis=0)
        ll = np.linalg.norm(d, axis=1)
        t = d / ll[:, None]
        ten = np.where(ll > model.l0, model.EA * (ll - model.l0) / model.l0, 0.0)
        K = ((np.where(ll > model.l0, model.EA / model.l0, 1e-6 * model.EA / model.l0))[:, None, None]
             * t[:, :, None] * t[:, None, :] + (ten / ll)[:, None, None] * (np.eye(3) - t[:, :, None] * t[:, None, :]))
        Ks = K.copy()  # the springs alone
        g0 = seg_drag(d)
        eps = 1e-7 * max(model.l0, 1e-3)
        for c in range(3):  # dF/dd of the segment force on node j: K + D/2 (drag split half-half)
            dp = d.copy()
            dp[:, c] += eps
            K[:, :, c] += 0.5 * (seg_drag(dp) - g0) / eps
        J = np.zeros((3 * nf, 3 * nf))
        for j in range(n - 1):  # segment j: nodes j, j+1 (free node i sits at rows 3(i-1))
            A = K[j]  # d(load on node j)/dd = spring + drag/2
            B = A - 2.0 * Ks[j]  # d(load on node j+1)/dd = -spring + drag/2
            for (node, Md) in ((j, A), (j + 1, B)):
                if 1 <= node <= n - 2:
                    r0 = 3 * (node - 1)
                    if 1 <= j + 1 <= n - 2:
                        J[r0:r0 + 3, 3 * j:3 * j + 3] += Md
                    if 1 <= j <= n - 2:
                        J[r0:r0 + 3, 3 * (j - 1):3 * (j - 1) + 3] -= Md
        ab = _banded(J, 5)  # block tridiagonal: bandwidth 5 (a banded solve, no multi-threaded BLAS)

        def newton_step(rr):
            try:
                return -solve_banded((5, 5), ab, rr)
            except (np.linalg.LinAlgError, ValueError):
                return -np.linalg.lstsq(J, rr, rcond=None)[0]
        dx = newton_step(r)
        # Deuflhard's affine-invariant damping: accept lam when the simplified Newton
        # correction shrinks (the residual's norm is a poor merit: axial rows dominate it)
        lam, dn = 1.0, np.linalg.norm(dx)
        while True:
            xt = x.copy()
            xt[1:-1] += lam * dx.reshape(nf, 3)
            rt = resid(xt)
            if np.all(np.isfinite(rt)) and (np.linalg.norm(newton_step(rt)) < (1 - 0.25 * lam) * dn
                                            or lam < 1e-4):
                break
            lam *= 0.5
        x, r = xt, rt
    res = float(np.max(np.abs(r)))
    if not np.isfinite(res) or res > 100.0 * thr:
        if continuation and x_guess is None:  # continuation in EA: a soft cable first, then stiffer
            load = model.length * (abs(model.wet_weight_per_length) + 0.5 * model.fluid_density * model.diameter
                                   * model.Cdn * float(np.max(np.sum(vf * vf, axis=1))))
            ea = min(model.EA, max(10.0 * load, 1e-6 * model.EA))
            xs = None
            while True:
                xs = static_shape(dataclasses.replace(model, EA=ea), pa, pb, vf, xs, tol, max_iter,
                                  continuation=False)
                if ea >= model.EA:
                    return xs
                ea = min(model.EA, ea * 3.0)
        raise ValueError(f"tether: no static equilibrium found (largest force residual {res:.3g} N)")
    return x


def _banded(J, b):
    n = J.shape[0]
    ab = np.zeros((2 * b + 1, n))
    for k in range(-b, b + 1):  # diagonal k (above: k > 0) into row b - k
        dg = np.diagonal(J, k)
        if k >= 0:
            ab[b - k, k:] = dg
        else:
            ab[b - k, :n + k] = dg
    return ab


def _sag_guess(model, pa, pb, vf) -> np.ndarray:
    """A parabola of arc length ~1.02 L between the ends, sagging along the load."""
    n = model.n_segments + 1
    chord = pb - pa
    dist = float(np.linalg.norm(chord))
    load = np.array([0.0, 0.0, model.wet_weight_per_length]) + 0.5 * model.fluid_density * model.diameter \
        * model.Cdn * np.linalg.norm(vf[0]) * vf[0]
    e = chord / dist if dist > 0 else np.array([1.0, 0.0, 0.0])
    side = load - np.dot(load, e) * e
    if np.linalg.norm(side) < 1e-12:
        side = np.array([0.0, 0.0, 1.0]) - e[2] * e
        if np.linalg.norm(side) < 1e-12:
            side = np.array([1.0, 0.0, 0.0])
    side /= np.linalg.norm(side)
    u = np.linspace(0.0, 1.0, 801)
    target = max(model.length * (1.0 + 1e-3), dist * (1.0 + 1e-6))
    lo, hi = 0.0, target
    for _ in range(60):  # the sag whose parabola has the target length
        s = 0.5 * (lo + hi)
        pts = pa + np.outer(u, chord) + np.outer(4 * s * u * (1 - u), side)
        ln = float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))
        lo, hi = (s, hi) if ln < target else (lo, s)
    pts = pa + np.outer(u, chord) + np.outer(4 * lo * u * (1 - u), side)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
    si = np.linspace(0.0, arc[-1], n)  # nodes equally spaced in arc length: every segment taut
    return np.stack([np.interp(si, arc, pts[:, c]) for c in range(3)], axis=1)
