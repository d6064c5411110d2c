"""Arm control modes as types: how one arm of a scenario is controlled.

Each mode is a class that owns what differs between modes: which keys it reads from the
scenario file (``arms.<arm>``), its joint references (given, held, or from the inverse
kinematics of an end-effector reference), its controller units and their connections
in co-simulation, and the reference signals it records. The rest of the scenario layer
(reader, sampled controller, monolithic runner, co-simulation wiring, summaries) asks the
arm's mode (``ArmControlSpec.control``) and never compares mode names.

    passive  tau = 0, no controller
    joint    joint PID on given joint references (the paper's 6.4 / 6.5)
    task     joint PID on the IK of an end-effector reference (6.6; pose for >= 6 joints)

A new mode is a subclass (usually of ``JointMode``) in its own module plus ``register``:
see ``hold_mode.py``. Units and connections are plain tuples, (kind, instance name,
data) and (source unit, variable, destination unit, variable), so that this package
needs neither the FMU builder nor the master.
"""
from __future__ import annotations

import numpy as np

from uvmms_physics.layout import sl_q

from . import signal_names as sn
from .feedforward import GravityFeedforward, equilibrium_integral
from .joint_pid import JointPID
from .references import Constant
from .task_space import MIN_POSE_JOINTS, ORIENTATION_AXES, POSITION_AXES, TaskSpaceReference

__all__ = ["ArmMode", "PassiveMode", "JointMode", "TaskMode", "register", "arm_mode", "arm_mode_names", "TASK_AXES"]

TASK_AXES = POSITION_AXES + ORIENTATION_AXES  # end-effector reference keys (orientation: >= 6 joints)
# the keys of ``arms.<arm>`` besides ``mode`` (``feedback``: read by uvmms_sensors.config)
ALL_OPTIONS = ("gains", "effort_limit", "reference", "ik", "feedforward", "start", "feedback")
NO_LIMIT = 1e30  # "no limit" in FMU start values (XML doubles cannot be inf); = fmus.manipulator.slave.NO_LIMIT (tested)


def _finite(a) -> list[float]:
    return [max(-NO_LIMIT, min(NO_LIMIT, float(x))) for x in a]


class ArmMode:
    """How one arm is controlled. Subclasses set ``name`` and override what differs."""

    name = ""
    controlled = True  # a joint controller drives the arm (False: its joint torques are exactly zero)
    task_space = False  # its joint references come from the IK of an end-effector reference
    options: tuple[str, ...] = ()  # the keys of ``arms.<arm>`` it reads besides ``mode``

    def unused(self, key: str) -> str:
        """The message for a key of ``arms.<arm>`` that this mode does not read."""
        return f"not used by a {self.name!r} arm"

    # -- the scenario file ----------------------------------------------------------------
    def read(self, rd, am: dict, path: str, name: str, L: int) -> dict:
        """The mode's own fields of ``ArmControlSpec`` from the arm's mapping ``am``
        (references, IK options); problems go to ``rd.bad``."""
        return {}

    def complete(self, spec, model, x0):
        """The spec once the initial state x0 is known (e.g. a reference that depends on it)."""
        return spec

    # -- references and controllers (monolithic and FMUs) ---------------------------------
    def reference_at(self, spec, t: float, task=None) -> tuple[np.ndarray, np.ndarray]:
        raise ValueError(f"arm {spec.name!r} is {self.name}: it has no reference")

    def constant_reference(self, spec) -> tuple[np.ndarray, np.ndarray] | None:
        """(q_ref, qd_ref) when the mode's joint reference is the same at every t (the
        sampled controller then evaluates it once), else None (evaluate per sample)."""
        return None

    def build_pid(self, spec, model=None, x0=None) -> JointPID | None:
        return None

    def open_loop_torque(self, spec, t: float) -> np.ndarray | None:
        """(L,) joint torques given directly at t (an open-loop mode), or None."""
        return None

    def initial_integral(self, spec, model, x0) -> np.ndarray | None:
        return None

    def build_feedforward(self, spec, model) -> GravityFeedforward | None:
        return None

    def build_task(self, spec, model, q0=None) -> TaskSpaceReference | None:
        return None

    # -- co-simulation ---------------------------------------------------------------------
    def references_entry(self, spec, model, x0) -> dict | None:
        """This arm's data for the references unit (None: it has no reference)."""
        return None

    def unit_names(self, spec) -> list[str]:
        """The instance names of the arm's controller units (replaceable by a user's FMU)."""
        return []

    def controller_units(self, spec, model, x0, system: dict) -> list[tuple[str, str, dict]]:
        """(kind, instance name, data) of the arm's controller units."""
        return []

    def connections(self, spec, L: int, *, measured_to_references: bool = True) -> list[tuple[str, str, str, str]]:
        """(source unit, variable, destination unit, variable) of the arm's controller units."""
        return []

    def reference_signals(self, spec, L: int) -> list[str]:
        """The variables of the references unit recorded for this arm (``references`` group)."""
        return []


