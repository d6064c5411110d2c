"""uvmms_control: the controllers of the paper's Figure 10 and the scenario files of Section 6.

Pure numpy, deterministic, sampled-data. Every controller is a small class whose whole
state (PID integrators, IK warm start) is exposed through ``get_state()``/``set_state()``,
so the FMU adapters can wrap the same code the monolithic reference runs:

* ``references``  reference signals r(t) with analytic rates (eqs. 41-44), ``angle_error``
* ``vehicle_pd``  ``VehiclePD``: world-frame PD, R^T / T(Theta)^T maps, thruster allocation
* ``allocation``  ``PseudoInverseAllocation`` (the paper's), ``BoundedAllocation`` (bounded least squares)
* ``joint_pid``   ``JointPID``: per-arm PID, torque saturation, forward-Euler integrator
* ``ik``          ``ArmIK``: end-effector position IK in the attachment frame (damped Newton)
* ``scenario``    ``load_scenario``, ``SampledController``, ``run_monolithic`` (from ``scenario_spec``,
  ``scenario_reader``, ``sampled_controller``, ``monolithic``); ``builder``: ``ScenarioBuilder``
* ``arm_modes``   arm control modes as types (passive, joint, task; ``hold_mode``) in one registry
* ``signal_names`` the names of reference signals (files, FMUs, CSV columns)

Never imports fmpy or pythonfmu.
"""
from . import hold_mode  # noqa: F401  (registers the arm mode "hold")
from . import torque_mode  # noqa: F401  (registers the arm mode "torque": open-loop joint torques)
from .allocation import ALLOCATIONS, BoundedAllocation, PseudoInverseAllocation
from .builder import ScenarioBuilder
from .ik import ArmIK, forward_position, position_jacobian
from .joint_pid import GAIN_PRESETS, TABLE5_KD, TABLE5_KI, TABLE5_KI_Q1_PD, TABLE5_KP, JointPID
from .references import (Constant, Cosine, Ramp, ReferenceSpecError, Sine, WrappedRamp, angle_error, make_reference,
                         wrap_angle)
from .scenario import (ArmControlSpec, SampledController, Scenario, ScenarioFileError, VehicleControlSpec,
                       load_scenario, parse_scenario, run_monolithic)
from .vehicle_pd import TABLE4_KD, TABLE4_KP, VehiclePD, VehiclePDOutput, euler_rate_matrix

__all__ = ["ArmIK", "forward_position", "position_jacobian", "JointPID", "GAIN_PRESETS", "TABLE5_KP", "TABLE5_KI",
           "TABLE5_KD", "TABLE5_KI_Q1_PD", "Constant", "Cosine", "Ramp", "Sine", "WrappedRamp", "ReferenceSpecError",
           "angle_error", "make_reference", "wrap_angle", "ArmControlSpec", "SampledController", "Scenario",
           "ScenarioFileError", "VehicleControlSpec", "load_scenario", "parse_scenario", "run_monolithic",
           "VehiclePD", "VehiclePDOutput", "euler_rate_matrix", "TABLE4_KP", "TABLE4_KD", "ALLOCATIONS",
           "BoundedAllocation", "PseudoInverseAllocation", "ScenarioBuilder"]
