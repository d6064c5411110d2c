"""The scenario-file validator's messages, exactly, and what it derives when a key is
left out.

One table: each case changes one field of scenario 6.5 (already loaded: ``parse_scenario``
on a dict; the system file is read once per case, about 50 ms) and gives the complete
list of problems it must cause, ``(field path, message)``, compared for equality: the
field that names where, and the expectation with the value found. The printed error
is ``file: field: message``, one line per problem.
"""
from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from tests.conftest import ROOT
from tests.file_edits import assert_problems, put as _put, drop as _drop
from uvmms_control.scenario_reader import parse_scenario
from uvmms_control.scenario_spec import SIGNALS, ScenarioFileError, _grid_problems, _is_multiple
from uvmms_control.vehicle_pd import TABLE4_KD, TABLE4_KP

SCEN = ROOT / "scenarios"
SRC = str(SCEN / "bad.yaml")
BASE = yaml.safe_load((SCEN / "paper_6_5.yaml").read_text())
TOP_KEYS = ("['approach', 'arms', 'current', 'definitions', 'description', 'disturbance', 'estimator', 'flow', 'fmi', "
            "'format', 'initial_state', 'integration_step', 'name', 'payload', 'record', 'seabed', 'sensors', "
            "'start_time', 'step_size', 'stop_time', 'system', 'tether', 'thrusters', 'units', 'vehicle_controller', "
            "'vehicle_reference']")
ARMS = "['arm1', 'arm2', 'arm3', 'arm4']"
NUM = "expected a number (or an expression like 'pi/2'), got "
SIG = str(list(SIGNALS))
LIMITS = ("expected 'paper' (the system file's limits), 'thrusters' (the thruster model's, with a 'thrusters' entry) "
          "or a mapping {min: N, max: N}, got ")
T200 = {"curve": "t200_16v", "time_constant": 0.1}


def _base():
    return copy.deepcopy(BASE)


def _parse(d, source=SRC):
    return parse_scenario(d, source, base_dir=SCEN)


TOP = lambda d: d  # noqa: E731
VC = lambda d: d["vehicle_controller"]  # noqa: E731
ARM1 = lambda d: d["arms"]["arm1"]  # noqa: E731
REC = lambda d: d.setdefault("record", {})  # noqa: E731
INIT = lambda d: d["initial_state"]  # noqa: E731
IVEH = lambda d: d["initial_state"]["vehicle"]  # noqa: E731

FULL_REFS = [(f"vehicle_reference.{k}", f"missing reference for {k!r}, a DOF the vehicle controller controls (mode "
                                        "'full', dof_mask)") for k in ("x", "y", "roll", "pitch", "yaw")]


def _refs(change):
    """``change`` with a reference for every vehicle DOF: a controller mode or mask that is
    refused falls back to 'full' on all six, which then needs them."""
    def both(d):
        d["vehicle_reference"] = {k: 0 for k in ("x", "y", "z", "roll", "pitch", "yaw")}
        change(d)
    return both