class PassiveMode(ArmMode):
    name = "passive"
    controlled = False

    def unused(self, key: str) -> str:
        return "not used by a passive arm (its joint torques are exactly zero)"


class JointMode(ArmMode):
    """A joint PID (``JointPID``) on joint references q_ref(t), qd_ref(t)."""

    name = "joint"
    options = ("gains", "effort_limit", "reference", "feedforward", "start", "feedback")

    def unused(self, key: str) -> str:
        return "only a 'task' arm uses inverse kinematics" if key == "ik" else super().unused(key)

    def allowed_keys(self, L: int) -> tuple[str, ...]:
        """The keys ``arms.<arm>.reference`` may have."""
        return tuple(sn.joint_key(j) for j in range(1, L + 1))

    def required_keys(self, L: int) -> tuple[str, ...]:
        return self.allowed_keys(L)

    def reference_keys(self, rd, rm, path: str, name: str, L: int) -> tuple[str, ...]:
        """The references to read, in order, given the mapping ``rm`` (None: missing)."""
        return self.allowed_keys(L)

    def read(self, rd, am, path, name, L) -> dict:
        ro = am.get("reference")
        rm = rd.mapping(ro, f"{path}.reference", (), self.allowed_keys(L)) if ro is not None else None
        if ro is None:
            rd.bad(f"{path}.reference", f"missing reference: a {self.name!r} arm needs {list(self.required_keys(L))}")
        keys = self.reference_keys(rd, rm, path, name, L)
        refs = []
        for kk in keys:
            if rm is not None and kk not in rm and kk not in ORIENTATION_AXES:
                rd.bad(f"{path}.reference.{kk}", f"missing reference for {kk!r} (a {self.name!r} arm needs {list(keys)})")
            refs.append(rd.reference(rm[kk], f"{path}.reference.{kk}") if rm is not None and kk in rm else Constant(0.0))
        return self.reference_fields(tuple(refs))

    def reference_fields(self, refs: tuple) -> dict:
        return {"joint_reference": refs}

    def reference_at(self, spec, t, task=None):
        return (np.array([r.value(t) for r in spec.joint_reference]),
                np.array([r.rate(t) for r in spec.joint_reference]))

    def constant_reference(self, spec):
        # only this class's reference_at is known to read joint_reference alone
        if type(self).reference_at is JointMode.reference_at and all(type(r) is Constant
                                                                     for r in spec.joint_reference):
            return tuple(np.ascontiguousarray(v, dtype=float) for v in self.reference_at(spec, 0.0))
        return None

    def initial_integral(self, spec, model, x0):
        """I_0 of the PID: None (zero) unless ``start: equilibrium``."""
        if spec.start != "equilibrium":
            return None
        return equilibrium_integral(spec.ki, spec.static_torque(model, x0), spec.feedforward == "gravity")[0]

    def build_pid(self, spec, model=None, x0=None):
        return JointPID(spec.kp, spec.ki, spec.kd, spec.effort_limit, integral=self.initial_integral(spec, model, x0))

    def build_feedforward(self, spec, model):
        return GravityFeedforward(model, spec.index) if spec.feedforward == "gravity" else None

    # -- co-simulation ---------------------------------------------------------------------
    references_kind = "joint"  # what the references unit computes for the arm: "joint" | "task"

    def references_entry(self, spec, model, x0):
        sl = model.arm_slice(spec.index)
        entry = {"name": spec.name, "index": spec.index, "mode": self.references_kind,
                 "joint_types": [j.type for j in model.spec.arms[spec.index].joints],
                 "q0": x0[sl_q(0, sl.start, sl.stop)].tolist(), "ik_options": dict(spec.ik_options)}
        if self.task_space:
            entry["task_reference"] = [r.to_dict() for r in spec.task_reference]
        else:
            entry["joint_reference"] = [r.to_dict() for r in spec.joint_reference]
        return entry

    def unit_names(self, spec):
        return [controller_name(spec.name)]

    def controller_units(self, spec, model, x0, system):
        jc = {"joint_types": [j.type for j in model.spec.arms[spec.index].joints], "kp": spec.kp.tolist(),
              "ki": spec.ki.tolist(), "kd": spec.kd.tolist(), "effort_limit": _finite(spec.effort_limit)}
        I0 = self.initial_integral(spec, model, x0)
        if I0 is not None:
            jc["integral0"] = I0.tolist()
        if spec.feedforward == "gravity":
            jc.update(feedforward="gravity", arm_index=spec.index, system=system)
        return [("joint_controller", controller_name(spec.name), jc)]

    def connections(self, spec, L, *, measured_to_references=True):
        arm, jc, ref = spec.name, controller_name(spec.name), sn.REFERENCES
        cons = []
        if self.task_space and measured_to_references:  # the measured joints, for the end-effector error
            cons += [(arm, f"q_{l}", ref, sn.measured_joint(arm, l)) for l in range(1, L + 1)]
        if spec.feedforward == "gravity":  # the vehicle attitude, for the static torques
            cons += [("vehicle", f"Q_{i}", jc, f"Q_{i}") for i in (1, 2, 3, 4)]
        for l in range(1, L + 1):
            cons += [(ref, sn.joint_reference(arm, l), jc, f"q_d_{l}"),
                     (ref, sn.joint_reference_rate(arm, l), jc, f"qd_d_{l}"),
                     (arm, f"q_{l}", jc, f"q_{l}"), (arm, f"qd_{l}", jc, f"qd_{l}"),
                     (jc, f"tau_{l}", arm, f"tau_{l}")]
        return cons

    def reference_signals(self, spec, L):
        return [sn.joint_reference(spec.name, l) for l in range(1, L + 1)]


