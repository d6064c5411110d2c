"""The paper's joint PID (Figure 10, Table 5) as an external controller: the same class
and arithmetic as the joint controller FMU (``uvmms_control.JointPID``), so a lock-step run
served by it equals the in-process run bit for bit.

    python -m uvmms_bridge.paper_clients joint-pid ENDPOINT [ENDPOINT ...]

serves one arm's PID on each endpoint (each started from its own HELLO's gains), and
exits 0 when every run completed, 1 otherwise.
"""
from __future__ import annotations

import sys

import numpy as np

from uvmms_control.joint_pid import JointPID

from .client import Controller, serve


class JointPIDClient(Controller):
    """The joint controller's variables: parameters kp_l, ki_l, kd_l, tau_max_l; inputs
    q_l, qd_l, q_d_l, qd_d_l; outputs tau_l (l = 1..L)."""

    def setup(self, unit, parameters, inputs, outputs, step):
        super().setup(unit, parameters, inputs, outputs, step)
        L = len(outputs)
        g = lambda p: [parameters[f"{p}_{l}"] for l in range(1, L + 1)]  # noqa: E731
        self.pid = JointPID(g("kp"), g("ki"), g("kd"), g("tau_max"),
                            integral=g("I0") if f"I0_1" in parameters else None)
        at = {n: i for i, n in enumerate(inputs)}
        idx = lambda p: np.array([at[f"{p}_{l}"] for l in range(1, L + 1)])  # noqa: E731
        self.iq, self.iqd, self.iqr, self.iqdr = idx("q"), idx("qd"), idx("q_d"), idx("qd_d")
        if "Q_1" in at:
            raise ValueError(f"{unit}: gravity feed-forward is not served by this client")

    def outputs(self, t, u):
        return self.pid.torque(u[self.iq], u[self.iqd], u[self.iqr], u[self.iqdr])

    def step(self, t, h, u):
        self.pid.advance(u[self.iq], u[self.iqr], h)


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) < 2 or argv[0] != "joint-pid":
        print("usage: python -m uvmms_bridge.paper_clients joint-pid ENDPOINT [ENDPOINT ...]", file=sys.stderr)
        return 2
    ended = serve({e: JointPIDClient() for e in argv[1:]})
    return 0 if all(v == "completed" for v in ended.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