CASES = [
    # -- top level
    ("unknown key", _put(TOP, "colour", 1), [("colour", f"unknown key; expected one of {TOP_KEYS}")]),
    ("missing format", _drop(TOP, "format"), [("format", "missing required key")]),
    ("wrong format", _put(TOP, "format", "uvmms-scenario/2"),
     [("format", "expected 'uvmms-scenario/1', got 'uvmms-scenario/2'")]),
    ("name a number", _put(TOP, "name", 65), [("name", "expected a string, got 65")]),
    ("description a list", _put(TOP, "description", ["a"]), [("description", "expected a string, got ['a']")]),
    ("system a number", _put(TOP, "system", 5), [("system", "expected a path (string) to a system file, got 5")]),
    ("system null", _put(TOP, "system", None), [("system", "missing required key")]),
    ("system missing", _drop(TOP, "system"), [("system", "missing required key")]),
    ("system file missing", _put(TOP, "system", "no_such_system.yaml"),
     [("system", f"system file 'no_such_system.yaml' is invalid (1 problem(s)): {SCEN / 'no_such_system.yaml'}: "
                 "cannot read file: No such file or directory")]),
    ("system missing and a bad time", lambda d: (d.pop("system"), d.update(stop_time="soon")),
     [("system", "missing required key"), ("stop_time", NUM + "'soon'")]),
    # -- times
    ("start_time a word", _put(TOP, "start_time", "now"), [("start_time", NUM + "'now'")]),
    ("missing stop_time", _drop(TOP, "stop_time"), [("stop_time", "missing required key")]),
    ("stop_time = start_time", _put(TOP, "stop_time", 0.0),
     [("stop_time", "stop_time (0 s) must be after start_time (0 s)")]),
    ("stop_time before start_time", lambda d: d.update(start_time=10.0, stop_time=5.0),
     [("stop_time", "stop_time (5 s) must be after start_time (10 s)")]),
    ("zero step_size", _put(TOP, "step_size", 0), [("step_size", "expected a positive number, got 0.0")]),
    ("negative integration_step", _put(TOP, "integration_step", -1e-3),
     [("integration_step", "expected a positive number, got -0.001")]),
    ("stop_time off the grid", _put(TOP, "stop_time", 55.005),
     [("stop_time", "stop_time - start_time = 55.005 s is not a multiple of step_size 0.01 s")]),
    ("integration_step not dividing", _put(TOP, "integration_step", 0.003),
     [("integration_step", "step_size 0.01 s is not a multiple of integration_step 0.003 s")]),
    ("integration_step above step_size", _put(TOP, "integration_step", 0.02),
     [("integration_step", "step_size 0.01 s is not a multiple of integration_step 0.02 s")]),
    ("record interval off the grid", _put(REC, "interval", 0.015),
     [("record.interval", "0.015 s is not a multiple of step_size 0.01 s")]),
    ("window edge off the grid", lambda d: d["definitions"]["arm"]["reference"]["q1"].update(start=10.005),
     [(f"arms.arm{k}.reference.q1", "window edge t = 10.005 s is not on the step_size grid (0.01 s from start_time "
                                    "0 s): the sampled controller would switch late") for k in (1, 2, 3, 4)]),
    # -- record
    ("record a list", _put(TOP, "record", [1]),
     [("record", "expected a mapping with keys ['interval', 'signals'], got list")]),
    ("zero record interval", _put(REC, "interval", 0.0), [("record.interval", "expected a positive number, got 0.0")]),
    ("signals a string", _put(REC, "signals", "all"), [("record.signals", f"expected a list of signal names from {SIG}, "
                                                                           "got 'all'")]),
    ("signals not strings", _put(REC, "signals", [1]), [("record.signals", f"expected a list of signal names from {SIG}, "
                                                                            "got [1]")]),
    ("unknown signal", _put(REC, "signals", ["arms.q", "pose", "thrust", "speed"]),
     [("record.signals[1]", f"unknown signal 'pose'; expected one of {SIG}"),
      ("record.signals[3]", f"unknown signal 'speed'; expected one of {SIG}")]),
    # -- vehicle controller
    ("vehicle_controller a list", _refs(_put(TOP, "vehicle_controller", [1])),
     [("vehicle_controller", "expected a mapping with keys ['allocation', 'dof_mask', 'enabled', 'feedback', 'kd', "
                             "'kp', 'mode', 'thrust_limits'], got list")]),
    ("enabled a word", _put(VC, "enabled", "yes"), [("vehicle_controller.enabled", "expected true or false, got 'yes'")]),
    ("unknown mode", _refs(_put(VC, "mode", "hover")),
     [("vehicle_controller.mode", "unknown mode 'hover'; expected one of ['full', 'world_depth']")]),
    ("unknown allocation", _put(VC, "allocation", "qp"),
     [("vehicle_controller.allocation", "unknown value 'qp'; expected one of ['pseudo-inverse', 'bounded']")]),
    # a refused mode or mask falls back to 'full' on all six DOFs, which then need references (6.5 gives z)
    ("unknown mode, fallback full", _put(VC, "mode", "sideways"),
     [("vehicle_controller.mode", "unknown mode 'sideways'; expected one of ['full', 'world_depth']"), *FULL_REFS]),
    ("bad dof_mask, fallback full", lambda d: d["vehicle_controller"].update(mode="full", dof_mask=[1, 0, 1]),
     [("vehicle_controller.dof_mask", "expected a list of 6 booleans [x, y, z, roll, pitch, yaw], got [1, 0, 1]"),
      *FULL_REFS]),
    ("dof_mask of numbers", _refs(_put(VC, "dof_mask", [0, 0, 1, 0, 0, 0])),
     [("vehicle_controller.dof_mask", "expected a list of 6 booleans [x, y, z, roll, pitch, yaw], got [0, 0, 1, 0, 0, 0]")]),
    ("dof_mask of 5", _refs(_put(VC, "dof_mask", [False] * 5)),
     [("vehicle_controller.dof_mask", "expected a list of 6 booleans [x, y, z, roll, pitch, yaw], got "
                                      "[False, False, False, False, False]")]),
    ("dof_mask not z only in world_depth", _refs(_put(VC, "dof_mask", [True, False, True, False, False, False])),
     [("vehicle_controller.dof_mask", "mode 'world_depth' controls z only; omit dof_mask or give "
                                      "[false, false, true, false, false, false]")]),
    ("kp a preset of the arms", _put(VC, "kp", "table5"),
     [("vehicle_controller.kp", "expected 'table4' or a list of 6 gains [x, y, z, roll, pitch, yaw], got 'table5'")]),
    ("kd of 5", _put(VC, "kd", [1.0] * 5), [("vehicle_controller.kd", "expected a list of 6 numbers, got a list of 5")]),
    ("negative kp", _put(VC, "kp", [300, 500, -300, 300, 300, 300]),
     [("vehicle_controller.kp[2]", "expected a non-negative number, got -300.0")]),
    ("thrust limits a word", _put(VC, "thrust_limits", "none"), [("vehicle_controller.thrust_limits", LIMITS + "'none'")]),
    ("thrust limits 'thrusters' without a thruster model", _put(VC, "thrust_limits", "thrusters"),
     [("vehicle_controller.thrust_limits", LIMITS + "'thrusters'")]),
    ("thrust limits min above max", _put(VC, "thrust_limits", {"min": 10.0, "max": -10.0}),
     [("vehicle_controller.thrust_limits", "min must not exceed max")]),
    ("thrust limits without max", _put(VC, "thrust_limits", {"min": -10.0}),
     [("vehicle_controller.thrust_limits.max", "missing required key")]),
    ("thrust limits list of 3", _put(VC, "thrust_limits", {"min": [-1.0] * 3, "max": 10.0}),
     [("vehicle_controller.thrust_limits.min", "expected a list of 8 numbers, got a list of 3")]),
    ("thrust limits max a word", _put(VC, "thrust_limits", {"min": -1.0, "max": "big"}),
     [("vehicle_controller.thrust_limits.max", NUM + "'big'")]),
    ("thruster model, controller off", lambda d: (d.update(thrusters=dict(T200)), VC(d).update(enabled=False)),
     [("thrusters", "a thruster model needs the vehicle controller (enabled) to command it")]),
    # -- vehicle reference
    ("missing reference of a controlled DOF", _drop(lambda d: d["vehicle_reference"], "z"),
     [("vehicle_reference.z", "missing reference for 'z', a DOF the vehicle controller controls (mode 'world_depth', "
                              "dof_mask)")]),
    ("unknown reference DOF", _put(lambda d: d["vehicle_reference"], "surge", 0),
     [("vehicle_reference.surge", "unknown key; expected one of ['pitch', 'roll', 'x', 'y', 'yaw', 'z']")]),
    ("every arm read past a skipped one",  # unknown, passive, repeated, not a mapping, unknown mode, bad gains
     lambda d: d.update(arms={"arm9": d["arms"]["arm1"], "arm3": {"mode": "passive"}, 3: {"mode": "passive"},
                              "arm1": 5, "arm2": {"mode": "dance"}, "arm4": dict(d["arms"]["arm4"], gains="nope")}),
     [("arms.arm9", f"unknown arm 'arm9'; the system's arms are {ARMS} (or their index counted from 1)"),
      ("arms.3", "arm 'arm3' is given twice (by name and by index)"),
      ("arms.arm1", "expected a mapping with keys ['effort_limit', 'feedback', 'feedforward', 'gains', 'ik', 'mode', "
                    "'reference', 'start'], got int"),
      ("arms.arm2.mode", "unknown arm mode 'dance'; expected one of ['passive', 'joint', 'task', 'hold', 'torque']"),
      ("arms.arm4.gains", "unknown gain preset 'nope'; expected one of ['table5', 'table5_q1_pd'] or {kp, ki, kd}")]),
    ("initial arms after an unknown one", lambda d: d.update(initial_state={"arms": {
        "arm9": {"q": [0, 0, 0]}, "arm1": {"q": [0.1, 0.2, 0.3]}, 1: {"q": [0, 0, 0]}, "arm2": {"q": [1, 2]}}}),
     [("initial_state.arms.arm9", "unknown arm 'arm9'; the system's arms are ['arm1', 'arm2', 'arm3', 'arm4'] (or "
                                  "their index counted from 1)"),
      ("initial_state.arms.1", "arm 'arm1' is given twice (by name and by index)"),
      ("initial_state.arms.arm2.q", "expected a list of 3 numbers, got a list of 2")]),
    ("bad vehicle reference", _put(lambda d: d["vehicle_reference"], "z", {"type": "sine", "amplitude": 1, "period": -1}),
     [("vehicle_reference.z.period", "expected a positive period (s), got -1.0")]),
    ("unknown joint reference type", lambda d: d["definitions"]["arm"]["reference"].update(q2={"type": "wobble"}),
     [(f"arms.arm{k}.reference.q2.type", "unknown reference type 'wobble'; expected one of ['constant', 'cosine', "
                                         "'ramp', 'sequence', 'sine', 'step', 'table', 'waypoints', 'wrapped_ramp']")
      for k in (1, 2, 3, 4)]),
    ("reference table beside the scenario file",  # a relative CSV path is resolved in the scenario's folder
     lambda d: d["definitions"]["arm"]["reference"].update(q2={"type": "table", "file": "no_such.csv", "column": "q1"}),
     [(f"arms.arm{k}.reference.q2.file", f"no such file 'no_such.csv' (looked for {SCEN / 'no_such.csv'})")
      for k in (1, 2, 3, 4)]),
    # -- arms
    ("arms a list", _put(TOP, "arms", [1]),
     [("arms", "expected a mapping from arm name (or index counted from 1) to its controller, got [1]")]),
    ("unknown arm", _put(lambda d: d["arms"], "arm9", {"mode": "passive"}),
     [("arms.arm9", f"unknown arm 'arm9'; the system's arms are {ARMS} (or their index counted from 1)")]),
    ("arm index 5", _put(lambda d: d["arms"], 5, {"mode": "passive"}),
     [("arms.5", "arm index 5 out of range; arms are counted from 1 to 4 (arm1, arm2, arm3, arm4)")]),
    ("arm index 0", _put(lambda d: d["arms"], 0, {"mode": "passive"}),
     [("arms.0", "arm index 0 out of range; arms are counted from 1 to 4 (arm1, arm2, arm3, arm4)")]),
    ("arm key a boolean", _put(lambda d: d["arms"], True, {"mode": "passive"}),
     [("arms.True", f"unknown arm 'True'; the system's arms are {ARMS} (or their index counted from 1)")]),
    ("arm by name and index", _put(lambda d: d["arms"], 1, {"mode": "passive"}),
     [("arms.1", "arm 'arm1' is given twice (by name and by index)")]),
    ("arm not a mapping", _put(lambda d: d["arms"], "arm2", "passive"),
     [("arms.arm2", "expected a mapping with keys ['effort_limit', 'feedback', 'feedforward', 'gains', 'ik', 'mode', "
                    "'reference', 'start'], got str")]),
    ("arm without mode", _put(lambda d: d["arms"], "arm2", {}), [("arms.arm2.mode", "missing required key")]),
    ("unknown arm mode", _put(lambda d: d["arms"], "arm2", {"mode": "free"}),
     [("arms.arm2.mode", "unknown arm mode 'free'; expected one of ['passive', 'joint', 'task', 'hold', 'torque']")]),
    ("gains on a passive arm", _put(lambda d: d["arms"], "arm2", {"mode": "passive", "gains": "table5"}),
     [("arms.arm2.gains", "not used by a passive arm (its joint torques are exactly zero)")]),
    ("unknown gain preset", lambda d: d["arms"].update(arm1=dict(d["arms"]["arm1"], gains="table6")),
     [("arms.arm1.gains", "unknown gain preset 'table6'; expected one of ['table5', 'table5_q1_pd'] or {kp, ki, kd}")]),
    ("gains without kd", lambda d: d["arms"].update(arm1=dict(d["arms"]["arm1"], gains={"kp": [1, 1, 1], "ki": [0, 0, 0]})),
     [("arms.arm1.gains.kd", "missing required key")]),
    ("gains a list", lambda d: d["arms"].update(arm1=dict(d["arms"]["arm1"], gains=[1, 2])),
     [("arms.arm1.gains", "expected a mapping with keys ['kd', 'ki', 'kp'], got list")]),
    ("gain kp of 2", lambda d: d["arms"].update(arm1=dict(d["arms"]["arm1"], gains={"kp": [1, 1], "ki": [0] * 3,
                                                                                   "kd": [0] * 3})),
     [("arms.arm1.gains.kp", "expected a list of 3 numbers, got a list of 2")]),
    ("negative ki", lambda d: d["arms"].update(arm1=dict(d["arms"]["arm1"], gains={"kp": [1] * 3, "ki": [0, -1, 0],
                                                                                  "kd": [0] * 3})),
     [("arms.arm1.gains.ki[1]", "expected a non-negative number, got -1.0")]),
    ("zero effort limit", lambda d: d["arms"].update(arm1=dict(d["arms"]["arm1"], effort_limit=0)),
     [("arms.arm1.effort_limit", "expected a positive number, got 0.0")]),
    ("effort limit list of 2", lambda d: d["arms"].update(arm1=dict(d["arms"]["arm1"], effort_limit=[1.0, 1.0])),
     [("arms.arm1.effort_limit", "expected a list of 3 numbers, got a list of 2")]),
    ("negative effort limit in a list", lambda d: d["arms"].update(arm1=dict(d["arms"]["arm1"], effort_limit=[1.0, -1.0, 1.0])),
     [("arms.arm1.effort_limit[1]", "expected a positive number, got -1.0")]),
    ("unknown feedforward", lambda d: d["arms"].update(arm1=dict(d["arms"]["arm1"], feedforward="full")),
     [("arms.arm1.feedforward", "unknown value 'full'; expected one of ['none', 'gravity']")]),
    ("unknown start", lambda d: d["arms"].update(arm1=dict(d["arms"]["arm1"], start="hot")),
     [("arms.arm1.start", "unknown value 'hot'; expected one of ['rest', 'equilibrium']")]),
    # a key the arm's mode does not read: the mode's own message for that key
    ("ik on a joint arm", lambda d: d["arms"].update(arm1=dict(d["arms"]["arm1"], ik={"tol": 1e-9})),
     [("arms.arm1.ik", "only a 'task' arm uses inverse kinematics")]),
    ("reference on a hold arm", lambda d: d["arms"].update(arm1=dict(d["arms"]["arm1"], mode="hold")),
     [("arms.arm1.reference", "a 'hold' arm holds its initial pose (initial_state.arms): it takes no reference")]),
    ("task orientation on a 3-joint arm",
     lambda d: d["arms"].update(arm1={"mode": "task", "reference": {"x": 0.24, "y": 0, "z": 0.11, "roll": 0}}),
     [("arms.arm1.reference.roll", "an end-effector orientation needs an arm of at least 6 joints, 'arm1' has 3: "
                                   "give x y z only")]),
    # -- initial state
    ("initial state a list", _put(TOP, "initial_state", [0]),
     [("initial_state", "expected a mapping with keys ['arms', 'vehicle'], got list")]),
    ("initial position of 2", _put(IVEH, "position", [0, 0]),
     [("initial_state.vehicle.position", "expected a list of 3 numbers, got a list of 2")]),
    ("initial rpy a word", _put(IVEH, "rpy", "level"),
     [("initial_state.vehicle.rpy", "expected a list of 3 numbers, got 'level'")]),
    ("initial twist of 3", _put(IVEH, "twist", [0, 0, 0]),
     [("initial_state.vehicle.twist", "expected a list of 6 numbers, got a list of 3")]),
    ("unknown initial vehicle key", _put(IVEH, "speed", 0),
     [("initial_state.vehicle.speed", "unknown key; expected one of ['position', 'rpy', 'twist']")]),
    ("initial arms a list", _put(INIT, "arms", [0]),
     [("initial_state.arms", "expected a mapping from arm name (or index counted from 1) to {q, qd}, got [0]")]),
    ("initial arm twice", _put(INIT, "arms", {"arm2": {"q": [0, 0, 0]}, 2: {"q": [0, 0, 0]}}),
     [("initial_state.arms.2", "arm 'arm2' is given twice (by name and by index)")]),
    ("initial arm unknown", _put(INIT, "arms", {"arm7": {}}),
     [("initial_state.arms.arm7", f"unknown arm 'arm7'; the system's arms are {ARMS} (or their index counted from 1)")]),
    ("initial q of 2", _put(INIT, "arms", {"arm2": {"q": [0, 0]}}),
     [("initial_state.arms.arm2.q", "expected a list of 3 numbers, got a list of 2")]),
    ("initial qd a word", _put(INIT, "arms", {4: {"qd": "still"}}),
     [("initial_state.arms.4.qd", "expected a list of 3 numbers, got 'still'")]),
    ("initial arm state unknown key", _put(INIT, "arms", {4: {"tau": [0, 0, 0]}}),
     [("initial_state.arms.4.tau", "unknown key; expected one of ['q', 'qd']")]),
    # -- current (its own reader's problems, under the field path current.*)
    ("bad current field", _put(TOP, "current", {"type": "constant", "velocity": [0.1, 0.0]}),
     [("current.velocity", "expected a list of 3 numbers, got a list of 2")]),
    ("unknown current type", _put(TOP, "current", {"type": "river"}),
     [("current.type", "expected a mapping with 'type' one of ['constant', 'table', 'gauss_markov'], got 'river'")]),
    # -- payload (its own reader's problems, under the field path payload.*)
    ("bad payload", _put(TOP, "payload", {"arm": "arm9", "pickup_time": 1.0}),
     [("payload.arm", f"expected one of the system's arms {ARMS}, got 'arm9'"),
      ("payload.body", "expected a mapping with keys ['added_inertia', 'angular_damping', 'center_of_buoyancy', "
                       "'center_of_gravity', 'hydrodynamics', 'inertia', 'linear_damping', 'mass', 'shape', 'volume'], "
                       "got NoneType")]),
    # -- units, approach
    ("units a list", _put(TOP, "units", ["a.fmu"]),
     [("units", "expected a mapping with keys ['arm1_controller', 'arm2_controller', 'arm3_controller', "
                "'arm4_controller', 'references', 'vehicle_controller'], got list")]),
    ("unit not replaceable", _put(TOP, "units", {"vehicle": "v.fmu"}),
     [("units.vehicle", "unknown key; expected one of ['arm1_controller', 'arm2_controller', 'arm3_controller', "
                        "'arm4_controller', 'references', 'vehicle_controller']")]),
    ("unit not an FMU", _put(TOP, "units", {"vehicle_controller": "pd.txt"}),
     [("units.vehicle_controller", "expected the path of an FMU file (.fmu), got 'pd.txt'")]),
    ("unit FMU missing", _put(TOP, "units", {"arm2_controller": "pid.fmu"}),
     [("units.arm2_controller", f"FMU file 'pid.fmu' does not exist (looked for {SCEN / 'pid.fmu'})")]),
    ("unknown approach", _put(TOP, "approach", "coarse"), [("approach", "expected one of intermediate, refined, got 'coarse'")]),
    # -- several at once: every one, in reading order
    ("several problems", _refs(lambda d: (d.update(colour=1, step_size=0, approach="x"), VC(d).update(mode="hover"),
                                          d["arms"].update(arm9={}))),
     [("colour", f"unknown key; expected one of {TOP_KEYS}"), ("step_size", "expected a positive number, got 0.0"),
      ("vehicle_controller.mode", "unknown mode 'hover'; expected one of ['full', 'world_depth']"),
      ("arms.arm9", f"unknown arm 'arm9'; the system's arms are {ARMS} (or their index counted from 1)"),
      ("approach", "expected one of intermediate, refined, got 'x'")]),
]


