"""The unit kernels refuse what they cannot read safely (issue 21, item 6).

An arm or vehicle unit hands its ~20 arrays to its compiled kernels as one address table
(``layout.address_table``: data addresses and shapes). Nothing may make a kernel read or
write through a row that does not fit: a wrongly sized array bound to a unit, an array of
another type or layout (which could only be read as a copy, silently apart from the
caller's), a table of another unit, an output array too short. Each raises ValueError
naming what is wrong, before anything is read or written; an array rebound correctly is
the one the kernels then read. The hot kernels themselves do not check on every call (it
would cost 2-5 % of an evaluation): every table a unit builds passes the compiled check
(``unit_kernels.check_arm_table`` / ``check_vehicle_table``) first."""
import numpy as np
import pytest

import uvmms_physics as up
from tests.conftest import PAPER_SYSTEM
from uvmms_physics import unit_kernels
from uvmms_physics.layout import address_table
from uvmms_physics.units import ArmUnit, LinkUnit, VehicleUnit

SYM_I, SYM_J = np.triu_indices(6)
IU, JU = SYM_I.astype(np.int64), SYM_J.astype(np.int64)


@pytest.fixture(scope="module")
def spec():
    return up.load_system_file(PAPER_SYSTEM)


def _arm(spec):
    u = ArmUnit(spec, 0, np.array([0.1, -0.2, 0.3, 0.0, 0.1, 0.0]), n_substeps=2)
    u.tau[:] = [0.2, -0.1, 0.05]
    return u


@pytest.mark.parametrize("field,bad", [("tau", np.zeros(4)), ("vA", np.zeros(5)), ("x", np.zeros((2, 3))),
                                       ("tau", [0.1, 0.2])])
def test_a_wrongly_sized_array_bound_to_an_arm_unit_raises(spec, field, bad):
    u = _arm(spec)
    with pytest.raises(ValueError, match=rf"ArmUnit\.{field}: expected shape"):
        setattr(u, field, bad)


@pytest.mark.parametrize("bad", [np.zeros(3, dtype=np.int64), np.zeros(3, dtype=np.float32), np.zeros(6)[::2]],
                         ids=["int64", "float32", "strided"])
def test_an_array_the_kernels_could_only_copy_raises(spec, bad):
    u = _arm(spec)
    with pytest.raises(ValueError, match=r"ArmUnit\.tau: a view the kernels read in place must be C-contiguous float64"):
        u.tau = bad


def test_a_wrongly_sized_array_bound_to_the_vehicle_unit_raises(spec):
    u = VehicleUnit(spec)
    with pytest.raises(ValueError, match=r"VehicleUnit\.Ma: expected shape \(4, 6, 6\)"):
        u.Ma = np.zeros((3, 6, 6))
    with pytest.raises(ValueError, match=r"VehicleUnit\.w_thr: a view"):
        u.w_thr = np.zeros(6, dtype=np.float32)


def test_an_array_rebound_correctly_is_the_one_the_kernels_read(spec):
    """A rebound array re-points the table: the step reads the new array's values, and
    writing the old one changes nothing any more."""
    a, b = _arm(spec), _arm(spec)
    old = a.tau
    new = np.array([0.5, 0.4, -0.3])
    a.tau = new
    b.tau[:] = new
    old[:] = 10.0  # no longer the unit's
    a.step(0.01)
    b.step(0.01)
    assert np.array_equal(a.x, b.x) and not np.array_equal(a.x, _arm(spec).x)


def test_an_array_swapped_behind_the_units_back_raises(spec):
    """Even an array put into the unit's __dict__ directly (no shape check on the way) is
    refused when the table is next built, by its shape: against the first table's shapes,
    or, before any table was built, by the kernel's own check."""
    u = _arm(spec)
    u.step(0.01)
    u.__dict__["tau"] = np.zeros(5)
    u.__dict__["_io"] = None
    with pytest.raises(ValueError, match=r"ArmUnit\.tau: expected shape \(3,\), got \(5,\)"):
        u.step(0.01)
    u = _arm(spec)
    u.__dict__["tau"] = np.zeros(5)
    u.__dict__["_io"] = None
    with pytest.raises(ValueError, match="arm unit kernel: an array of the address table has the wrong shape"):
        u.step(0.01)


def _table_with(u, field, arr):
    arrays = [getattr(u, f) for f in type(u)._TABLE]
    arrays[type(u)._TABLE.index(field)] = arr
    return address_table(arrays), arrays