class TaskMode(JointMode):
    """The joint PID on the IK of an end-effector reference x y z [roll pitch yaw] in A_k."""

    name = "task"
    task_space = True
    options = ALL_OPTIONS
    references_kind = "task"

    def allowed_keys(self, L):
        return TASK_AXES

    def required_keys(self, L):
        return POSITION_AXES

    def reference_keys(self, rd, rm, path, name, L):
        """x y z, and roll pitch yaw all or none (arms of >= MIN_POSE_JOINTS joints)."""
        given = [ax for ax in ORIENTATION_AXES if rm is not None and ax in rm]
        if given and L < MIN_POSE_JOINTS:
            rd.bad(f"{path}.reference.{given[0]}", f"an end-effector orientation needs an arm of at least "
                                                   f"{MIN_POSE_JOINTS} joints, {name!r} has {L}: give x y z only")
        if given and len(given) < 3 and L >= MIN_POSE_JOINTS:
            missing = [ax for ax in ORIENTATION_AXES if ax not in given]
            rd.bad(f"{path}.reference.{missing[0]}", f"missing reference for {missing[0]!r}: an orientation "
                                                     f"needs roll, pitch and yaw (given: {given})")
        return TASK_AXES if given and L >= MIN_POSE_JOINTS else POSITION_AXES

    def read(self, rd, am, path, name, L):
        fields = super().read(rd, am, path, name, L)
        ik_opts = {}
        if "ik" in am:
            im = rd.mapping(am["ik"], f"{path}.ik", (), ("damping", "tol", "max_iter", "max_step")) or {}
            for kk in ("damping", "tol", "max_step"):
                if kk in im:
                    ik_opts[kk] = rd.number(im[kk], f"{path}.ik.{kk}", positive=True)
            if "max_iter" in im:
                v = im["max_iter"]
                if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                    rd.bad(f"{path}.ik.max_iter", f"expected a positive integer, got {v!r}")
                else:
                    ik_opts["max_iter"] = v
        return {**fields, "ik_options": ik_opts}

    def reference_fields(self, refs):
        return {"task_reference": refs}

    def reference_at(self, spec, t, task=None):
        if task is None:
            raise ValueError(f"arm {spec.name!r} is a task-space arm: pass its TaskSpaceReference")
        sample = task.evaluate(t)
        return sample.q_ref, sample.qd_ref

    def build_task(self, spec, model, q0=None):
        return TaskSpaceReference(model, spec.index, spec.task_reference, q0=q0, ik_options=spec.ik_options)

    def reference_signals(self, spec, L):
        return super().reference_signals(spec, L) + [
            n for names in sn.task_signals(spec.name, spec.has_orientation).values() for n in names]


def controller_name(arm: str) -> str:
    """The instance name of an arm's joint controller unit."""
    return f"{arm}_controller"


_REGISTRY: dict[str, ArmMode] = {}


def register(mode: ArmMode) -> ArmMode:
    """Make ``mode`` available as ``arms.<arm>.mode: <mode.name>`` in scenario files."""
    if not mode.name or mode.name in _REGISTRY:
        raise ValueError(f"arm mode name {mode.name!r} is empty or already registered")
    _REGISTRY[mode.name] = mode
    return mode


def arm_mode(name: str) -> ArmMode:
    try:
        return _REGISTRY[name]
    except KeyError:
        raise ValueError(f"unknown arm mode {name!r}; expected one of {arm_mode_names()}") from None


def arm_mode_names() -> list[str]:
    return list(_REGISTRY)


for _m in (PassiveMode(), JointMode(), TaskMode()):
    register(_m)
