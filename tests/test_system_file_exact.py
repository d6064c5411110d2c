"""The system-file validator's messages, exactly, and its accepted values at the edges.

One table: each case changes one field of the paper's system (already loaded, no YAML
parsing: ``parse_system`` on a dict, about 10 ms a case) and gives the complete list of
problems it must cause, ``(field path, message)``, compared for equality. The message is
what the user reads: the field path that names where, and the expectation with the value
found; a case that reports at the wrong path, drops the expectation, reports a second
problem for the same cause or none at all fails. The printed error is one line per
problem, ``file: field: message`` (``file: message`` without a field).

Then the boundaries the validator draws (zero mass refused, zero volume accepted, a
triangle-inequality inertia exactly on the edge accepted, the magnitude cap), the number
expressions, the defaults, and the round trip through ``spec_to_dict``.
"""
from __future__ import annotations

import copy
import json
import math

import numpy as np
import pytest
import yaml

from tests.conftest import ROOT
from tests.file_edits import assert_problems, put as _put, drop as _drop, both as _both
from uvmms_physics.system_file import (RESERVED_UNIT_NAMES, JointSpec, SystemFileError, joint_hardware_to_dict,
                                       parse_system, spec_to_dict)

SRC = "systems/bad.yaml"
PAPER = json.loads(json.dumps(yaml.safe_load((ROOT / "systems" / "paper_uvmms.yaml").read_text())))
L3 = "manipulators[1].joints[2].link"  # the third link of the second arm
J0 = "manipulators[0].joints[0]"
NUM = "expected a number (or an expression like 'pi/2'), got "
TOP_KEYS = "['accept_warnings', 'definitions', 'description', 'environment', 'format', 'manipulators', 'name', 'vehicle']"
ARM_KEYS = "['attachment', 'contacts', 'end_effector', 'joints', 'name']"
BODY_KEYS = ("['added_inertia', 'angular_damping', 'center_of_buoyancy', 'center_of_gravity', 'hydrodynamics', "
             "'inertia', 'linear_damping', 'mass', 'shape', 'volume']")
MATRIX = "expected a 3x3 matrix (nested lists) or a list of 3 diagonal values, got "
COLLIDE = "collide: the joint controller of an arm is named '<arm>_controller'"


def _paper():
    return copy.deepcopy(PAPER)


def _link(d, arm=1, joint=2):
    return d["manipulators"][arm]["joints"][joint]["link"]


def _joint(d, arm=0, joint=0):
    return d["manipulators"][arm]["joints"][joint]


def _thr(d):
    return d["vehicle"]["thrusters"]


TOP = lambda d: d  # noqa: E731
ENV = lambda d: d["environment"]  # noqa: E731
VEH = lambda d: d["vehicle"]  # noqa: E731
VBODY = lambda d: d["vehicle"]["body"]  # noqa: E731
ARM0 = lambda d: d["manipulators"][0]  # noqa: E731
ARM1 = lambda d: d["manipulators"][1]  # noqa: E731

PAPER_TERM = ("a coefficient of the paper's model on a body with Fossen's model (shape, or hydrodynamics with model: "
              "fossen); the two are never mixed: remove it, or put its Fossen equivalent under hydrodynamics")


def _shaped(shape, **extra):
    """Link 3 of arm 2 given by a shape instead of the paper's coefficients and volume."""
    def change(d):
        b = _link(d)
        for key in ("volume", "added_inertia", "linear_damping", "angular_damping"):
            del b[key]
        b.update(shape=shape, **extra)
    return change


