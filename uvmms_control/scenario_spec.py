"""What a scenario file says, validated: ``Scenario`` and its parts (vehicle controller,
arm controllers, initial state, record), the format's constants, the grid rules and
``ScenarioFileError``. Read by ``scenario_reader``, run by ``sampled_controller`` and
``monolithic`` (and by the co-simulation in ``uvmms_cosim``)."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from uvmms_physics import coarse
from uvmms_physics.approach import Approach
from uvmms_physics.current import CurrentSampler
from uvmms_physics.layout import SL_Q, sl_q

from . import signal_names as sn
from .arm_modes import TASK_AXES, ArmMode, arm_mode
from .feedforward import GravityFeedforward
from .joint_pid import JointPID
from .references import Reference
from .task_space import TaskSpaceReference
from .vehicle_pd import VehiclePD


FORMAT = "uvmms-scenario/1"
VEHICLE_DOFS = ("x", "y", "z", "roll", "pitch", "yaw")
ARM_MODES = ("passive", "joint", "task")  # the built-in arm modes; arm_mode_names(): all registered
# Default control (= co-simulation macro) step. 1 ms: the Table 4 attitude loops are fast
# (K_D / J = 100 / 0.36 kg m^2 = 280 1/s about yaw with the joints free), and a sampled D
# term is stable only while K_D dt / J < 2 (measured: 10 ms diverges, see the docs).
DEFAULT_STEP_SIZE = 1e-3
DEFAULT_INTEGRATION_STEP = 1e-3
SIGNALS = ("vehicle.position", "vehicle.rpy", "vehicle.twist", "arms.q", "arms.qd", "arms.tau", "thrust",
           "thrust_wrench", "reactions", "references", "current")
_GRID_TOL = 1e-9  # relative tolerance of "is an integer multiple of step_size"


class ScenarioFileError(ValueError):
    """A scenario file is malformed. ``problems`` lists ``(field, message)`` pairs; ``str()``
    has one line ``file: field: message`` per problem."""

    def __init__(self, source: str, problems: list[tuple[str, str]]):
        self.source = source
        self.problems = problems
        super().__init__("\n".join(f"{source}: {f}: {m}" if f else f"{source}: {m}" for f, m in problems))


@dataclass(frozen=True)
class VehicleControlSpec:
    enabled: bool
    mode: str  # "full" | "world_depth"
    dof_mask: np.ndarray  # (6,) bool, x y z roll pitch yaw
    kp: np.ndarray  # (6,)
    kd: np.ndarray  # (6,)
    thrust_min: np.ndarray  # (n_thr,) N
    thrust_max: np.ndarray  # (n_thr,) N
    allocation: str = "pseudo-inverse"  # | "bounded" (bounded least squares)

    def build(self, model) -> VehiclePD:
        return VehiclePD(model.thruster_matrix, self.kp, self.kd, self.thrust_min, self.thrust_max,
                         dof_mask=self.dof_mask, mode=self.mode, allocation=self.allocation)


@dataclass(frozen=True)
class ArmControlSpec:
    name: str
    index: int  # 0-based arm index in the model
    mode: str  # a registered arm mode (arm_modes.py): "passive" | "joint" | "task" | ...
    kp: np.ndarray | None = None  # (L,)
    ki: np.ndarray | None = None
    kd: np.ndarray | None = None
    effort_limit: np.ndarray | None = None  # (L,) N m
    joint_reference: tuple[Reference, ...] | None = None  # (L,) mode "joint"
    task_reference: tuple[Reference, ...] | None = None  # x y z [roll pitch yaw] in A_k, mode "task"
    torque_reference: tuple[Reference, ...] | None = None  # (L,) N m or N, open loop, mode "torque"
    ik_options: dict = field(default_factory=dict)  # ArmIK keyword arguments
    feedforward: str = "none"  # | "gravity": static gravity and buoyancy torques added (feedforward.py)
    start: str = "rest"  # | "equilibrium": integrator preset to hold the initial pose

    @property
    def control(self) -> ArmMode:
        """The arm's mode (``arm_modes.py``): what it reads, builds, wires and records."""
        return arm_mode(self.mode)

    def reference_at(self, t: float, task: TaskSpaceReference | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(q_ref (L,), qd_ref (L,)) at t. A task arm needs its ``TaskSpaceReference``
        (warm-started: this advances the IK's state); a passive arm has none (raises)."""
        return self.control.reference_at(self, t, task)

    def task_reference_at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(p_ref (3,), p_ref_rate (3,)) m, m/s in A_k, for a task arm (position part)."""
        if self.task_reference is None:
            raise ValueError(f"arm {self.name!r} has no task-space reference")
        return (np.array([r.value(t) for r in self.task_reference[:3]]),
                np.array([r.rate(t) for r in self.task_reference[:3]]))

    @property
    def has_orientation(self) -> bool:
        return self.task_reference is not None and len(self.task_reference) == 6

    def static_torque(self, model, x0) -> np.ndarray:
        """(L,) the static joint torques at the initial state x0 (vehicle attitude, q)."""
        sl = model.arm_slice(self.index)
        return GravityFeedforward(model, self.index).torque(x0[SL_Q], x0[sl_q(0, sl.start, sl.stop)])

    def initial_integral(self, model, x0) -> np.ndarray | None:
        """I_0 of the PID: None (zero) unless ``start: equilibrium``."""
        return self.control.initial_integral(self, model, x0)

    def build_pid(self, model=None, x0=None) -> JointPID | None:
        return self.control.build_pid(self, model, x0)

    def build_feedforward(self, model) -> GravityFeedforward | None:
        return self.control.build_feedforward(self, model)

    def build_task(self, model, q0=None) -> TaskSpaceReference | None:
        return self.control.build_task(self, model, q0)


@dataclass(frozen=True)
class InitialStateSpec:
    position: np.ndarray  # (3,) m, world
    rpy: np.ndarray  # (3,) rad
    twist: np.ndarray  # (6,) [omega; v] body axes
    q: np.ndarray  # (nq,)
    qd: np.ndarray  # (nq,)


@dataclass(frozen=True)
class RecordSpec:
    interval: float  # s, a multiple of step_size
    signals: tuple[str, ...]


@dataclass(frozen=True, eq=False)
class Scenario:
    name: str
    description: str
    source: str  # the scenario file (or "<scenario>")
    system_path: Path
    model: Any  # uvmms_physics.Model
    start_time: float
    stop_time: float
    step_size: float  # control / communication step (co-simulation macro step)
    integration_step: float
    initial_state: InitialStateSpec
    vehicle_controller: VehicleControlSpec
    vehicle_reference: dict  # dof name -> Reference (Constant(0) where not given)
    arms: tuple[ArmControlSpec, ...]  # one per arm of the model, in model order
    record: RecordSpec
    unit_fmus: dict = field(default_factory=dict)  # controller unit name -> a user's FMU (co-simulation)
    current: Any = None  # uvmms_physics.current model (world frame), None: the system file's environment
    thrusters: Any = None  # uvmms_physics.thrusters.ThrusterModel, None: ideal thrusters (the paper's)
    approach: Approach = Approach.INTERMEDIATE  # co-simulation: one unit per arm, or REFINED: one per link
    payload: Any = None  # uvmms_physics.payload.PayloadSpec carried at an arm's end effector, or None
    disturbance: Any = None  # uvmms_physics.disturbance.DisturbanceSpec: a constant wrench on the vehicle, or None
    flow: Any = None  # uvmms_environment.flow.FlowField (waves, profiles, currents), or None
    navigation: Any = None  # uvmms_sensors.config.NavigationSpec: sensors, estimator, feedback; or None
    fmi: Any = None  # uvmms_control.fmi_choice.FmiChoice: the FMI version of each unit (None: 2.0 for all)
    tether: Any = None  # uvmms_environment.scenario_keys.TetherSpec: a tether from a surface point, or None
    seabed: Any = None  # uvmms_environment.scenario_keys.SeabedSpec: the seabed and its contact, or None

    def current_sampler(self, step_size: float | None = None) -> CurrentSampler | None:
        """The current on the control grid (None when the scenario has no ``current``)."""
        if self.current is None:
            return None
        return CurrentSampler(self.current, self.start_time, self.step_size if step_size is None else step_size)

    def vehicle_reference_at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(eta_ref (6,), eta_ref_rate (6,)) at t: x y z (m, world) roll pitch yaw (rad)."""
        refs = [self.vehicle_reference[d] for d in VEHICLE_DOFS]
        return np.array([r.value(t) for r in refs]), np.array([r.rate(t) for r in refs])

    def x0(self) -> np.ndarray:
        """(nx,) initial state [p, Q, nu, q, qd]."""
        s = self.initial_state
        return coarse.initial_state(self.model, p=s.position, rpy=s.rpy, nu=s.twist, q=s.q, qd=s.qd)

    @property
    def n_steps(self) -> int:
        return int(round((self.stop_time - self.start_time) / self.step_size))

    def breakpoints(self) -> list[tuple[str, float]]:
        """Every switching time of every reference, with the field it comes from."""
        out = [(f"vehicle_reference.{d}", b) for d in VEHICLE_DOFS for b in self.vehicle_reference[d].breakpoints()]
        for a in self.arms:
            if a.joint_reference is not None:
                out += [(f"arms.{a.name}.reference.{sn.joint_key(j + 1)}", b) for j, r in enumerate(a.joint_reference)
                        for b in r.breakpoints()]
            if a.task_reference is not None:
                out += [(f"arms.{a.name}.reference.{ax}", b) for ax, r in zip(TASK_AXES, a.task_reference)
                        for b in r.breakpoints()]
        if self.current is not None:
            out += [(f"current.times[{i}]", b) for i, b in enumerate(self.current.breakpoints())]
        if self.flow is not None:
            from uvmms_environment.flow_spec import flow_breakpoints
            out += flow_breakpoints(self.flow)
        if self.payload is not None:  # the pick-up and the release take effect at a step's start
            out += [(f"payload.{k}", getattr(self.payload, k)) for k in ("pickup_time", "release_time")]
        return out

    def timing_problems(self, step_size: float | None = None, integration_step: float | None = None,
                        record_interval: float | None = None) -> list[tuple[str, str]]:
        """Grid problems for a (possibly overridden) step size: every window edge inside the
        run, the run length and the record interval must be multiples of step_size, and
        step_size a multiple of integration_step."""
        h = self.step_size if step_size is None else step_size
        dt = self.integration_step if integration_step is None else integration_step
        rec = self.record.interval if record_interval is None else record_interval
        return _grid_problems(self.start_time, self.stop_time, h, dt, rec, self.breakpoints())


def _is_multiple(x: float, h: float) -> bool:
    n = round(x / h)
    return abs(x - n * h) <= _GRID_TOL * max(abs(x), h)


def _grid_problems(t0, t1, h, dt, rec, breakpoints) -> list[tuple[str, str]]:
    probs = []
    if not (h > 0 and dt > 0 and rec > 0 and t1 > t0):
        return probs  # reported elsewhere
    if not _is_multiple(t1 - t0, h):
        probs.append(("stop_time", f"stop_time - start_time = {t1 - t0:g} s is not a multiple of step_size {h:g} s"))
    if not _is_multiple(h, dt) or dt > h * (1 + _GRID_TOL):
        probs.append(("integration_step", f"step_size {h:g} s is not a multiple of integration_step {dt:g} s"))
    if not _is_multiple(rec, h):
        probs.append(("record.interval", f"{rec:g} s is not a multiple of step_size {h:g} s"))
    for where, b in breakpoints:
        if t0 < b < t1 and not _is_multiple(b - t0, h):
            probs.append((where, f"window edge t = {b:g} s is not on the step_size grid ({h:g} s from "
                                 f"start_time {t0:g} s): the sampled controller would switch late"))
    return probs


