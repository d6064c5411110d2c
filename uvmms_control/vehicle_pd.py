"""Vehicle pose controller of the paper's Figure 10 (Table 4 gains), as read in the notes.

    eta     = [x, y, z, phi, theta, psi]      world (NED) position of O_0 and ZYX Euler angles
    e       = [p_d - p ; angle_error(Theta_d, Theta)]                        (6,)
    e_dot   = [p_d' - R v ; Theta_d' - T(Theta) omega]                       (6,)
    w^n     = mask * (K_P e + K_D e_dot)          "world" wrench: [force (3); Euler moment (3)]
    f_b     = R^T w^n[:3]                         force into vehicle axes (R = R_0^n)
    n_b     = T(Theta)^T w^n[3:]                  moment into vehicle axes (NOT R^T: notes)
    u       = sat(T^+ [f_b; n_b], u_min, u_max)   thruster forces (N), T = T(alpha) of eq. (38)

The last line is the paper's allocation (``allocation="pseudo-inverse"``, the default);
``allocation="bounded"`` instead solves min |T u - [f_b; n_b]|^2 with u_min <= u <= u_max
(``uvmms_control.allocation``), which keeps the produced wrench as near the demand as the
limits allow. Either way ``alloc_residual = T u - [f_b; n_b]`` (rows Fx Fy Fz Mx My Mz)
is what the thrusters fail to produce; it is 0 (to rounding) when the demand is reachable
and, with ``bounded``, non-zero only when no thruster forces within the limits produce it.

T(Theta) is Fossen's Euler-rate matrix, Theta_dot = T(Theta) omega. Mapping the Euler
moment with R^T instead feeds the roll/pitch loops through the yaw angle and becomes
positive feedback past |yaw| = 90 deg (paper notes, Control); T^T is the map that makes
the PD a gradient of the Euler-angle error (virtual work: n_b . omega = n . Theta_dot).

Mode ``"world_depth"`` (scenario 6.5): only the world-frame vertical force is produced,
F_z^n = K_P,z e_z + K_D,z e_z', the other five world components are zero; it is rotated
into the body frame (f_b = R^T [0, 0, F_z^n], n_b = 0) and allocated as usual. This is the
same as mode ``"full"`` with ``dof_mask = [F, F, T, F, F, F]``, because the mask acts on
world-frame components; the named mode exists so scenario files say what they mean.

The controller is memoryless: ``get_state()`` returns an empty array.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .allocation import ALLOCATIONS, make_allocation
from .control_kernels import vehicle_pd_pinv
from .references import angle_error

__all__ = ["VehiclePD", "VehiclePDOutput", "euler_rate_matrix", "rpy_from_quat", "rot_from_quat",
           "TABLE4_KP", "TABLE4_KD", "MODES", "ALLOCATIONS"]


def _f(a) -> np.ndarray:
    """``a`` as the C-contiguous float64 array the compiled law takes."""
    return np.ascontiguousarray(a, dtype=float)


TABLE4_KP = np.array([300.0, 500.0, 300.0, 300.0, 300.0, 300.0])  # x y z roll pitch yaw (Table 4, SI)
TABLE4_KD = np.full(6, 100.0)
MODES = ("full", "world_depth")


def rot_from_quat(Q: np.ndarray) -> np.ndarray:
    """R_0^n (3,3) of a unit quaternion (w, x, y, z), vehicle to world."""
    w, x, y, z = Q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def rpy_from_quat(Q: np.ndarray) -> np.ndarray:
    """Roll, pitch, yaw (rad, ZYX, eq. 12) of a unit quaternion (w, x, y, z)."""
    R = rot_from_quat(Q)
    return np.array([math.atan2(R[2, 1], R[2, 2]), -math.asin(min(1.0, max(-1.0, R[2, 0]))),
                     math.atan2(R[1, 0], R[0, 0])])


def euler_rate_matrix(rpy: np.ndarray) -> np.ndarray:
    """Fossen's T(Theta) (3,3): [phi', theta', psi'] = T(Theta) omega, omega in body axes.
    Singular at pitch = +-90 deg."""
    phi, theta = rpy[0], rpy[1]
    sf, cf = math.sin(phi), math.cos(phi)
    ct, tt = math.cos(theta), math.tan(theta)
    return np.array([[1.0, sf * tt, cf * tt],
                     [0.0, cf, -sf],
                     [0.0, sf / ct, cf / ct]])


@dataclass(frozen=True)
class VehiclePDOutput:
    thrust: np.ndarray  # (n,) N, saturated thruster forces
    wrench_world: np.ndarray  # (6,) [force (N, world); Euler moment (N m)] after the mask
    wrench_body_cmd: np.ndarray  # (6,) [n; f] commanded body wrench at O_0 (before saturation)
    wrench_body: np.ndarray  # (6,) [n; f] body wrench the saturated thrusters produce (T u)
    error: np.ndarray  # (6,) pose error e
    error_rate: np.ndarray  # (6,) e_dot
    saturated: np.ndarray  # (n,) bool: pseudo-inverse: clipped; bounded: at a limit
    alloc_residual: np.ndarray  # (6,) T u - [f_b; n_b], rows Fx Fy Fz Mx My Mz (N, N m)


class VehiclePD:
    """PD pose controller with thruster allocation within the per-thruster limits.

    Args:
        thruster_matrix: (6, n) T(alpha), rows Fx Fy Fz Mx My Mz (``model.thruster_matrix``).
        kp, kd: (6,) gains for [x, y, z, roll, pitch, yaw] (N/m, N s/m, N m/rad, N m s/rad).
            Defaults: Table 4.
        thrust_min, thrust_max: (n,) or scalar, N. Defaults: no limit.
        dof_mask: (6,) bool, the DOF controlled (others get zero world wrench).
        mode: "full" or "world_depth" (then ``dof_mask`` must be z only or omitted).
        allocation: "pseudo-inverse" (the paper's: T^+ w, then clipping) or "bounded"
            (bounded least squares, ``uvmms_control.allocation.BoundedAllocation``).
    """

    def __init__(self, thruster_matrix, kp=TABLE4_KP, kd=TABLE4_KD, thrust_min=-np.inf, thrust_max=np.inf,
                 dof_mask=None, mode: str = "full", allocation: str = "pseudo-inverse"):
        T = np.array(thruster_matrix, dtype=float)
        if T.ndim != 2 or T.shape[0] != 6 or T.shape[1] < 1:
            raise ValueError(f"thruster_matrix: expected shape (6, n), got {T.shape}")
        n = T.shape[1]
        if np.linalg.matrix_rank(T) < 6:
            raise ValueError("thruster_matrix: rank < 6, the thrusters cannot produce every body wrench")
        if mode not in MODES:
            raise ValueError(f"Unknown mode {mode!r}. Must be one of {', '.join(repr(m) for m in MODES)}.")
        z_only = np.array([False, False, True, False, False, False])
        if dof_mask is None:
            mask = z_only if mode == "world_depth" else np.ones(6, dtype=bool)
        else:
            mask = np.array(dof_mask, dtype=bool)
            if mask.shape != (6,):
                raise ValueError(f"dof_mask: expected 6 booleans, got shape {mask.shape}")
            if mode == "world_depth" and not np.array_equal(mask, z_only):
                raise ValueError("dof_mask: mode 'world_depth' controls z only; omit dof_mask or give "
                                 "[false, false, true, false, false, false]")
        self.allocator = make_allocation(allocation, T, thrust_min, thrust_max)
        self.allocation = allocation
        self.T = self.allocator.T
        self.T_pinv = self.allocator.T_pinv  # (n, 6)
        self.n_thrusters = n
        self.kp = self._six(kp, "kp")
        self.kd = self._six(kd, "kd")
        self.thrust_min = self.allocator.u_min
        self.thrust_max = self.allocator.u_max
        self.mode = mode
        self.dof_mask = mask
        self._m = mask.astype(float)

    @staticmethod
    def _six(v, name):
        a = np.broadcast_to(np.asarray(v, dtype=float), (6,)).copy()
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{name}: expected 6 finite gains, got {a}")
        return a

    # -- state (none: a PD is memoryless) -------------------------------------------------
    def get_state(self) -> np.ndarray:
        return np.zeros(0)

    def set_state(self, state) -> None:
        if np.asarray(state).size != 0:
            raise ValueError("VehiclePD has no state; expected an empty array")

    def reset(self) -> None:
        pass

    # -- control law ----------------------------------------------------------------------
    def evaluate(self, p, Q, nu, eta_ref, eta_ref_rate) -> VehiclePDOutput:
        """Full evaluation with diagnostics.

        Args:
            p: (3,) m, O_0 in the world. Q: (4,) unit quaternion (w, x, y, z), vehicle to world.
            nu: (6,) body twist [omega (rad/s); v (m/s)] in vehicle axes at O_0.
            eta_ref: (6,) [x, y, z (m); roll, pitch, yaw (rad)] reference.
            eta_ref_rate: (6,) its analytic time derivative.
        """
        e, ed, w, w_b = self._law(p, Q, nu, eta_ref, eta_ref_rate)
        f_b, n_b = w_b[:3], w_b[3:]
        u = self.allocator.allocate(w_b)
        tw = self.T @ u
        saturated = self.allocator.saturated(u)
        return VehiclePDOutput(thrust=u, wrench_world=w, wrench_body_cmd=np.concatenate([n_b, f_b]),
                               wrench_body=np.concatenate([tw[3:], tw[:3]]), error=e, error_rate=ed,
                               saturated=saturated, alloc_residual=tw - w_b)

    def _law(self, p, Q, nu, eta_ref, eta_ref_rate):
        """(e, e_dot, w^n, [f_b; n_b]) of the module doc, in numpy (``evaluate``'s; the
        compiled ``control_kernels.vehicle_pd_pinv`` does the same operations: scenario
        6.4's free-swinging arms amplify a last-bit change to centimetres)."""
        R = rot_from_quat(np.asarray(Q, dtype=float))
        rpy = np.array([math.atan2(R[2, 1], R[2, 2]), -math.asin(min(1.0, max(-1.0, R[2, 0]))),
                        math.atan2(R[1, 0], R[0, 0])])
        Tt = euler_rate_matrix(rpy)
        nu = np.asarray(nu, dtype=float)
        ref = np.asarray(eta_ref, dtype=float)
        dref = np.asarray(eta_ref_rate, dtype=float)
        e = np.empty(6)
        e[:3] = ref[:3] - np.asarray(p, dtype=float)
        for i in range(3):
            e[3 + i] = angle_error(ref[3 + i], rpy[i])
        ed = np.empty(6)
        ed[:3] = dref[:3] - R @ nu[3:]
        ed[3:] = dref[3:] - Tt @ nu[:3]
        w = self._m * (self.kp * e + self.kd * ed)
        return e, ed, w, np.concatenate([R.T @ w[:3], Tt.T @ w[3:]])  # T rows are [F; M]

    def thrust_and_residual(self, p, Q, nu, eta_ref, eta_ref_rate) -> tuple[np.ndarray, np.ndarray]:
        """(thrust (n,) N, alloc_residual (6,)) as in :meth:`evaluate`, without the other
        diagnostics (the per-sample path of the monolithic controller and the controller
        FMU); with the pseudo-inverse allocation one compiled call of the same arithmetic
        (``control_kernels.vehicle_pd_pinv``)."""
        if self.allocation == "pseudo-inverse":
            a = self.allocator
            z, u, res = np.empty(self.n_thrusters), np.empty(self.n_thrusters), np.empty(6)
            vehicle_pd_pinv(_f(Q), _f(p), _f(nu), _f(eta_ref), _f(eta_ref_rate), self.kp, self.kd, self._m,
                            a.T_pinv, a.u_min, a.u_max, a.T, z, u, res)
            a._z = z  # as allocate() leaves it (saturated())
            return u, res
        w_b = self._law(p, Q, nu, eta_ref, eta_ref_rate)[3]
        u = self.allocator.allocate(w_b)
        return u, self.T @ u - w_b

    def thrust(self, p, Q, nu, eta_ref, eta_ref_rate) -> np.ndarray:
        """(n,) saturated thruster forces (N); arguments as in :meth:`evaluate`."""
        return self.evaluate(p, Q, nu, eta_ref, eta_ref_rate).thrust