@pytest.mark.parametrize("change, problems", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_each_bad_field_gives_exactly_its_message(change, problems):
    d = _base()
    change(d)
    assert_problems(ScenarioFileError, lambda: _parse(d), SRC, problems)


def test_not_a_mapping_names_only_the_file():
    with pytest.raises(ScenarioFileError) as info:
        _parse(["a"])
    assert str(info.value) == f"{SRC}: expected a mapping with keys {TOP_KEYS}, got list"
    assert info.value.problems == [("", f"expected a mapping with keys {TOP_KEYS}, got list")]


def test_source_and_base_dir():
    """Without a source the scenario is "<scenario>"; the system is resolved in base_dir when
    one is given (not the source's folder), else in the source's folder."""
    d = _base()
    d.pop("name")
    sc = parse_scenario(copy.deepcopy(d), base_dir=SCEN)
    assert sc.source == "<scenario>" and sc.name == "<scenario>"
    # a source two folders down: its own folder would resolve ../systems elsewhere (ROOT/a/systems)
    assert parse_scenario(copy.deepcopy(d), str(ROOT / "a" / "b" / "x.yaml"), base_dir=SCEN).system_path == \
        (ROOT / "systems" / "paper_uvmms.yaml").resolve()
    sc = parse_scenario(copy.deepcopy(d), str(SCEN / "x.yaml"))
    assert sc.system_path == (ROOT / "systems" / "paper_uvmms.yaml").resolve() and sc.name == "x"
    given = SCEN / ".." / "systems" / "paper_uvmms.yaml"  # an absolute path is kept as written
    assert parse_scenario({**copy.deepcopy(d), "system": str(given)}, base_dir=SCEN).system_path == given


def _system_file(tmp_path, change) -> str:
    d = yaml.safe_load((ROOT / "systems" / "paper_uvmms.yaml").read_text())
    change(d)
    p = tmp_path / "system.yaml"
    p.write_text(yaml.safe_dump(d))
    return str(p)


def test_systems_the_vehicle_controller_cannot_drive(tmp_path):
    bad = _system_file(tmp_path, lambda d: d["vehicle"].pop("thrusters"))
    d = _base()
    d["system"] = bad
    with pytest.raises(ScenarioFileError) as info:
        _parse(d)
    assert info.value.problems == [("vehicle_controller", "the system has no thrusters")]
    d.pop("vehicle_controller")
    d["vehicle_reference"] = {}
    sc = _parse(d)  # no controller: nothing to drive
    assert not sc.vehicle_controller.enabled and sc.vehicle_controller.thrust_min.shape == (0,)
    few = _system_file(tmp_path, lambda d: d["vehicle"]["thrusters"].update(
        configuration=[row[:5] for row in d["vehicle"]["thrusters"]["configuration"]]))
    d = _base()
    d["system"] = few
    with pytest.raises(ScenarioFileError) as info:
        _parse(d)
    assert info.value.problems == [("vehicle_controller", "the system's thruster matrix has rank < 6 (cannot allocate "
                                                          "every wrench)")]
    d["vehicle_controller"]["enabled"] = False
    assert not _parse(d).vehicle_controller.enabled  # a disabled controller needs no full rank


def test_equilibrium_start_needs_an_integrator_where_a_static_torque_acts():
    d = _base()
    d["arms"]["arm1"] = dict(d["arms"]["arm1"], start="equilibrium", gains={"kp": [1, 1, 1], "ki": [0.1, 0.1, 0.0],
                                                                          "kd": [0, 0, 0]})
    with pytest.raises(ScenarioFileError) as info:
        _parse(d)
    ((field, msg),) = info.value.problems
    head, tail = "'equilibrium' presets the integrators, but q3 has ki = 0 and a static torque of ", \
        " at the initial state; give it ki > 0 or set feedforward: gravity"
    assert field == "arms.arm1.start" and msg.startswith(head) and msg.endswith(tail)
    assert float(msg[len(head):-len(tail)]) != 0.0
    d["arms"]["arm1"]["feedforward"] = "gravity"  # the feed-forward holds it instead
    sc = _parse(d)
    assert sc.arms[0].start == "equilibrium" and sc.arms[0].feedforward == "gravity"


# ------------------------------------------------------------------------ accepted files
def test_defaults_and_derived_values():
    d = _base()
    for key in ("name", "description", "start_time", "integration_step", "record", "initial_state"):
        d.pop(key, None)
    d["step_size"] = 0.002
    d["vehicle_controller"] = {"mode": "world_depth"}  # enabled, Table 4 gains, z only
    d["arms"] = {1: {"mode": "passive"}, 2: d["arms"]["arm2"]}  # by index; the others passive
    sc = _parse(d, str(SCEN / "my_run.yaml"))
    assert sc.name == "my_run" and sc.description == "" and sc.source == str(SCEN / "my_run.yaml")
    assert sc.system_path == (ROOT / "systems" / "paper_uvmms.yaml").resolve()
    assert (sc.start_time, sc.stop_time, sc.step_size, sc.integration_step) == (0.0, 55.0, 0.002, 0.001)
    assert sc.record.interval == 0.002 and sc.record.signals == SIGNALS
    vc = sc.vehicle_controller
    assert vc.enabled and vc.mode == "world_depth" and vc.allocation == "pseudo-inverse"
    assert vc.dof_mask.tolist() == [False, False, True, False, False, False]
    assert vc.kp.tolist() == TABLE4_KP.tolist() and vc.kd.tolist() == TABLE4_KD.tolist()
    assert vc.thrust_min.tolist() == sc.model.thruster_min.tolist() == [-4e6] * 8
    assert vc.thrust_max.tolist() == [4e6] * 8
    assert [a.mode for a in sc.arms] == ["passive", "joint", "passive", "passive"]
    assert [a.name for a in sc.arms] == ["arm1", "arm2", "arm3", "arm4"] and [a.index for a in sc.arms] == [0, 1, 2, 3]
    a2 = sc.arms[1]
    assert a2.effort_limit.tolist() == [1.1376] * 3 and a2.feedforward == "none" and a2.start == "rest"
    assert a2.kp.tolist() == [5.0e-3, 8.0e-1, 5.0e-1] and a2.ki.tolist() == [0.0, 5.0e-2, 1.0e-1]
    assert a2.kd.tolist() == [3.0e-3, 4.0e-4, 5.0e-1] and sc.arms[0].kp is None  # Table 5; a passive arm has no gains
    init = sc.initial_state
    assert init.position.tolist() == [0.0] * 3 and init.rpy.tolist() == [0.0] * 3 and init.twist.tolist() == [0.0] * 6
    assert init.q.tolist() == [0.0] * 12 and init.qd.tolist() == [0.0] * 12
    assert sc.unit_fmus == {} and sc.current is None and sc.thrusters is None and sc.approach == "intermediate"
    assert sc.vehicle_reference["x"].value(3.0) == 0.0  # not given, not controlled: zero
    # a step size below the default integration step takes it as its own
    d["step_size"] = 0.0005
    d["stop_time"] = 1.0
    sc = _parse(d)
    assert sc.integration_step == 0.0005 and sc.record.interval == 0.0005
    d["step_size"] = 0
    with pytest.raises(ScenarioFileError) as info:
        _parse(d)
    assert info.value.problems == [("step_size", "expected a positive number, got 0.0")]  # no follow-on grid problem


def test_vehicle_controller_forms():
    d = _base()
    d.pop("vehicle_controller")
    d.pop("vehicle_reference")  # no controller, no references: nothing to report
    d.pop("arms")  # no arms: all passive
    sc = _parse(d)
    assert [a.mode for a in sc.arms] == ["passive"] * 4
    vc = sc.vehicle_controller
    assert vc.enabled is False and vc.mode == "full" and vc.dof_mask.tolist() == [False] * 6
    assert vc.dof_mask.dtype == bool  # a mask (VehicleControlSpec: (6,) bool), not zeros of float
    assert vc.kp.tolist() == TABLE4_KP.tolist() and vc.kd.tolist() == TABLE4_KD.tolist()
    assert vc.thrust_min.tolist() == [-4e6] * 8 and vc.thrust_max.tolist() == [4e6] * 8
    d = _base()
    d["vehicle_controller"] = {"mode": "full", "kp": "table4", "kd": [1, 2, 3, 4, 5, 6], "allocation": "bounded",
                               "thrust_limits": {"min": [-40.0] * 8, "max": 50}, "enabled": True}
    d["vehicle_reference"] = {k: 0 for k in ("x", "y", "z", "roll", "pitch", "yaw")}
    vc = _parse(d).vehicle_controller
    assert vc.dof_mask.tolist() == [True] * 6 and vc.allocation == "bounded"
    assert vc.dof_mask.dtype == bool
    assert vc.kp.tolist() == TABLE4_KP.tolist() and vc.kd.tolist() == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    assert vc.thrust_min.tolist() == [-40.0] * 8 and vc.thrust_max.tolist() == [50.0] * 8
    d["thrusters"] = dict(T200)
    sc = _parse(d)  # the thruster model's limits are the default with a thruster model ...
    assert sc.thrusters is not None
    assert sc.vehicle_controller.thrust_min.tolist() == [-40.0] * 8  # ... unless the file gives its own
    d["vehicle_controller"].pop("thrust_limits")
    vc = _parse(d).vehicle_controller
    assert vc.thrust_min.tolist() == sc.thrusters.f_min.tolist() and vc.thrust_max.tolist() == sc.thrusters.f_max.tolist()
    assert -45.0 < vc.thrust_min[0] < -35.0 and 45.0 < vc.thrust_max[0] < 55.0  # a T200 at 16 V: about -40 / +51 N
    d["vehicle_controller"]["thrust_limits"] = "paper"
    assert _parse(d).vehicle_controller.thrust_max.tolist() == [4e6] * 8
    d["vehicle_controller"]["thrust_limits"] = {"min": 10, "max": 10}  # equal limits: a fixed thrust, allowed
    vc = _parse(d).vehicle_controller
    assert vc.thrust_min.tolist() == vc.thrust_max.tolist() == [10.0] * 8
    d["vehicle_controller"].update(mode="world_depth", dof_mask=[False, False, True, False, False, False], kd="table4")
    vc = _parse(d).vehicle_controller  # the z-only mask may be given explicitly
    assert vc.dof_mask.tolist() == [False, False, True, False, False, False] and vc.kd.tolist() == TABLE4_KD.tolist()
    d["vehicle_controller"].update(mode="full", kd=[1, 2, 3, 4, 5, 6])
    d["vehicle_controller"]["dof_mask"] = [True, False, True, False, False, True]
    d["vehicle_reference"] = {"x": 0, "z": 0, "yaw": 0}
    assert _parse(d).vehicle_controller.dof_mask.tolist() == [True, False, True, False, False, True]


def test_arms_initial_state_units_and_approach(tmp_path):
    d = _base()
    d["arms"] = {"arm1": dict(d["arms"]["arm1"], effort_limit=[1.0, 2.0, 3.0], feedforward="gravity"),
                 3: dict(d["arms"]["arm1"], effort_limit=0.5, gains="table5")}
    d["initial_state"] = {"vehicle": {"position": [1, 2, 3], "rpy": [0.1, 0, 0], "twist": [0, 0, 0, 0, 0, 0.5]},
                          "arms": {"arm2": {"q": [0.1, 0.2, 0.3]}, 4: {"qd": [1, 2, 3]}}}
    fmu = tmp_path / "pd.fmu"
    fmu.write_bytes(b"")
    d["units"] = {"vehicle_controller": str(fmu)}
    d["approach"] = "refined"
    sc = _parse(d)
    a1, a3 = sc.arms[0], sc.arms[2]
    assert a1.effort_limit.tolist() == [1.0, 2.0, 3.0] and a1.feedforward == "gravity"
    assert a3.effort_limit.tolist() == [0.5] * 3 and a3.kp.tolist() == [5.0e-3, 8.0e-1, 5.0e-1]
    assert a3.ki.tolist() == [1.0e-1, 5.0e-2, 1.0e-1]  # Table 5 as printed
    assert [a.mode for a in sc.arms] == ["joint", "passive", "joint", "passive"]
    init = sc.initial_state
    assert init.position.tolist() == [1.0, 2.0, 3.0] and init.twist.tolist() == [0, 0, 0, 0, 0, 0.5]
    assert init.q.tolist() == [0.0] * 3 + [0.1, 0.2, 0.3] + [0.0] * 6
    assert init.qd.tolist() == [0.0] * 9 + [1.0, 2.0, 3.0]
    assert sc.unit_fmus == {"vehicle_controller": fmu} and sc.approach == "refined"
    x0 = sc.x0()
    assert x0[:3].tolist() == [1.0, 2.0, 3.0] and x0[13 + 3:13 + 6].tolist() == [0.1, 0.2, 0.3]


# ------------------------------------------------------------------------ scenario_spec
def test_grid_rules():
    assert _is_multiple(55.0, 0.01) and _is_multiple(0.3, 0.1) and not _is_multiple(0.35, 0.1)
    assert _is_multiple(1.0 + 5e-10, 1.0) and not _is_multiple(1.0 + 2e-9, 1.0)  # 1e-9 relative
    assert _is_multiple(0.0, 0.01)
    ok = _grid_problems(0.0, 1.0, 0.01, 0.001, 0.02, [("a", 0.5), ("b", 0.0), ("c", 1.0), ("d", 2.005)])
    assert ok == []  # edges at or outside the run's ends need not be on the grid
    assert _grid_problems(0.0, 1.0, 0.0, 0.001, 0.01, []) == []  # reported by the reader
    assert _grid_problems(0.0, 1.0, 0.01, 0.0, 0.01, []) == [] and _grid_problems(0.0, 1.0, 0.01, 0.01, 0.0, []) == []
    assert _grid_problems(1.0, 1.0, 0.01, 0.01, 0.01, []) == []
    got = _grid_problems(0.5, 1.0, 0.2, 0.2, 0.4, [("x", 0.75)])
    assert got == [("stop_time", "stop_time - start_time = 0.5 s is not a multiple of step_size 0.2 s"),
                   ("x", "window edge t = 0.75 s is not on the step_size grid (0.2 s from start_time 0.5 s): the "
                         "sampled controller would switch late")]
    assert _grid_problems(0.1, 1.1, 0.2, 0.2, 0.4, [("x", 0.5)]) == []  # the grid starts at start_time
    assert _grid_problems(0.0, 1.0, 0.2, 0.2 * (1 + 5e-10), 0.4, []) == []  # dt = h within 1e-9
    assert _grid_problems(0.0, 1.0, 0.2, 0.2 * (1 + 2e-9), 0.4, []) != []
    assert _is_multiple(55.0 + 2e-8, 0.01)  # the tolerance is relative to the larger of |x| and h
    assert _grid_problems(0.1, 1.0, 0.3, 0.3, 0.3, []) == []  # the run's length, not its end, on the grid
    assert _grid_problems(0.1, 1.0, 0.3, 0.3, 0.3, [("x", 0.7)]) == []  # edges counted from start_time
    assert [f for f, _ in _grid_problems(0.0, 1.0, 0.3, 0.3, 0.3, [("x", 1.0)])] == ["stop_time"]  # the end is not an edge


def test_scenario_methods():
    sc = _parse(_base())
    assert sc.n_steps == 5500
    bps = sc.breakpoints()
    assert ("arms.arm1.reference.q1", 10.0) in bps and ("arms.arm4.reference.q3", 50.0) in bps
    assert sorted({b for _, b in bps}) == [10.0, 20.0, 25.0, 35.0, 40.0, 50.0] and len(bps) == 24
    eta, rate = sc.vehicle_reference_at(3.0)
    assert eta.tolist() == [0.0] * 6 and rate.tolist() == [0.0] * 6
    assert sc.timing_problems() == []
    assert sc.timing_problems(step_size=0.03) == [
        ("stop_time", "stop_time - start_time = 55 s is not a multiple of step_size 0.03 s"),
        ("record.interval", "0.01 s is not a multiple of step_size 0.03 s"),
        *[(f"arms.arm{k}.reference.q{j}", f"window edge t = {b:g} s is not on the step_size grid (0.03 s from "
                                          "start_time 0 s): the sampled controller would switch late")
          for k in (1, 2, 3, 4) for j, b in ((1, 10.0), (1, 20.0), (2, 25.0), (2, 35.0), (3, 40.0), (3, 50.0))
          if not _is_multiple(b, 0.03)]]
    assert sc.timing_problems(integration_step=0.003)[0][0] == "integration_step"
    assert sc.timing_problems(record_interval=0.015) == [("record.interval", "0.015 s is not a multiple of step_size "
                                                                             "0.01 s")]
    assert sc.current_sampler() is None
    a = sc.arms[0]
    assert not a.has_orientation
    with pytest.raises(ValueError, match=r"^arm 'arm1' has no task-space reference$"):
        a.task_reference_at(1.0)
    q, qd = a.reference_at(15.0)
    assert q[0] == pytest.approx(math.pi / 4 * math.sin(2 * math.pi * 15.0 / 5), abs=1e-15) and q[1] == 0.0
    e = ScenarioFileError("f.yaml", [("a.b", "bad"), ("", "worse")])
    assert str(e) == "f.yaml: a.b: bad\nf.yaml: worse" and e.problems == [("a.b", "bad"), ("", "worse")]
    task = _parse({**_base(), "arms": {"arm1": {"mode": "task", "reference": {"x": 0.24, "y": 0, "z": 0.11}}}})
    assert not task.arms[0].has_orientation
    p, v = task.arms[0].task_reference_at(1.0)
    assert p.tolist() == [0.24, 0.0, 0.11] and v.tolist() == [0.0] * 3


def test_grid_rules_on_their_edges():
    """The early return needs every quantity positive and a run of positive length (a zero
    record interval or an empty run is reported by the reader, with no follow-on grid
    problem); an integration step exactly h (1 + 1e-9) is still on the grid (h = 1 ms, where
    the rounding keeps 1 ms a multiple of it within 1e-9: measured, not so for 0.2 s)."""
    assert _grid_problems(0.0, 1.0, 0.3, 0.3, 0.0, []) == []  # 1.0 is no multiple of 0.3: not looked at
    assert _grid_problems(1.0, 1.0, 0.3, 0.2, 0.3, []) == []  # 0.3 is no multiple of 0.2: not looked at
    h = 0.001
    assert _grid_problems(0.0, 1.0, h, h * (1 + 1e-9), 0.002, []) == []


def test_scenario_parts_build_what_they_describe():
    """The parts of a parsed scenario build the objects they describe from their own fields
    (the vehicle PD, each arm's PID, feed-forward, IK reference and static torques), the
    references are evaluated at the time asked, x0 holds the initial state, the current is
    sampled on the scenario's grid and every switching time is listed with its field."""
    from dataclasses import replace

    from uvmms_control.feedforward import GravityFeedforward
    from uvmms_control.references import make_reference
    from uvmms_control.vehicle_pd import rpy_from_quat

    d = _base()
    d["vehicle_controller"] = {"mode": "world_depth", "allocation": "bounded", "thrust_limits": {"min": -30, "max": 40}}
    d["vehicle_reference"] = {"z": {"type": "sine", "amplitude": 0.5, "period": 4.0},
                              "x": {"type": "ramp", "slope": 0.1, "t0": 1.0}}
    pid = {"mode": "joint", "gains": {"kp": [1, 2, 3], "ki": [0.1, 0.2, 0.3], "kd": [0.01, 0.02, 0.03]},
           "effort_limit": [4, 5, 6], "reference": {"q1": 0, "q2": 0, "q3": 0}}
    d["arms"] = {"arm2": dict(pid, start="equilibrium"), "arm3": dict(pid, feedforward="gravity"),
                 "arm4": {"mode": "task", "reference": {"x": 0.24, "y": 0, "z": 0.11}}}
    q, qd = [0.0] * 3 + [0.3, 0.5, -0.4] + [0.0] * 6, [0.01 * k for k in range(12)]
    d["initial_state"] = {"vehicle": {"position": [1, 2, 3], "rpy": [0.2, -0.1, 0.3], "twist": [1, 2, 3, 4, 5, 6]},
                          "arms": {f"arm{k + 1}": {"q": q[3 * k:3 * k + 3], "qd": qd[3 * k:3 * k + 3]} for k in range(4)}}
    sc = _parse(d)
    m, x0 = sc.model, sc.x0()
    # x0 = [p, Q, nu, q, qd]; the attitude back from Q to 1e-12 rad (rounding, measured 1e-16)
    assert x0[:3].tolist() == [1.0, 2.0, 3.0] and x0[7:13].tolist() == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    assert x0[13:25].tolist() == q and x0[25:37].tolist() == qd
    assert np.allclose(rpy_from_quat(x0[3:7]), [0.2, -0.1, 0.3], rtol=0, atol=1e-12)
    # the vehicle PD from the controller's fields
    vc = sc.vehicle_controller
    pd = vc.build(m)
    assert np.array_equal(pd.T, m.thruster_matrix) and pd.kp.tolist() == TABLE4_KP.tolist()
    assert pd.kd.tolist() == TABLE4_KD.tolist() and pd.mode == "world_depth" and pd.allocation == "bounded"
    assert pd.thrust_min.tolist() == [-30.0] * 8 and pd.thrust_max.tolist() == [40.0] * 8
    assert pd.dof_mask.tolist() == [False, False, True, False, False, False]
    mask = np.array([True, False, True, False, False, True])  # a mask of its own (world_depth implies z only)
    assert replace(vc, mode="full", dof_mask=mask).build(m).dof_mask.tolist() == mask.tolist()
    # the references at t = 1.5 s: z = 0.5 sin(2 pi t / 4), x = 0.1 (t - 1)
    w = 2 * math.pi / 4.0
    eta, rate = sc.vehicle_reference_at(1.5)
    assert eta == pytest.approx([0.05, 0, 0.5 * math.sin(w * 1.5), 0, 0, 0], abs=1e-15)
    assert rate == pytest.approx([0.1, 0, 0.5 * w * math.cos(w * 1.5), 0, 0, 0], abs=1e-15)
    # the arms: static torques of arm 2 at its own joints and the vehicle's attitude
    a1, a2, a3, a4 = sc.arms
    tau = GravityFeedforward(m, 1).torque(x0[3:7], np.array([0.3, 0.5, -0.4]))
    assert np.abs(tau).max() > 1e-3 and a2.static_torque(m, x0).tolist() == tau.tolist()
    assert a1.initial_integral(m, x0) is None and a3.initial_integral(m, x0) is None
    I0 = a2.initial_integral(m, x0)
    assert I0 is not None and np.abs(I0).max() > 0
    for a, integral in ((a2, I0), (a3, np.zeros(3))):
        c = a.build_pid(m, x0)
        assert (c.kp.tolist(), c.ki.tolist(), c.kd.tolist()) == ([1, 2, 3], [0.1, 0.2, 0.3], [0.01, 0.02, 0.03])
        assert c.effort_limit.tolist() == [4.0, 5.0, 6.0] and c._integral0.tolist() == integral.tolist()
    assert a1.build_pid(m, x0) is None and a2.build_feedforward(m) is None
    ff = a3.build_feedforward(m)
    assert ff.model is m and ff.slice == m.arm_slice(2)
    # the task arm: its IK reference starts from the q0 given, reference_at advances it
    assert a4.build_task(m) is not None and a1.build_task(m) is None
    task = a4.build_task(m, np.array([0.1, 0.2, 0.3]))
    assert task.refs == a4.task_reference and task.ik.get_state().tolist() == [0.1, 0.2, 0.3]
    fresh = a4.build_task(m, np.array([0.1, 0.2, 0.3])).evaluate(1.0)
    got = a4.reference_at(1.0, task)
    assert got[0].tolist() == fresh.q_ref.tolist() and got[1].tolist() == fresh.qd_ref.tolist()
    # task_reference_at: the position part (the first three) of a pose reference at t
    six = tuple(make_reference({"type": "sine", "amplitude": 0.1 * (k + 1), "period": 4.0}, f"r{k}", None)
                for k in range(6))
    p, v = replace(a4, task_reference=six).task_reference_at(1.5)
    assert p == pytest.approx([0.1 * k * math.sin(w * 1.5) for k in (1, 2, 3)], abs=1e-15)
    assert v == pytest.approx([0.1 * k * w * math.cos(w * 1.5) for k in (1, 2, 3)], abs=1e-15)
    # breakpoints: joint, task, current and payload switching times, each with its field
    d = yaml.safe_load((SCEN / "payload_pickup.yaml").read_text())
    d["arms"]["arm2"] = dict(d["arms"]["arm2"], reference={"q1": {"type": "ramp", "slope": 0.1, "start": 0.4}, "q2": 0,
                                                           "q3": 0})
    d["arms"]["arm4"] = {"mode": "task", "reference": {"x": {"type": "ramp", "slope": 0.01, "offset": 0.24, "end": 0.6},
                                                        "y": 0, "z": 0.11}}
    d["current"] = {"type": "table", "times": [0.5, 1.5], "velocity": [[0, 0, 0], [0.1, 0, 0]]}
    sc = parse_scenario(d, str(SCEN / "payload_pickup.yaml"))
    assert sc.breakpoints() == [("arms.arm2.reference.q1", 0.4), ("arms.arm4.reference.x", 0.6),
                                ("current.times[0]", 0.5), ("current.times[1]", 1.5),
                                ("payload.pickup_time", 0.2), ("payload.release_time", 1.2)]
    d2 = dict(d, flow={"water_depth": 30.0, "parts": [
        {"type": "regular_wave", "height": 0.2, "period": 5.0},
        {"type": "uniform", "current": {"type": "table", "times": [0.3, 0.9], "velocity": [[0, 0, 0], [0.1, 0, 0]]}}]})
    del d2["current"]
    assert parse_scenario(d2, str(SCEN / "payload_pickup.yaml")).breakpoints() == [  # a flow's table currents too
        ("arms.arm2.reference.q1", 0.4), ("arms.arm4.reference.x", 0.6),
        ("flow.parts[1].current.times[0]", 0.3), ("flow.parts[1].current.times[1]", 0.9),
        ("payload.pickup_time", 0.2), ("payload.release_time", 1.2)]
    s = sc.current_sampler()
    assert s.model is sc.current and (s.t0, s.h) == (sc.start_time, sc.step_size) == (0.0, 0.002)
    assert sc.current_sampler(0.004).h == 0.004


def test_load_scenario_reads_a_file_beside_its_system(tmp_path):
    """A file on disk: its name and source from the path, the system and reference tables
    resolved in the file's own folder (not the working directory), and bad YAML reported
    as a ScenarioFileError naming the file."""
    from uvmms_control.scenario_reader import load_scenario

    (tmp_path / "sys.yaml").write_text((ROOT / "systems" / "paper_uvmms.yaml").read_text())
    (tmp_path / "q.csv").write_text("time,q1\n0,0\n10,0.5\n55,0.5\n")
    d = _base()
    d["system"] = "sys.yaml"
    d.pop("name")
    d["definitions"]["arm"]["reference"]["q2"] = {"type": "table", "file": "q.csv", "column": "q1"}
    path = tmp_path / "my_run.yaml"
    path.write_text(yaml.safe_dump(d))
    sc = load_scenario(str(path))
    assert sc.name == "my_run" and sc.source == str(path) and sc.system_path == (tmp_path / "sys.yaml").resolve()
    assert sc.arms[0].joint_reference[1].value(10.0) == 0.5 and sc.arms[0].joint_reference[1].value(5.0) == 0.25
    path.write_text("format: [")
    with pytest.raises(ScenarioFileError) as info:
        load_scenario(path)
    assert str(info.value).startswith(f"{path}: line ") and "not valid YAML" in str(info.value)


def test_arm_checks_on_other_systems_and_later_arms():
    """A 3-joint gain preset on a 4-joint arm names the arm's gains; the equilibrium check
    looks at every arm (here the third, after an arm it skips) and states the static torque
    at the file's initial state (attitude and joint angles), as GravityFeedforward gives it."""
    from uvmms_control.feedforward import GravityFeedforward

    d = yaml.safe_load((SCEN / "bluerov2_steps.yaml").read_text())
    d["arms"]["alpha"]["gains"] = "table5"
    with pytest.raises(ScenarioFileError) as info:
        parse_scenario(d, str(SCEN / "bluerov2_steps.yaml"))
    assert info.value.problems == [("arms.alpha.gains", "preset 'table5' is for 3-joint arms, this arm has 4 joints; "
                                                        "give {kp, ki, kd}")]
    d = _base()
    d["arms"]["arm3"] = dict(d["arms"]["arm3"], start="equilibrium",
                             gains={"kp": [1, 1, 1], "ki": [0.1, 0.0, 0.1], "kd": [0, 0, 0]})
    d["initial_state"] = {"vehicle": {"rpy": [0.3, -0.2, 0.1]}, "arms": {"arm3": {"q": [0.4, 0.6, -0.5]}}}
    with pytest.raises(ScenarioFileError) as info:
        _parse(d)
    sc = _parse({**d, "arms": {**d["arms"], "arm3": dict(d["arms"]["arm3"], feedforward="gravity")}})
    m = sc.model
    tau = GravityFeedforward(m, 2).torque(sc.x0()[3:7], np.array([0.4, 0.6, -0.5]))
    assert info.value.problems == [("arms.arm3.start", f"'equilibrium' presets the integrators, but q2 has ki = 0 and a "
                                                       f"static torque of {tau[1]:.3g} at the initial state; give it "
                                                       "ki > 0 or set feedforward: gravity")]


def test_signals_step_size_default_and_what_modes_see_of_the_initial_state():
    """A valid list of signals is kept as given (order and subset); without step_size the
    run takes DEFAULT_STEP_SIZE (1 ms), and the integration step and record interval follow
    it; an arm mode's ``complete`` receives the file's initial state as x0 (a mode defined
    here records it; the registry is restored), and a hold arm holds the file's joint angles."""
    import uvmms_control.arm_modes as am
    from uvmms_control.arm_modes import JointMode, register
    from uvmms_control.references import Constant
    from uvmms_control.scenario_spec import DEFAULT_STEP_SIZE
    from uvmms_control.vehicle_pd import rpy_from_quat

    d = _base()
    d.pop("step_size")
    d.pop("integration_step", None)
    d["record"] = {"signals": ["thrust", "arms.q", "vehicle.rpy"]}
    sc = _parse(d)
    assert sc.record.signals == ("thrust", "arms.q", "vehicle.rpy")
    assert DEFAULT_STEP_SIZE == 1e-3 and (sc.step_size, sc.integration_step, sc.record.interval) == (1e-3, 1e-3, 1e-3)

    seen = []

    class Probe(JointMode):  # joint PID on q_ref = 0, without gains of its own; records the x0 its complete gets
        name = "x0_probe_test"
        options = ()

        def read(self, rd, am_, path, name, L):
            return {"joint_reference": (Constant(0.0),) * L}

        def complete(self, spec, model, x0):
            seen.append(np.array(x0))
            return spec

    d = _base()
    d["arms"] = {"arm1": {"mode": "x0_probe_test"}, "arm3": {"mode": "hold", "gains": "table5"}}
    d["initial_state"] = {"vehicle": {"position": [1, 2, 3], "rpy": [0.2, -0.1, 0.3], "twist": [1, 2, 3, 4, 5, 6]},
                          "arms": {"arm1": {"q": [0.1, 0.2, 0.3], "qd": [0.4, 0.5, 0.6]},
                                   "arm3": {"q": [0.3, -0.5, 0.8], "qd": [1, 2, 3]}}}
    saved = dict(am._REGISTRY)
    try:
        register(Probe())
        sc = _parse(d)
    finally:
        am._REGISTRY.clear()
        am._REGISTRY.update(saved)
    (x0,) = seen  # complete is called once per arm, and only the probe arm records
    assert x0.tolist() == sc.x0().tolist()  # the whole state [p, Q, nu, q, qd], bitwise
    assert x0[:3].tolist() == [1, 2, 3] and x0[7:13].tolist() == [1, 2, 3, 4, 5, 6]
    assert x0[13:16].tolist() == [0.1, 0.2, 0.3] and x0[25:28].tolist() == [0.4, 0.5, 0.6]
    # the attitude back from Q to 1e-12 rad (rounding, measured 1e-16)
    assert np.allclose(rpy_from_quat(x0[3:7]), [0.2, -0.1, 0.3], rtol=0, atol=1e-12)
    assert [r.value(7.0) for r in sc.arms[2].joint_reference] == [0.3, -0.5, 0.8]
    a1 = sc.arms[0]  # a controlled mode that reads no gains gets zero gains (not a preset)
    assert (a1.kp.tolist(), a1.ki.tolist(), a1.kd.tolist()) == ([0.0] * 3,) * 3


def test_units_a_file_may_replace(tmp_path):
    """``units`` may name exactly the units the scenario has: the references, the vehicle
    controller only when enabled, the thruster model, each controlled arm's controller,
    the current and the payload when present. Every entry is read past a refused one, and
    an absolute FMU path is kept as written."""
    d = yaml.safe_load((SCEN / "payload_pickup.yaml").read_text())
    d.update(thrusters=dict(T200), current={"type": "constant", "velocity": [0.1, 0.0, 0.0]})
    src = str(SCEN / "payload_pickup.yaml")
    d["units"] = {"vehicle": "v.fmu", "vehicle_controller": "pd.txt", "arm1_controller": "pid.fmu",
                  "arm2_controller": "pd.txt"}
    every = ["arm1_controller", "arm2_controller", "arm3_controller", "arm4_controller", "current", "payload",
             "references", "thrusters", "vehicle_controller"]
    assert_problems(ScenarioFileError, lambda: parse_scenario(copy.deepcopy(d), src), src, [
        ("units.vehicle", f"unknown key; expected one of {every}"),
        ("units.vehicle_controller", "expected the path of an FMU file (.fmu), got 'pd.txt'"),
        ("units.arm1_controller", f"FMU file 'pid.fmu' does not exist (looked for {SCEN / 'pid.fmu'})"),
        ("units.arm2_controller", "expected the path of an FMU file (.fmu), got 'pd.txt'")])
    (tmp_path / "sub").mkdir()
    for n in every:
        (tmp_path / f"{n}.fmu").write_bytes(b"")
    given = {n: str(tmp_path / "sub" / ".." / f"{n}.fmu") for n in every}
    d["units"] = given
    assert parse_scenario(d, src).unit_fmus == {n: Path(p) for n, p in given.items()}
    d = _base()
    d["vehicle_controller"]["enabled"] = False  # a disabled controller is no unit to replace
    d["units"] = {"vehicle_controller": "pd.fmu"}
    assert_problems(ScenarioFileError, lambda: _parse(d), SRC, [
        ("units.vehicle_controller", "unknown key; expected one of ['arm1_controller', 'arm2_controller', "
                                     "'arm3_controller', 'arm4_controller', 'references']")])
