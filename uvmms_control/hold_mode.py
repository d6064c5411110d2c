"""Arm mode ``hold``: the joint PID holds the arm's initial pose, q_ref = q(t_0), qd_ref = 0.

The example of a new arm mode: a ``JointMode`` whose references come from the initial
state instead of the file. Everything else (the PID, ``effort_limit``, ``feedforward``,
``start: equilibrium``, the joint controller unit and its connections, the recorded
references) is the joint mode's.

    arms:
      arm1: {mode: hold, gains: {kp: [...], ki: [...], kd: [...]}}
"""
from __future__ import annotations

from dataclasses import replace

from uvmms_physics.layout import sl_q

from .arm_modes import JointMode, register
from .references import Constant


class HoldMode(JointMode):
    name = "hold"
    options = ("gains", "effort_limit", "feedforward", "start", "feedback")

    def unused(self, key: str) -> str:
        if key == "reference":
            return "a 'hold' arm holds its initial pose (initial_state.arms): it takes no reference"
        return super().unused(key)

    def read(self, rd, am, path, name, L) -> dict:
        return {}  # its reference is set once the initial state is known

    def complete(self, spec, model, x0):
        sl = model.arm_slice(spec.index)
        return replace(spec, joint_reference=tuple(Constant(float(q)) for q in x0[sl_q(0, sl.start, sl.stop)]))


register(HoldMode())