@pytest.mark.parametrize("field,shape", [("tau", (4,)), ("x", (5,)), ("Ma_c", (1, 6, 6)), ("_memo", (3,)),
                                         ("QA", (3,))])
def test_an_arm_table_with_a_wrongly_sized_row_raises(spec, field, shape):
    u = _arm(spec)
    x0 = u.x.copy()
    t, keep = _table_with(u, field, np.zeros(shape))
    with pytest.raises(ValueError, match="arm unit kernel: an array of the address table has the wrong shape"):
        unit_kernels.check_arm_table_py(u.model.kernel, t, u.port_body)
    # the kernels (hot: unchecked per call) only get tables the unit built and checked: an
    # array swapped in behind the unit's back is refused before a step or an evaluation
    x = u.x
    u.__dict__[field] = np.zeros(shape)
    u.__dict__["_io"] = None
    with pytest.raises(ValueError, match="arm unit kernel: an array of the address table has the wrong shape"):
        u.step(0.01)
    with pytest.raises(ValueError, match="arm unit kernel: an array of the address table has the wrong shape"):
        u.evaluate_outputs(np.zeros(42), IU, JU)
    assert np.array_equal(x, x0)  # nothing stepped


def test_an_arm_table_of_another_unit_raises(spec):
    """The table of a one-link unit with a port, given with the three-link arm's model (and
    the other way round): refused by the check every table a unit builds passes."""
    arm, link = _arm(spec), LinkUnit(spec, 0, 0)
    with pytest.raises(ValueError, match="arm unit kernel"):
        unit_kernels.check_arm_table_py(arm.model.kernel, link._table(), arm.port_body)
    with pytest.raises(ValueError, match="arm unit kernel"):
        unit_kernels.check_arm_table_py(link.model.kernel, arm._table(), link.port_body)
    with pytest.raises(ValueError, match="arm unit kernel"):  # a port on a body the arm does not have
        unit_kernels.check_arm_table_py(link.model.kernel, link._table(), np.array([5]))
    unit_kernels.check_arm_table_py(link.model.kernel, link._table(), link.port_body)  # its own: fine


@pytest.mark.parametrize("field,shape", [("Ma", (3, 6, 6)), ("x", (12,)), ("w_thr", (3,)), ("_memo", (10,)),
                                         ("_pA", (4, 4))])
def test_a_vehicle_table_with_a_wrongly_sized_row_raises(spec, field, shape):
    u = VehicleUnit(spec)
    x0 = u.x.copy()
    t, keep = _table_with(u, field, np.zeros(shape))
    with pytest.raises(ValueError, match="vehicle unit kernel: an array of the address table has the wrong shape"):
        unit_kernels.check_vehicle_table(t)
    x = u.x
    u.__dict__[field] = np.zeros(shape)
    u.__dict__["_io"] = None
    with pytest.raises(ValueError, match="vehicle unit kernel: an array of the address table has the wrong shape"):
        u.step(0.01)
    with pytest.raises(ValueError, match="vehicle unit kernel: an array of the address table has the wrong shape"):
        u.evaluate_outputs(np.zeros(200), POS)
    assert np.array_equal(x, x0)


POS = np.array([0, 3, 7, 13, 16, 22] + [28 + 19 * k + o for k in range(4) for o in (0, 6, 12, 16)], dtype=np.int64)


def test_output_arrays_that_do_not_fit_raise(spec):
    arm = _arm(spec)
    with pytest.raises(ValueError, match="ArmUnit outputs: expected a float64 array of 42"):
        arm.evaluate_outputs(np.zeros(41), IU, JU)
    with pytest.raises(ValueError, match="ArmUnit outputs: iu must be 21"):
        arm.evaluate_outputs(np.zeros(42), IU[:20], JU[:20])
    with pytest.raises(ValueError, match="ArmUnit outputs: ju must be 21"):
        arm.forward_outputs(np.zeros(42), IU, JU + 1)
    v = VehicleUnit(spec)
    out = np.zeros(28 + 19 * 4)
    assert v.evaluate_outputs(out, POS)  # the right size: fine
    with pytest.raises(ValueError, match="VehicleUnit outputs: an output offset does not fit"):
        v.evaluate_outputs(out[:-1], POS)
    with pytest.raises(ValueError, match="VehicleUnit outputs: expected 22 int64 output offsets"):
        v.state_outputs(out, POS[:-1])
