"""Arm mode ``torque``: every joint's torque (N m; N for a prismatic joint) given as a
reference shape of time, open loop: no feedback, no saturation (the scenario's
``effort_limit`` is not applied; ``uvmms validate`` warns where a reference exceeds it).
The first check of an arm model: a joint torque step and the motion it gives.

    arms:
      arm1: {mode: torque, reference: {tau1: {type: step, value: 0.2, start: 1}, tau2: 0, tau3: 0}}

The value at each control sample t_k is held over the step, in the monolithic reference
and through the FMUs alike (unit ``<arm>_controller``, kind ``torque_profile``:
``fmus/controllers/torque_profile.py``).
"""
from __future__ import annotations

import numpy as np

from .arm_modes import JointMode, controller_name, register


class TorqueMode(JointMode):
    name = "torque"
    options = ("reference",)

    def unused(self, key: str) -> str:
        return "a 'torque' arm is open loop: it takes only its torque references" if key != "reference" \
            else super().unused(key)

    def allowed_keys(self, L: int) -> tuple[str, ...]:
        return tuple(f"tau{j}" for j in range(1, L + 1))

    def reference_fields(self, refs: tuple) -> dict:
        return {"torque_reference": refs}

    def reference_at(self, spec, t, task=None):
        raise ValueError(f"arm {spec.name!r} is open loop (mode torque): it has no joint reference")

    def constant_reference(self, spec):
        return None

    def build_pid(self, spec, model=None, x0=None):
        return None

    def build_feedforward(self, spec, model):
        return None

    def initial_integral(self, spec, model, x0):
        return None

    def open_loop_torque(self, spec, t: float) -> np.ndarray:
        return np.array([r.value(t) for r in spec.torque_reference])

    # -- co-simulation: one unit that plays the torques into the arm ------------------------
    def references_entry(self, spec, model, x0):
        return None

    def controller_units(self, spec, model, x0, system):
        return [("torque_profile", controller_name(spec.name),
                 {"joint_types": [j.type for j in model.spec.arms[spec.index].joints],
                  "profile": [r.to_dict() for r in spec.torque_reference]})]

    def connections(self, spec, L, *, measured_to_references=True):
        jc = controller_name(spec.name)
        return [(jc, f"tau_{l}", spec.name, f"tau_{l}") for l in range(1, L + 1)]

    def reference_signals(self, spec, L):
        return []


register(TorqueMode())
