"""The paper's controllers as external controllers: the joint PID (Figure 10, Table 5) and
the vehicle PD with thruster allocation (Figure 10, Table 4), with the same classes and
arithmetic as the controller FMUs (``uvmms_control.JointPID``, ``uvmms_control.VehiclePD``),
so a lock-step run served by them equals the in-process run bit for bit.

    python -m uvmms_bridge.paper_clients ENDPOINT [ENDPOINT ...]

serves one controller on each endpoint, each set up from its own HELLO (a unit with
outputs ``tau_*`` is a joint controller, one with ``u_*`` the vehicle controller), and
exits 0 when every run completed, 1 otherwise.
"""
from __future__ import annotations

import sys

import numpy as np

from uvmms_control.joint_pid import JointPID
from uvmms_control.vehicle_pd import ALLOCATIONS, VehiclePD

from .client import Controller, serve

DOFS = ("x", "y", "z", "roll", "pitch", "yaw")
MODES = ("full", "world_depth")  # the vehicle controller FMU's ``mode`` parameter


def _indices(names, wanted):
    at = {n: i for i, n in enumerate(names)}
    missing = [w for w in wanted if w not in at]
    if missing:
        raise ValueError(f"no variable {missing[0]!r} (expected {', '.join(wanted)})")
    return np.array([at[w] for w in wanted])


class JointPIDClient(Controller):
    """The joint controller's variables: parameters kp_l, ki_l, kd_l, tau_max_l (and I0_l);
    inputs q_l, qd_l, q_d_l, qd_d_l; outputs tau_l (l = 1..L)."""

    def setup(self, unit, parameters, inputs, outputs, step):
        super().setup(unit, parameters, inputs, outputs, step)
        L = len(outputs)
        g = lambda p: [parameters[f"{p}_{l}"] for l in range(1, L + 1)]  # noqa: E731
        self.pid = JointPID(g("kp"), g("ki"), g("kd"), g("tau_max"),
                            integral=g("I0") if "I0_1" in parameters else None)
        if "Q_1" in inputs:
            raise ValueError(f"{unit}: gravity feed-forward is not served by this client")
        idx = lambda p: _indices(inputs, [f"{p}_{l}" for l in range(1, L + 1)])  # noqa: E731
        self.iq, self.iqd, self.iqr, self.iqdr = idx("q"), idx("qd"), idx("q_d"), idx("qd_d")
        self.out = _indices(outputs, [f"tau_{l}" for l in range(1, L + 1)])

    def outputs(self, t, u):
        y = np.empty(len(self.out))
        y[self.out] = self.pid.torque(u[self.iq], u[self.iqd], u[self.iqr], u[self.iqdr])
        return y

    def step(self, t, h, u):
        self.pid.advance(u[self.iq], u[self.iqr], h)


class VehiclePDClient(Controller):
    """The vehicle controller's variables: parameters kp_*, kd_*, control_*, mode,
    allocation, T_i_j, u_min_j, u_max_j; inputs p_i, Q_i, nu_i, eta_d_*, eta_d_dot_*;
    outputs u_j and alloc_residual_* (no state)."""

    def setup(self, unit, parameters, inputs, outputs, step):
        super().setup(unit, parameters, inputs, outputs, step)
        n = sum(1 for o in outputs if o.startswith("u_"))
        g = lambda names: np.array([parameters[x] for x in names])  # noqa: E731
        T = np.array([[parameters[f"T_{i}_{j}"] for j in range(1, n + 1)] for i in range(1, 7)])
        self.pd = VehiclePD(T, g([f"kp_{d}" for d in DOFS]), g([f"kd_{d}" for d in DOFS]),
                            g([f"u_min_{j}" for j in range(1, n + 1)]), g([f"u_max_{j}" for j in range(1, n + 1)]),
                            dof_mask=g([f"control_{d}" for d in DOFS]) > 0.5, mode=MODES[int(parameters["mode"])],
                            allocation=ALLOCATIONS[int(parameters["allocation"])])
        self.ip = _indices(inputs, ["p_1", "p_2", "p_3"])
        self.iQ = _indices(inputs, ["Q_1", "Q_2", "Q_3", "Q_4"])
        self.inu = _indices(inputs, [f"nu_{i}" for i in range(1, 7)])
        self.ir = _indices(inputs, [f"eta_d_{d}" for d in DOFS])
        self.ird = _indices(inputs, [f"eta_d_dot_{d}" for d in DOFS])
        self.ou = _indices(outputs, [f"u_{j}" for j in range(1, n + 1)])
        self.ores = _indices(outputs, [o for o in outputs if o.startswith("alloc_residual_")])

    def outputs(self, t, u):
        thrust, residual = self.pd.thrust_and_residual(u[self.ip], u[self.iQ], u[self.inu], u[self.ir], u[self.ird])
        y = np.empty(len(self.output_names))
        y[self.ou], y[self.ores] = thrust, residual
        return y


class PaperController(Controller):
    """The joint PID or the vehicle PD, chosen at HELLO by the unit's outputs."""

    def setup(self, unit, parameters, inputs, outputs, step):
        if "tau_1" in outputs:
            self.inner = JointPIDClient()
        elif "u_1" in outputs:
            self.inner = VehiclePDClient()
        else:
            raise ValueError(f"{unit}: neither a joint controller (tau_*) nor the vehicle controller (u_*)")
        self.inner.setup(unit, parameters, inputs, outputs, step)

    def outputs(self, t, u):
        return self.inner.outputs(t, u)

    def step(self, t, h, u):
        self.inner.step(t, h, u)


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if not argv or any("://" not in e for e in argv):
        print("usage: python -m uvmms_bridge.paper_clients ENDPOINT [ENDPOINT ...]", file=sys.stderr)
        return 2
    ended = serve({e: PaperController() for e in argv})
    return 0 if all(v == "completed" for v in ended.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
