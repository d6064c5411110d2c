"""Thrusters by position and direction (``vehicle.thrusters`` as a list): T's columns
[d; r x d] (eq. 38), against today's column form of the paper's and the BlueROV2's files."""
import copy

import numpy as np
import pytest
import yaml

import uvmms_physics as up
from uvmms_physics.thruster_layout import thruster_column, thruster_positions


def _raw(path):
    with open(path) as fh:
        return yaml.safe_load(fh)


@pytest.mark.parametrize("system", ["systems/paper_uvmms.yaml", "systems/bluerov2_heavy.yaml"])
def test_positions_and_directions_give_the_same_T(system):
    """Each column written as the thrust line's point nearest O_0 and its direction (17
    digits) gives today's T to 1e-12, with the same limits."""
    spec = up.load_system_file(system)
    T = spec.vehicle.thruster_matrix
    data = copy.deepcopy(_raw(system))
    lst = []
    for i, (r, d) in enumerate(thruster_positions(T)):
        lst.append({"name": f"t{i + 1}", "position": [float(x) for x in r], "direction": [float(x) for x in d],
                    "min_force": float(spec.vehicle.thruster_min[i]), "max_force": float(spec.vehicle.thruster_max[i])})
    data["vehicle"]["thrusters"] = lst
    spec2 = up.parse_system(data, system)
    assert np.max(np.abs(spec2.vehicle.thruster_matrix - T)) < 1e-12
    assert np.array_equal(spec2.vehicle.thruster_min, spec.vehicle.thruster_min)
    assert np.array_equal(spec2.vehicle.thruster_max, spec.vehicle.thruster_max)


def test_column_by_hand():
    """A vertical thruster (thrust up, -z) at x = 0.12, y = -0.218 m: Mx = y dz - z dy = 0.218,
    My = z dx - x dz = 0.12 (the BlueROV2's thruster 5)."""
    assert np.allclose(thruster_column([0.12, -0.218, 0.0], [0, 0, -1]), [0, 0, -1, 0.218, 0.12, 0], rtol=0, atol=1e-16)


def _with(thrusters):
    body = {"mass": 10.0, "inertia": [0.2, 0.3, 0.3], "center_of_gravity": [0, 0, 0.02], "volume": 0.0102}
    return {"format": "uvmms-system/1", "vehicle": {"body": body, "thrusters": thrusters}}


GOOD = {"position": [0.1, 0.0, 0.0], "direction": [1.0, 0.0, 0.0]}


@pytest.mark.parametrize("thr,field,msg", [
    ([{"position": [0.1, 0], "direction": [1, 0, 0]}], "vehicle.thrusters[0].position", "list of 3"),
    ([{"position": [0.1, 0, 0], "direction": [2, 0, 0]}], "vehicle.thrusters[0].direction", "unit vector"),
    ([{"position": [0.1, 0, 0]}], "vehicle.thrusters[0].direction", "missing required key"),
    ([GOOD, {**GOOD, "min_force": 5, "max_force": 1}], "vehicle.thrusters[1].min_force", "exceeds max_force"),
    ([{**GOOD, "name": "a"}, {**GOOD, "name": "a"}], "vehicle.thrusters[1].name", "duplicate"),
    ([{**GOOD, "curve": "t200"}], "vehicle.thrusters[0].curve", "unknown key"),
    ([], "vehicle.thrusters", "at least one thruster"),
    ([{"position": [0.1, 0, 0], "direction": [".nan", 0, 0]}], "vehicle.thrusters[0].direction[0]", "number"),
])
def test_bad_thruster_entries_are_named(thr, field, msg):
    with pytest.raises(up.SystemFileError) as e:
        up.parse_system(_with(thr), "my.yaml")
    assert f"my.yaml: {field}: " in str(e.value) and msg in str(e.value)