# (id, change of the paper's dict, [(field, message), ...] exactly)
CASES = [
    # -- top level, environment
    ("unknown top-level key", _put(TOP, "colour", "yellow"), [("colour", f"unknown key; expected one of {TOP_KEYS}")]),
    ("missing format", _drop(TOP, "format"), [("format", "missing required key")]),
    ("wrong format", _put(TOP, "format", "uvmms-system/2"),
     [("format", "expected 'uvmms-system/1', got 'uvmms-system/2'")]),
    ("environment a list", _put(TOP, "environment", []),
     [("environment", "expected a mapping with keys ['fluid_acceleration', 'fluid_density', 'fluid_velocity', "
                      "'gravity'], got list")]),
    ("negative gravity", _put(ENV, "gravity", -9.81), [("environment.gravity", "expected a non-negative number, got -9.81")]),
    ("negative fluid density", _put(ENV, "fluid_density", -1000),
     [("environment.fluid_density", "expected a non-negative number, got -1000.0")]),
    ("fluid velocity of 2", _put(ENV, "fluid_velocity", [0.1, 0.0]),
     [("environment.fluid_velocity", "expected a list of 3 numbers, got a list of 2")]),
    ("fluid acceleration a string", _put(ENV, "fluid_acceleration", "still"),
     [("environment.fluid_acceleration", "expected a list of 3 numbers, got 'still'")]),
    ("fluid velocity component not a number", _put(ENV, "fluid_velocity", [0.0, "fast", 0.0]),
     [("environment.fluid_velocity[1]", NUM + "'fast'")]),
    ("accept_warnings not a list", _put(TOP, "accept_warnings", "vehicle.body.volume"),
     [("accept_warnings", "expected a list of field names (e.g. vehicle.body.volume), got 'vehicle.body.volume'")]),
    ("accept_warnings not strings", _put(TOP, "accept_warnings", [1]),
     [("accept_warnings", "expected a list of field names (e.g. vehicle.body.volume), got [1]")]),
    # -- vehicle
    ("missing vehicle", _drop(TOP, "vehicle"), [("vehicle", "missing required key")]),
    ("vehicle without body", _drop(VEH, "body"), [("vehicle.body", "missing required key")]),
    ("unknown vehicle key", _put(VEH, "colour", 1),
     [("vehicle.colour", "unknown key; expected one of ['body', 'fixed', 'geometry', 'thrusters']")]),
    ("geometry without size", _put(VEH, "geometry", {"center": [0, 0, 0]}), [("vehicle.geometry.size", "missing required key")]),
    ("geometry of negative size", _put(VEH, "geometry", {"size": [1, -0.5, 0.3]}),
     [("vehicle.geometry.size[1]", "expected a positive number, got -0.5")]),
    ("fixed not a boolean", _put(VEH, "fixed", "sometimes"), [("vehicle.fixed", "expected true or false, got 'sometimes'")]),
    ("fixed 1", _put(VEH, "fixed", 1), [("vehicle.fixed", "expected true or false, got 1")]),
    ("body a number", _put(VEH, "body", 11.5), [("vehicle.body", f"expected a mapping with keys {BODY_KEYS}, got float")]),
    ("thrusters without configuration", _drop(_thr, "configuration"),
     [("vehicle.thrusters.configuration", "missing required key")]),
    # a list is the per-thruster form (docs/system-file.md): each entry must be a mapping
    ("thrusters a list of numbers", _put(VEH, "thrusters", [1]),
     [("vehicle.thrusters[0]", "expected a mapping with keys ['direction', 'max_force', 'min_force', 'name', "
                               "'position'], got int")]),
    ("thrusters a number", _put(VEH, "thrusters", 1),
     [("vehicle.thrusters", "expected a mapping with keys ['configuration', 'max_force', 'min_force'], got int")]),
    ("configuration of 5 rows", lambda d: _thr(d)["configuration"].pop(),
     [("vehicle.thrusters.configuration", "expected 6 rows (Fx, Fy, Fz, Mx, My, Mz) of equal length, one column per "
                                          "thruster, got 5 rows of lengths [8, 8, 8, 8, 8]")]),
    ("configuration rows of unequal length", lambda d: _thr(d)["configuration"][4].pop(),
     [("vehicle.thrusters.configuration", "expected 6 rows (Fx, Fy, Fz, Mx, My, Mz) of equal length, one column per "
                                          "thruster, got 6 rows of lengths [8, 8, 8, 8, 7, 8]")]),
    ("configuration row not a list", lambda d: _thr(d)["configuration"].__setitem__(2, 0.5),
     [("vehicle.thrusters.configuration", "expected 6 rows (Fx, Fy, Fz, Mx, My, Mz) of equal length, one column per "
                                          "thruster, got 6 rows of lengths [8, 8, 0.5, 8, 8, 8]")]),
    ("configuration of empty rows", _put(_thr, "configuration", [[]] * 6),
     [("vehicle.thrusters.configuration", "expected 6 rows (Fx, Fy, Fz, Mx, My, Mz) of equal length, one column per "
                                          "thruster, got 6 rows of lengths [0, 0, 0, 0, 0, 0]")]),
    ("configuration a string", _put(_thr, "configuration", "vectored"),
     [("vehicle.thrusters.configuration", "expected 6 rows (Fx, Fy, Fz, Mx, My, Mz) of equal length, one column per "
                                          "thruster, got 'vectored'")]),
    ("configuration entry not a number", lambda d: _thr(d)["configuration"][1].__setitem__(2, "x"),
     [("vehicle.thrusters.configuration[1][2]", NUM + "'x'")]),
    ("min_force of 7", _put(_thr, "min_force", [-40.0] * 7),
     [("vehicle.thrusters.min_force", "expected a list of 8 numbers, got a list of 7")]),
    ("max_force not a number", _put(_thr, "max_force", "big"), [("vehicle.thrusters.max_force", NUM + "'big'")]),
    ("min_force above max_force", lambda d: _thr(d).update(min_force=60.0, max_force=50.0),
     [("vehicle.thrusters", "min_force must not exceed max_force (thrusters [1, 2, 3, 4, 5, 6, 7, 8], counted from 1)")]),
    ("min_force above max_force for thrusters 2 and 8",
     lambda d: _thr(d).update(min_force=[-40.0] * 8, max_force=[50.0, -45.0] + [50.0] * 5 + [-40.5]),
     [("vehicle.thrusters", "min_force must not exceed max_force (thrusters [2, 8], counted from 1)")]),
    # -- manipulators
    ("manipulators a mapping", _put(TOP, "manipulators", {}), [("manipulators", "expected a list of manipulators, got dict")]),
    ("arm a number", lambda d: d["manipulators"].__setitem__(1, 3),
     [("manipulators[1]", f"expected a mapping with keys {ARM_KEYS}, got int")]),
    ("arm name with a space", _put(ARM0, "name", "arm 1"),
     [("manipulators[0].name", "expected an identifier-like name, got 'arm 1'")]),
    ("arm name a number", _put(ARM0, "name", 7), [("manipulators[0].name", "expected an identifier-like name, got 7")]),
    ("duplicate arm name, other case", _put(lambda d: d["manipulators"][2], "name", "ARM1"),
     [("manipulators[2].name", "duplicate manipulator name 'ARM1' (names are compared ignoring case: they name files)")]),
    ("arm named like a unit", _put(ARM0, "name", "Vehicle_Controller"),
     [("manipulators[0].name", "'Vehicle_Controller' is the name of another unit of a run; choose a name other than "
                               "['vehicle', 'references', 'vehicle_controller']")]),
    ("arm named like an earlier arm's controller", _put(ARM1, "name", "ARM1_controller"),
     [("manipulators[1].name", f"'ARM1_controller' and arm 'arm1' {COLLIDE}")]),
    ("arm whose controller is an earlier arm's name", _both(_put(ARM0, "name", "Arm2_Controller"), _put(ARM1, "name", "arm2")),
     [("manipulators[1].name", f"'arm2' and arm 'Arm2_Controller' {COLLIDE}")]),
    ("unknown attachment key", _put(lambda d: d["manipulators"][0]["attachment"], "xyz", 0),
     [("manipulators[0].attachment.xyz", "unknown key; expected one of ['position', 'rpy']")]),
    ("attachment rpy of 2", _put(lambda d: d["manipulators"][0]["attachment"], "rpy", [0, 0]),
     [("manipulators[0].attachment.rpy", "expected a list of 3 numbers, got a list of 2")]),
    ("attachment position of 4", _put(lambda d: d["manipulators"][0]["attachment"], "position", [0, 0, 0, 0]),
     [("manipulators[0].attachment.position", "expected a list of 3 numbers, got a list of 4")]),
    ("no joints", _put(ARM1, "joints", []),
     [("manipulators[1].joints", "expected a non-empty list of joints (an arm needs at least one link)")]),
    ("joints a mapping", _put(ARM1, "joints", {"type": "revolute"}),
     [("manipulators[1].joints", "expected a non-empty list of joints (an arm needs at least one link)")]),
    ("missing end effector", _drop(ARM1, "end_effector"), [("manipulators[1].end_effector", "missing required key")]),
    ("end effector of 2", _put(ARM1, "end_effector", [0.25, 0.0]),
     [("manipulators[1].end_effector", "expected a list of 3 numbers, got a list of 2")]),
    # -- joints
    ("joint a string", lambda d: d["manipulators"][0]["joints"].__setitem__(0, "revolute"),
     [(J0, "expected a mapping with keys ['armature', 'dh', 'effort_limit', 'friction', 'limits', 'link', 'type'], "
           "got str")]),
    ("unknown joint type", _put(_joint, "type", "spherical"),
     [(f"{J0}.type", "unknown joint type 'spherical'; expected 'revolute' or 'prismatic'")]),
    ("missing joint type", _drop(_joint, "type"), [(f"{J0}.type", "missing required key")]),
    ("missing link", _drop(_joint, "link"), [(f"{J0}.link", "missing required key")]),
    ("unknown dh key", _put(lambda d: _joint(d)["dh"], "r", 0.1),
     [(f"{J0}.dh.r", "unknown key; expected one of ['a', 'alpha', 'd', 'theta']")]),
    ("dh a list", _put(_joint, "dh", [0.0]),
     [(f"{J0}.dh", "expected a mapping with keys ['a', 'alpha', 'd', 'theta'], got list")]),
    ("division by zero in dh.alpha", _put(lambda d: _joint(d)["dh"], "alpha", "pi/0"), [(f"{J0}.dh.alpha", NUM + "'pi/0'")]),
    ("dh.a not a number", _put(lambda d: _joint(d)["dh"], "a", [1]), [(f"{J0}.dh.a", NUM + "[1]")]),
    ("dh.theta not a number", _put(lambda d: _joint(d)["dh"], "theta", "ninety"), [(f"{J0}.dh.theta", NUM + "'ninety'")]),
    ("dh.d not a number", _put(lambda d: _joint(d)["dh"], "d", "x"), [(f"{J0}.dh.d", NUM + "'x'")]),
    ("zero effort limit", _put(_joint, "effort_limit", 0), [(f"{J0}.effort_limit", "expected a positive number, got 0.0")]),
    ("limits without stiffness", _put(_joint, "limits", {"lower": -1.0}),
     [(f"{J0}.limits.stiffness", "missing required key")]),
    ("limits without a position", _put(_joint, "limits", {"stiffness": 100.0}),
     [(f"{J0}.limits", "expected lower, upper or both (rad or m): a stop needs a position")]),
    ("limits lower = upper", _put(_joint, "limits", {"lower": 1.0, "upper": 1.0, "stiffness": 100.0}),
     [(f"{J0}.limits", "expected lower < upper, got lower 1.0, upper 1.0")]),
    ("limits zero stiffness", _put(_joint, "limits", {"upper": 1.0, "stiffness": 0.0}),
     [(f"{J0}.limits.stiffness", "expected a positive number, got 0.0")]),
    ("limits negative damping", _put(_joint, "limits", {"upper": 1.0, "stiffness": 10.0, "damping": -1.0}),
     [(f"{J0}.limits.damping", "expected a non-negative number, got -1.0")]),
    ("limits lower not a number", _put(_joint, "limits", {"lower": "low", "stiffness": 10.0}),
     [(f"{J0}.limits.lower", NUM + "'low'")]),
    ("limits a list", _put(_joint, "limits", [1.0]),
     [(f"{J0}.limits", "expected a mapping with keys ['damping', 'lower', 'stiffness', 'upper'], got list")]),
    ("Coulomb friction without smoothing", _put(_joint, "friction", {"coulomb": 0.1}),
     [(f"{J0}.friction.smoothing_velocity", "missing: Coulomb friction needs its smoothing velocity v_s > 0 "
                                            "(tau_c tanh(qd / v_s)), rad/s or m/s")]),
    ("negative Coulomb friction", _put(_joint, "friction", {"coulomb": -0.1}),
     [(f"{J0}.friction.coulomb", "expected a non-negative number, got -0.1")]),
    ("negative viscous friction", _put(_joint, "friction", {"viscous": -0.1}),
     [(f"{J0}.friction.viscous", "expected a non-negative number, got -0.1")]),
    ("zero smoothing velocity", _put(_joint, "friction", {"coulomb": 0.1, "smoothing_velocity": 0}),
     [(f"{J0}.friction.smoothing_velocity", "expected a positive number, got 0.0")]),
    ("unknown friction key", _put(_joint, "friction", {"static": 0.1}),
     [(f"{J0}.friction.static", "unknown key; expected one of ['coulomb', 'smoothing_velocity', 'viscous']")]),
    ("limits upper a word", _put(_joint, "limits", {"upper": "high", "stiffness": 10.0}),
     [(f"{J0}.limits.upper", NUM + "'high'")]),
    ("limits lower beyond the magnitude cap", _put(_joint, "limits", {"lower": -2e12, "stiffness": 10.0}),
     [(f"{J0}.limits.lower", "expected a number of magnitude at most 1e+12 (SI units), got -2000000000000.0")]),
    ("Coulomb friction beyond the magnitude cap", _put(_joint, "friction", {"coulomb": 2e12, "smoothing_velocity": 0.1}),
     [(f"{J0}.friction.coulomb", "expected a number of magnitude at most 1e+12 (SI units), got 2000000000000.0")]),
    ("negative armature", _put(_joint, "armature", -1e-3), [(f"{J0}.armature", "expected a non-negative number, got -0.001")]),
    # -- bodies: numbers
    ("unknown body key", _put(_link, "density", 1200.0), [(f"{L3}.density", f"unknown key; expected one of {BODY_KEYS}")]),
    ("missing volume", _drop(_link, "volume"), [(f"{L3}.volume", "missing required key")]),
    ("missing mass", _drop(_link, "mass"), [(f"{L3}.mass", "missing required key")]),
    ("missing inertia", _drop(_link, "inertia"), [(f"{L3}.inertia", "missing required key")]),
    ("missing center of gravity", _drop(_link, "center_of_gravity"), [(f"{L3}.center_of_gravity", "missing required key")]),
    ("negative mass", _put(_link, "mass", -0.217), [(f"{L3}.mass", "expected a positive number, got -0.217")]),
    ("zero mass", _put(_link, "mass", 0), [(f"{L3}.mass", "expected a positive number, got 0.0")]),
    ("mass a boolean", _put(_link, "mass", True), [(f"{L3}.mass", NUM + "True")]),
    ("mass a word", _put(_link, "mass", "heavy"), [(f"{L3}.mass", NUM + "'heavy'")]),
    ("mass as code", _put(_link, "mass", "__import__('os').getcwd()"),
     [(f"{L3}.mass", NUM + "\"__import__('os').getcwd()\"")]),
    ("mass a power", _put(_link, "mass", "2**3"), [(f"{L3}.mass", NUM + "'2**3'")]),
    ("mass a call", _put(_link, "mass", "abs(1)"), [(f"{L3}.mass", NUM + "'abs(1)'")]),
    ("mass a name other than pi", _put(_link, "mass", "e"), [(f"{L3}.mass", NUM + "'e'")]),
    ("mass a boolean constant in an expression", _put(_link, "mass", "True + 1"), [(f"{L3}.mass", NUM + "'True + 1'")]),
    ("mass a string constant in an expression", _put(_link, "mass", "'1'"), [(f"{L3}.mass", NUM + "\"'1'\"")]),
    ("mass an inverted expression", _put(_link, "mass", "~1"), [(f"{L3}.mass", NUM + "'~1'")]),
    ("mass of a huge expression", _put(_link, "mass", "9" * 400 + ".0"), [(f"{L3}.mass", "expected a finite number, got inf")]),
    ("mass beyond the float range", _put(_link, "mass", 10 ** 400), [(f"{L3}.mass", "expected a finite number, got inf")]),
    ("mass of 2e12", _put(_link, "mass", 2e12),
     [(f"{L3}.mass", "expected a number of magnitude at most 1e+12 (SI units), got 2000000000000.0")]),
    ("negative mass of -2e12", _put(_link, "mass", -2e12),
     [(f"{L3}.mass", "expected a number of magnitude at most 1e+12 (SI units), got -2000000000000.0")]),
    ("NaN volume", _put(_link, "volume", math.nan), [(f"{L3}.volume", "expected a finite number, got nan")]),
    ("negative volume", _put(_link, "volume", -0.01), [(f"{L3}.volume", "expected a non-negative number, got -0.01")]),
    ("center of gravity of 2", _put(_link, "center_of_gravity", [0.05, 0.0]),
     [(f"{L3}.center_of_gravity", "expected a list of 3 numbers, got a list of 2")]),
    ("center of gravity with inf", _put(_link, "center_of_gravity", [0.05, math.inf, 0.0]),
     [(f"{L3}.center_of_gravity[1]", "expected a finite number, got inf")]),
    ("center of buoyancy of 4", _put(_link, "center_of_buoyancy", [0, 0, 0, 0]),
     [(f"{L3}.center_of_buoyancy", "expected a list of 3 numbers, got a list of 4")]),
    # -- bodies: matrices
    ("inertia 3x2", _put(_link, "inertia", [[1e-4, 0.0], [0.0, 1e-4], [0.0, 0.0]]),
     [(f"{L3}.inertia", MATRIX + "[[0.0001, 0.0], [0.0, 0.0001], [0.0, 0.0]]")]),
    ("inertia of 2 values", _put(_link, "inertia", [1e-4, 1e-4]), [(f"{L3}.inertia", MATRIX + "[0.0001, 0.0001]")]),
    ("inertia a number", _put(_link, "inertia", 1e-4), [(f"{L3}.inertia", MATRIX + "0.0001")]),
    ("inertia rows mixed", _put(_link, "inertia", [[1e-4, 0, 0], 1e-4, 1e-4]),
     [(f"{L3}.inertia", MATRIX + "[[0.0001, 0, 0], 0.0001, 0.0001]")]),
    ("inertia entry NaN", _put(_link, "inertia", [[7e-5, 0, 0], [0, math.nan, 0], [0, 0, 1.4e-3]]),
     [(f"{L3}.inertia[1][1]", "expected a finite number, got nan")]),
    ("inertia diagonal entry a word", _put(_link, "inertia", [7e-5, "big", 1.4e-3]), [(f"{L3}.inertia[1]", NUM + "'big'")]),
    ("non-symmetric inertia", _put(_link, "inertia", [[7e-5, 1e-5, 0.0], [0.0, 1.4e-3, 0.0], [0.0, 0.0, 1.4e-3]]),
     [(f"{L3}.inertia", "expected a symmetric matrix")]),
    ("indefinite inertia", _put(_link, "inertia", [1e-3, -1e-3, 1e-3]),
     [(f"{L3}.inertia", "expected a positive-definite inertia, eigenvalues [-0.001, 0.001, 0.001]")]),
    ("zero moment of inertia", _put(_link, "inertia", [0.0, 1e-3, 1e-3]),
     [(f"{L3}.inertia", "expected a positive-definite inertia, eigenvalues [0.0, 0.001, 0.001]")]),
    ("singular inertia by a hair", _put(_link, "inertia", [1e-16, 1e-3, 1e-3]),
     [(f"{L3}.inertia", "expected a positive-definite inertia, eigenvalues [1e-16, 0.001, 0.001] (the smallest is "
                        "below 1e-12 of the largest: a singular inertia)")]),
    ("triangle inequality", _put(_link, "inertia", [1e-4, 1e-4, 1e-3]),
     [(f"{L3}.inertia", "principal moments [0.0001, 0.0001, 0.001] violate the triangle inequality (not a physical body)")]),
    ("triangle inequality just broken", _put(_link, "inertia", [1e-4, 1e-4, 2e-4 * (1 + 1e-8)]),
     [(f"{L3}.inertia", f"principal moments [0.0001, 0.0001, {2e-4 * (1 + 1e-8)!r}] violate the triangle inequality "
                        "(not a physical body)")]),
    ("added inertia indefinite", _put(VBODY, "added_inertia", [0.1, -0.1, 0.1]),
     [("vehicle.body.added_inertia", "expected a positive semi-definite matrix, eigenvalues [-0.1, 0.1, 0.1]")]),
    ("added inertia not symmetric", _put(VBODY, "added_inertia", [[0.1, 0.01, 0], [-0.01, 0.1, 0], [0, 0, 0.1]]),
     [("vehicle.body.added_inertia", "expected a symmetric matrix")]),
    ("linear damping that feeds energy", _put(VBODY, "linear_damping", [4.0, -6.0, 5.0]),
     [("vehicle.body.linear_damping", "expected a dissipative (symmetric part positive semi-definite) matrix, "
                                      "eigenvalues [-6.0, 4.0, 5.0]")]),
    ("angular damping that feeds energy", _put(VBODY, "angular_damping", [[1.0, 0, 0], [0, -2.0, 0], [0, 0, 1.0]]),
     [("vehicle.body.angular_damping", "expected a dissipative (symmetric part positive semi-definite) matrix, "
                                       "eigenvalues [-2.0, 1.0, 1.0]")]),
    ("angular damping 2x2", _put(VBODY, "angular_damping", [[1.0, 0], [0, 1.0]]),
     [("vehicle.body.angular_damping", MATRIX + "[[1.0, 0], [0, 1.0]]")]),
    # -- bodies: Fossen's model (a shape, or a hydrodynamics block) never mixed with the paper's
    ("shape and hydrodynamics", _shaped({"type": "sphere", "radius": 0.03}, hydrodynamics={"model": "fossen"}),
     [(f"{L3}.hydrodynamics", "a body with a shape gets Fossen's coefficients from it; give either shape or "
                              "hydrodynamics, not both")]),
    ("shape and a paper coefficient", _shaped({"type": "sphere", "radius": 0.03}, added_inertia=[1e-5] * 3),
     [(f"{L3}.added_inertia", PAPER_TERM)]),
    ("Fossen block and a paper coefficient",
     _put(_link, "hydrodynamics", {"model": "fossen", "added_mass": [0.1, 0.1, 0.1, 0, 0, 0]}),
     [(f"{L3}.{key}", PAPER_TERM) for key in ("added_inertia", "linear_damping", "angular_damping")]),
    ("shape volume that disagrees", _shaped({"type": "sphere", "radius": 0.05}, volume=5.3e-4),
     [(f"{L3}.volume", f"0.00053 m^3 disagrees with the shape's volume {4 / 3 * math.pi * 0.05 ** 3:.6g} m^3 (tolerance "
                       "0.1%); leave volume out to use the shape's, or check the units (m^3, m)")]),
    ("shape that is not a mapping", _shaped("sphere"),
     [(f"{L3}.shape", "expected a mapping with 'type' sphere, cylinder or box, got str")]),
    ("shape without volume and a bad radius", _shaped({"type": "sphere", "radius": -0.05}),
     [(f"{L3}.shape.radius", "expected a positive number, got -0.05")]),
    ("hydrodynamics model unknown", _put(_link, "hydrodynamics", {"model": "potential"}),
     [(f"{L3}.hydrodynamics.model", "expected 'paper' or 'fossen', got 'potential'")]),
    # -- tolerances of the matrix checks: 1e-12 of max(1, max|M|)
    ("inertia asymmetric by 1.5e-12 (entries below 1)", _put(_link, "inertia", [[7e-5, 1.5e-12, 0], [0, 1.4e-3, 0],
                                                                                [0, 0, 1.4e-3]]),
     [(f"{L3}.inertia", "expected a symmetric matrix")]),
    ("vehicle inertia of 10 asymmetric by 2e-11", _put(VBODY, "inertia", [[10.0, 2e-11, 0], [0, 10.0, 0], [0, 0, 10.0]]),
     [("vehicle.body.inertia", "expected a symmetric matrix")]),
    ("added inertia 1.5e-12 below zero", _put(VBODY, "added_inertia", [0.1, -1.5e-12, 0.1]),
     [("vehicle.body.added_inertia", "expected a positive semi-definite matrix, eigenvalues [-1.5e-12, 0.1, 0.1]")]),
    ("singular inertia: smallest exactly 1e-12 of the largest", _put(VBODY, "inertia", [2e-12, 2.0, 2.0]),
     [("vehicle.body.inertia", "expected a positive-definite inertia, eigenvalues [2e-12, 2.0, 2.0] (the smallest is "
                               "below 1e-12 of the largest: a singular inertia)")]),
    ("triangle inequality with three different moments", _put(VBODY, "inertia", [1.0, 2.0, 3.5]),
     [("vehicle.body.inertia", "principal moments [1.0, 2.0, 3.5] violate the triangle inequality (not a physical body)")]),
    ("inertia asymmetric by 1e-7 of entries of 0.5", _put(VBODY, "inertia", [[1.0, 0.5, 0], [0.5 + 1e-7, 1.0, 0],
                                                                              [0, 0, 1.0]]),
     [("vehicle.body.inertia", "expected a symmetric matrix")]),  # no relative tolerance: 1e-12 absolute
    ("an invalid shape and a paper coefficient", _shaped({"type": "sphere", "radius": -0.05}, added_inertia=[1e-5] * 3),
     [(f"{L3}.shape.radius", "expected a positive number, got -0.05"), (f"{L3}.added_inertia", PAPER_TERM)]),
    ("min_force equal to max_force for one thruster, above for another",
     lambda d: _thr(d).update(min_force=[-40.0] * 7 + [60.0], max_force=[50.0, 50.0, -40.0] + [50.0] * 5),
     [("vehicle.thrusters", "min_force must not exceed max_force (thrusters [8], counted from 1)")]),
    ("two bad arms", lambda d: (d["manipulators"].__setitem__(1, 3), d["manipulators"][2].update(name="arm 3")),
     [("manipulators[1]", f"expected a mapping with keys {ARM_KEYS}, got int"),
      ("manipulators[2].name", "expected an identifier-like name, got 'arm 3'")]),
    ("two bad joints", lambda d: (d["manipulators"][0]["joints"].__setitem__(0, "revolute"),
                                  _joint(d, 0, 1).update(type="ball")),
     [(J0, "expected a mapping with keys ['armature', 'dh', 'effort_limit', 'friction', 'limits', 'link', 'type'], "
           "got str"), ("manipulators[0].joints[1].type", "unknown joint type 'ball'; expected 'revolute' or 'prismatic'")]),
    # -- several at once, in file order, one per field
    ("several problems", _both(_put(TOP, "colour", 1), _put(_link, "mass", -1), _put(_link, "volume", "x"),
                               _put(_joint, "type", "ball")),
     [("colour", f"unknown key; expected one of {TOP_KEYS}"), (f"{J0}.type", "unknown joint type 'ball'; expected "
                                                                      "'revolute' or 'prismatic'"),
      (f"{L3}.mass", "expected a positive number, got -1.0"), (f"{L3}.volume", NUM + "'x'")]),
]


