"""The packed model and workspace (``uvmms_physics.layout``): what the units' kernels
rebuild inside compiled code is the model and workspace Python holds, field for field,
over the same memory."""
from __future__ import annotations

import numpy as np
import pytest

from uvmms_physics import create_data, parse_system
from uvmms_physics.layout import KData, KModel, pack_data, pack_model, unpack_data, unpack_model
from uvmms_physics.model import build_model
from uvmms_physics.system_file import spec_to_dict


def _fields_equal(a, b) -> list[str]:
    """Names of the fields of two named tuples that differ in value, shape or dtype."""
    bad = []
    for name, x, y in zip(type(a)._fields, a, b):
        xa, ya = np.asarray(x), np.asarray(y)
        if xa.shape != ya.shape or xa.dtype.kind != ya.dtype.kind or not np.array_equal(xa, ya):
            bad.append(name)
    return bad


def _vehicle_only(paper_model):
    d = spec_to_dict(paper_model.spec)
    d.pop("manipulators", None)
    d["vehicle"]["fixed"] = True
    return build_model(parse_system(d, "vehicle only"))


@pytest.mark.parametrize("which", ["paper", "vehicle only"])
def test_unpacked_model_is_the_model(paper_model, which):
    """unpack_model (compiled) gives back every field of Model.km: the ranks and order that
    it hard-codes match pack_model's table, flags and the gravity included (a model with
    arms, and one with none, whose arm arrays are empty and whose flag fixed_base is set)."""
    m = paper_model if which == "paper" else _vehicle_only(paper_model)
    assert _fields_equal(unpack_model(m.packed), m.km) == []
    assert unpack_model(m.packed).fixed_base == (which == "vehicle only")


def test_model_arrays_are_views_of_the_packed_buffers(paper_model):
    """The model's arrays and the packed buffers are one memory (no copy to fall out of step)."""
    m = paper_model
    fb, ib, _ = m.packed
    assert np.shares_memory(m.I, fb) and np.shares_memory(m.km.I, fb) and np.shares_memory(m.jtype, ib)
    assert np.shares_memory(m.km.joint_hw, fb) and np.shares_memory(m.km.arm_lo, ib)


def test_workspace_written_by_a_kernel_is_seen_by_python(paper_model):
    """Data's arrays are views of Data.kernel's buffer: a write through the compiled KData (here a
    kernel's arm pass) shows in data.qdd, and unpack_data gives back every field."""
    from uvmms_physics.units import ArmUnit

    u = ArmUnit(paper_model.spec, 0)
    u.x[:] = [0.1, 0.5, -0.3, 0.0, 0.0, 0.0]
    u.data.qdd[:] = np.nan
    u.evaluate()
    assert np.all(np.isfinite(u.data.qdd)) and np.array_equal(u.qdd, u._xdot[3:])
    assert _fields_equal(unpack_data(u.data.kernel), KData(*(getattr(u.data, f) for f in KData._fields))) == []


def test_pack_refuses_a_tuple_of_other_kinds(paper_model):
    """A field of another kind than the unpacking expects (here an int array where floats
    go) is refused at packing, not misread by the kernels."""
    bad = paper_model.km._replace(I=np.zeros((paper_model.nb, 6, 6), dtype=np.int64))
    with pytest.raises(TypeError, match="KModel fields"):
        pack_model(bad)
    d = create_data(paper_model)
    with pytest.raises(ValueError, match="at most 3"):
        pack_data(KData(*(getattr(d, f) for f in KData._fields))._replace(Xup=np.zeros((1, 1, 1, 1))))
    assert len(KModel._fields) == len(paper_model.packed[2])


def test_arm_unit_reads_the_arrays_bound_to_it(paper_model):
    """An input rebound to a view of another buffer (as the FMU adapter binds its own) is
    what the kernels read through the unit's address table: an evaluation after writing
    the buffer equals one of a unit given the same value directly; a view the kernels
    could not read in place, or another shape, is refused with the input's name."""
    from uvmms_physics.units import ArmUnit

    iu, ju = np.zeros(21, dtype=np.int64), np.arange(21) % 6
    bound, plain = ArmUnit(paper_model.spec, 0), ArmUnit(paper_model.spec, 0)
    buf = np.zeros(20)
    bound.tau = buf[4:7]
    bound.evaluate_outputs(np.zeros(42), iu, ju)  # the table is built with the view
    buf[4:7] = plain.tau[:] = [0.3, -0.2, 0.1]
    out_b, out_p = np.zeros(42), np.zeros(42)
    bound.evaluate_outputs(out_b, iu, ju)
    plain.evaluate_outputs(out_p, iu, ju)
    assert np.array_equal(out_b, out_p) and np.any(out_b[6:9] != 0.0)  # qdd moved by the torque
    with pytest.raises(ValueError, match="tau: a view the kernels read in place must be C-contiguous"):
        bound.tau = buf[0:6:2]
    with pytest.raises(ValueError, match=r"vA: expected shape \(6,\)"):
        bound.vA = np.zeros(5)