@pytest.mark.parametrize("change, problems", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_each_bad_field_gives_exactly_its_message(change, problems):
    d = _paper()
    change(d)
    assert_problems(SystemFileError, lambda: parse_system(d, SRC), SRC, problems)


def test_a_message_without_a_field_names_only_the_file():
    with pytest.raises(SystemFileError) as info:
        parse_system(["not", "a", "mapping"], SRC)
    assert info.value.problems == [("", f"expected a mapping with keys {TOP_KEYS}, got list")]
    assert str(info.value) == f"{SRC}: expected a mapping with keys {TOP_KEYS}, got list"
    with pytest.raises(SystemFileError) as info:
        parse_system(None, SRC)
    assert str(info.value) == f"{SRC}: expected a mapping with keys {TOP_KEYS}, got NoneType"


def test_quoted_values_of_80_characters_and_more():
    """A quote of exactly 80 characters is kept whole; a longer one is cut to 77 and '...';
    other objects (a YAML timestamp) are cut by reprlib to 60 characters."""
    import datetime

    d = _paper()
    _link(d)["mass"] = ["x" * 36, "y" * 36]  # repr: exactly 80 characters
    _link(d)["volume"] = ["a" * 100, "b" * 100, "c" * 100]
    _joint(d)["effort_limit"] = datetime.datetime(2024, 1, 1, 12, 0, tzinfo=datetime.timezone(datetime.timedelta(hours=1)))
    with pytest.raises(SystemFileError) as info:
        parse_system(d, SRC)
    got = dict(info.value.problems)
    assert got[f"{L3}.mass"] == NUM + "['" + "x" * 36 + "', '" + "y" * 36 + "']"
    quoted = got[f"{L3}.volume"][len(NUM):]
    assert len(quoted) == 80 and quoted == ("['" + "a" * 27 + "..." + "a" * 28 + "', '" + "b" * 27 + "..." + "b" * 28
                                            + "', '" + "c" * 7)[:77] + "..."
    assert got[f"{J0}.effort_limit"] == NUM + "datetime.datetime(2024, 1, 1...ime.timedelta(seconds=3600)))"  # 60


def test_long_values_are_cut_in_messages():
    """A value from the file is quoted in at most 80 characters (reprlib, then cut)."""
    d = _paper()
    _link(d)["mass"] = "x" * 500
    _link(d)["volume"] = [[[[1, 2]]]]  # nested deeper than quoted
    with pytest.raises(SystemFileError) as info:
        parse_system(d, SRC)
    got = dict(info.value.problems)
    quoted = got[f"{L3}.mass"][len(NUM):]
    assert quoted == "'" + "x" * 27 + "..." + "x" * 28 + "'"  # reprlib's 60 characters of a long string
    assert got[f"{L3}.volume"] == NUM + "[[[[...]]]]"
    _link(d)["volume"] = list(range(100))
    _link(d)["mass"] = "-" * 100_000 + "1"  # beyond the expression parser's recursion
    with pytest.raises(SystemFileError) as info:
        parse_system(d, SRC)
    got = dict(info.value.problems)
    assert got[f"{L3}.volume"] == NUM + "[0, 1, 2, 3, 4, 5, ...]"
    assert got[f"{L3}.mass"] == NUM + "'" + "-" * 27 + "..." + "-" * 27 + "1'"
    _link(d)["mass"] = {f"k{i}": i for i in range(40)}
    with pytest.raises(SystemFileError) as info:
        parse_system(d, SRC)
    q = dict(info.value.problems)[f"{L3}.mass"][len(NUM):]
    assert q == "{'k0': 0, 'k1': 1, 'k10': 10, 'k11': 11, ...}"


# ------------------------------------------------------------------------ accepted values
def _accepts(change):
    d = _paper()
    change(d)
    return parse_system(d, SRC)


@pytest.mark.parametrize("text, value", [
    ("pi/2", math.pi / 2), ("-3*pi/4", -3 * math.pi / 4), ("2*pi - 0.1", 2 * math.pi - 0.1), ("1 + 2", 3.0),
    ("(1 + 2) * 1e-3", 3e-3), ("+0.5", 0.5), (" -pi ", -math.pi), ("3 - 5", -2.0), ("2*3", 6.0), ("1/4", 0.25),
    ("- -2", 2.0), ("7", 7.0), (12, 12.0), (True, None),
])
def test_number_expressions(text, value):
    d = _paper()
    _joint(d, 0, 1)["dh"]["theta"] = text
    if value is None:
        with pytest.raises(SystemFileError):
            parse_system(d, SRC)
        return
    got = parse_system(d, SRC).arms[0].joints[1].theta
    assert got == value and type(got) is float  # the same operations in the same order: exact


def test_edges_of_the_accepted_ranges():
    spec = _accepts(_both(_put(_link, "volume", 0), _put(_link, "mass", 1e12), _put(ENV, "gravity", 0),
                          _put(ENV, "fluid_density", 0.0), _put(_joint, "armature", 0),
                          _put(_link, "inertia", [1e-4, 1e-4, 2e-4]),  # a flat plate: on the triangle's edge
                          _put(VBODY, "added_inertia", [0.1, -1e-14, 0.1]),  # within rounding of PSD (1e-12 max|M|)
                          _put(VBODY, "angular_damping", [[1.0, 5.0, 0], [-5.0, 1.0, 0], [0, 0, 1.0]]),  # gyroscopic part
                          _put(VBODY, "inertia", [[10.0, 5e-12, 0], [0, 10.0, 0], [0, 0, 10.0]]),  # 1e-12 of 10: symmetric
                          _put(VBODY, "linear_damping", [10.0, -5e-12, 10.0]),  # within 1e-12 of max|M| = 10
                          _put(_thr, "min_force", 50.0), _put(_thr, "max_force", 50.0)))
    l3 = spec.arms[1].joints[2].link
    assert l3.volume == 0.0 and l3.mass == 1e12
    assert spec.environment.gravity == 0.0 and spec.environment.fluid_density == 0.0
    np.testing.assert_array_equal(l3.inertia, np.diag([1e-4, 1e-4, 2e-4]))
    np.testing.assert_array_equal(spec.vehicle.thruster_min, np.full(8, 50.0))
    assert spec.vehicle.body.angular_damping[0, 1] == 5.0
    spec = _accepts(_put(_link, "mass", 1e-300))  # tiny but positive
    assert spec.arms[1].joints[2].link.mass == 1e-300


def test_defaults():
    def strip(d):
        for key in ("center_of_buoyancy", "added_inertia", "linear_damping", "angular_damping"):
            d["vehicle"]["body"].pop(key, None)
        d["vehicle"]["body"]["center_of_gravity"] = [0.01, -0.02, 0.03]
        for key in ("environment", "name", "accept_warnings"):
            d.pop(key, None)
        del d["vehicle"]["fixed"], d["vehicle"]["thrusters"]
        arm = d["manipulators"][0]
        del arm["name"], arm["attachment"], arm["joints"][0]["dh"], arm["joints"][0]["effort_limit"]
        d["manipulators"][1]["name"] = "arm1x"
        del d["manipulators"][2]["name"]
    d = _paper()
    strip(d)
    spec = parse_system(d, "some/dir/defaults_test.yaml")
    assert spec.name == "defaults_test" and spec.source == "some/dir/defaults_test.yaml"
    assert [a.name for a in spec.arms] == ["arm1", "arm1x", "arm3", "arm4"]  # arm<k+1> from the position
    env = spec.environment
    assert (env.gravity, env.fluid_density) == (9.81, 1000.0)
    assert env.fluid_velocity.tolist() == [0.0, 0.0, 0.0] and env.fluid_acceleration.tolist() == [0.0, 0.0, 0.0]
    veh = spec.vehicle
    assert veh.fixed is False and veh.thruster_matrix.shape == (6, 0)
    assert veh.thruster_min.shape == (0,) and veh.thruster_max.shape == (0,)
    assert veh.body.center_of_buoyancy.tolist() == [0.01, -0.02, 0.03]
    for m in (veh.body.added_inertia, veh.body.linear_damping, veh.body.angular_damping):
        assert m.tolist() == np.zeros((3, 3)).tolist()
    a = spec.arms[0]
    assert a.attachment_position.tolist() == [0.0, 0.0, 0.0] and a.attachment_rpy.tolist() == [0.0, 0.0, 0.0]
    j = a.joints[0]
    assert (j.alpha, j.a, j.theta, j.d, j.effort_limit) == (0.0, 0.0, 0.0, 0.0, math.inf)
    assert (j.lower, j.upper, j.stop_stiffness, j.stop_damping, j.viscous, j.coulomb, j.smoothing_velocity,
            j.armature) == (-math.inf, math.inf, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    assert not j.has_limits and not j.has_friction and joint_hardware_to_dict(j) == {}
    assert spec.accept_warnings == ()
    for v in (env.fluid_velocity, env.fluid_acceleration, a.attachment_position, a.attachment_rpy, veh.body.added_inertia,
              veh.body.center_of_buoyancy):
        assert v.dtype == np.float64  # defaults are float arrays like the values read
    d = _paper()
    d["environment"] = None  # an empty mapping in YAML
    d["manipulators"] = None
    spec = parse_system(d, SRC)
    assert spec.environment.gravity == 9.81 and spec.arms == () and spec.name == "paper_uvmms"


def test_thruster_limits():
    veh = _accepts(lambda d: (_thr(d).pop("min_force"), _thr(d).update(max_force=50))).vehicle
    assert veh.thruster_min.tolist() == [-math.inf] * 8 and veh.thruster_max.tolist() == [50.0] * 8
    veh = _accepts(lambda d: (_thr(d).pop("max_force"), _thr(d).update(min_force=[-1.0 * i for i in range(8)]))).vehicle
    assert veh.thruster_max.tolist() == [math.inf] * 8 and veh.thruster_min.tolist() == [-1.0 * i for i in range(8)]
    assert veh.thruster_matrix.shape == (6, 8) and veh.thruster_matrix[3, 0] == 0.060


def test_joint_hardware_and_the_round_trip():
    """Limits, friction, armature, accept_warnings and a fixed vehicle read as given and
    written back: parse_system(spec_to_dict(spec)) is the same system, field by field."""
    def hw(d):
        _joint(d).update(limits={"lower": -1.5, "upper": 2.0, "stiffness": 50.0, "damping": 0.5},
                         friction={"viscous": 0.01, "coulomb": 0.02, "smoothing_velocity": 0.05}, armature=1e-4)
        _joint(d, 1, 1).update(limits={"upper": 0.5, "stiffness": 10.0}, friction={"viscous": 0.3})
        _joint(d, 2, 1).update(friction={"coulomb": 0.1, "smoothing_velocity": 0.2})
        body = d["vehicle"]["body"]
        for key in ("added_inertia", "linear_damping", "angular_damping"):
            del body[key]
        body["hydrodynamics"] = {"model": "fossen", "added_mass": [6.36, 7.12, 18.68, 0.189, 0.135, 0.222],
                                 "linear_damping": [13.7, 0, 33, 0, 0.8, 0]}
        _joint(d, 2, 0)["type"] = "prismatic"
        d["vehicle"]["fixed"] = True
        d["accept_warnings"] = ["vehicle.body.volume"]
        _thr(d).pop("min_force")
    spec = _accepts(hw)
    j = spec.arms[0].joints[0]
    assert (j.lower, j.upper, j.stop_stiffness, j.stop_damping) == (-1.5, 2.0, 50.0, 0.5)
    assert (j.viscous, j.coulomb, j.smoothing_velocity, j.armature) == (0.01, 0.02, 0.05, 1e-4)
    assert j.has_limits and j.has_friction
    assert joint_hardware_to_dict(j) == {"limits": {"stiffness": 50.0, "damping": 0.5, "lower": -1.5, "upper": 2.0},
                                         "friction": {"viscous": 0.01, "coulomb": 0.02, "smoothing_velocity": 0.05},
                                         "armature": 1e-4}
    c = spec.arms[2].joints[1]
    assert (c.viscous, c.coulomb, c.smoothing_velocity) == (0.0, 0.1, 0.2)
    assert spec.vehicle.body.hydrodynamics is not None
    k = spec.arms[1].joints[1]
    assert (k.lower, k.upper, k.stop_damping, k.coulomb, k.smoothing_velocity) == (-math.inf, 0.5, 0.0, 0.0, 0.0)
    assert joint_hardware_to_dict(k) == {"limits": {"stiffness": 10.0, "damping": 0.0, "upper": 0.5},
                                         "friction": {"viscous": 0.3, "coulomb": 0.0}}
    assert JointSpec(type="revolute", alpha=0, a=0, theta=0, d=0, link=j.link, effort_limit=1.0, lower=-1.0,
                     stop_stiffness=1.0).has_limits
    assert JointSpec(type="revolute", alpha=0, a=0, theta=0, d=0, link=j.link, effort_limit=1.0, coulomb=0.1).has_friction
    out = spec_to_dict(spec)
    assert out["format"] == "uvmms-system/1" and out["accept_warnings"] == ["vehicle.body.volume"]
    assert "min_force" not in out["vehicle"]["thrusters"] and out["vehicle"]["thrusters"]["max_force"] == [4e6] * 8
    assert "effort_limit" in out["manipulators"][0]["joints"][0]
    assert out["vehicle"]["body"]["hydrodynamics"]["model"] == "fossen"
    back = parse_system(out, SRC)
    _same(spec, back)
    no_limits = _accepts(lambda d: [jt.pop("effort_limit", None) for a in d["manipulators"] for jt in a["joints"]])
    out = spec_to_dict(no_limits)
    assert all("effort_limit" not in jt for a in out["manipulators"] for jt in a["joints"])
    assert "accept_warnings" not in out
    _same(no_limits, parse_system(out, SRC))
    bare = _accepts(lambda d: d["vehicle"].pop("thrusters"))
    assert "thrusters" not in spec_to_dict(bare)["vehicle"]


def _same(a, b):
    def flat(x, path="spec"):
        if hasattr(x, "__dataclass_fields__"):
            for k in x.__dataclass_fields__:
                if k != "source":
                    yield from flat(getattr(x, k), f"{path}.{k}")
        elif isinstance(x, tuple):
            for i, y in enumerate(x):
                yield from flat(y, f"{path}[{i}]")
        else:
            yield path, np.asarray(x).tolist() if isinstance(x, np.ndarray) else x
    assert list(flat(a)) == list(flat(b))


def test_reserved_unit_names_are_those_of_a_run():
    assert RESERVED_UNIT_NAMES == ("vehicle", "references", "vehicle_controller")


def test_load_system_file(tmp_path):
    """From a file: the source is the path as given, the name the file's stem; plausibility
    errors are refused with the file named; YAML errors carry their line."""
    from uvmms_physics.system_file import load_system_file

    paper = ROOT / "systems" / "paper_uvmms.yaml"
    spec = load_system_file(paper)
    assert spec.source == str(paper) and spec.name == "paper_uvmms" and len(spec.arms) == 4
    d = _paper()
    d["manipulators"][0]["end_effector"] = [250.0, 0.0, 0.0]
    d.pop("name")
    p = tmp_path / "mm.yaml"
    p.write_text(yaml.safe_dump(d))
    with pytest.raises(SystemFileError) as info:
        load_system_file(p)
    assert info.value.source == str(p)
    assert info.value.problems == [("manipulators[0].end_effector", "250 m is 1108 times the vehicle's size L = 0.226 m "
                                                                    "(limit 10 L): millimetres? 250 mm is 0.25 m")]
    p.write_text("format: uvmms-system/1\nvehicle: [1, 2\n")
    with pytest.raises(SystemFileError) as info:
        load_system_file(str(p))
    assert info.value.source == str(p) and [f for f, _ in info.value.problems] == ["line 3"]


def test_bodies_with_fossen_coefficients():
    """A shape gives the volume (when none is stated, or a stated one agreeing to 0.1 %),
    the CoB and the reference point (its centre) and Fossen's coefficients (a sphere:
    M_A = rho V / 2 in translation, no linear damping); the paper's three terms are zero.
    A hydrodynamics block with model: paper keeps the paper's terms."""
    r, c = 0.05, [0.06, 0.0, 0.001]
    V = 4.0 / 3.0 * math.pi * r ** 3
    for extra in ({}, {"volume": V * (1 + 5e-4)}):
        b = _accepts(_shaped({"type": "sphere", "radius": r, "center": c}, **extra)).arms[1].joints[2].link
        assert b.volume == pytest.approx(V * (1 + 5e-4) if extra else V, rel=1e-15)
        assert b.center_of_buoyancy.tolist() == c and b.hydrodynamics.reference_point.tolist() == c
        h = b.hydrodynamics
        assert h.reference_rpy.tolist() == [0.0, 0.0, 0.0] and h.linear_damping.tolist() == np.zeros((6, 6)).tolist()
        np.testing.assert_allclose(np.diag(h.added_mass), [0.5 * 1000.0 * V] * 3 + [0.0] * 3, rtol=1e-15, atol=0)
        assert h.quadratic_damping.shape == (6,) and h.quadratic_damping[0] > 0
        for m in (b.added_inertia, b.linear_damping, b.angular_damping):
            assert m.tolist() == np.zeros((3, 3)).tolist()
    b = _accepts(_shaped({"type": "sphere", "radius": r}, center_of_buoyancy=[0.0, 0.0, 0.01])).arms[1].joints[2].link
    assert b.center_of_buoyancy.tolist() == [0.0, 0.0, 0.01]  # a stated CoB wins over the shape's centre
    paper = _accepts(_put(_link, "hydrodynamics", {"model": "paper"})).arms[1].joints[2].link
    assert paper.hydrodynamics is None and paper.linear_damping.tolist() != np.zeros((3, 3)).tolist()
    fossen = _accepts(lambda d: (_link(d).update(hydrodynamics={"model": "fossen", "added_mass": [0.1, 0.2, 0.3, 0, 0, 0]}),
                                 [_link(d).pop(k) for k in ("added_inertia", "linear_damping", "angular_damping")]))
    h = fossen.arms[1].joints[2].link.hydrodynamics
    assert np.diag(h.added_mass).tolist() == [0.1, 0.2, 0.3, 0.0, 0.0, 0.0]


def test_default_source_and_a_shaped_vehicle():
    with pytest.raises(SystemFileError) as info:
        parse_system({"format": "uvmms-system/1"})
    assert str(info.value) == "<system>: vehicle: missing required key"

    def box_vehicle(d):
        b = d["vehicle"]["body"]
        for key in ("volume", "added_inertia", "linear_damping", "angular_damping"):
            del b[key]
        b["shape"] = {"type": "box", "size": [0.45, 0.3, 0.087]}  # 0.011745 m^3, the paper's 0.011702 within 0.4 %
    veh = _accepts(box_vehicle).vehicle.body
    assert veh.volume == pytest.approx(0.45 * 0.3 * 0.087, rel=1e-15) and veh.hydrodynamics is not None
    assert veh.hydrodynamics.added_mass[0, 0] > 0  # rho (1000, the environment's) times a positive coefficient
