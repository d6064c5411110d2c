"""The units' memo of the first RK4 slope (``unit_kernels``): a step that takes the slope
from the memo ends on the same bits as one that computes it, and the memo is never taken
for another state or other inputs."""
from __future__ import annotations

import numpy as np

from uvmms_physics.units import ArmUnit, VehicleUnit


def _three_steps(u, x0, change_rate, change_input):
    """The state after a step from x0 (fills the memo), after a second one from x0 with
    different rates (takes the memo), and after one with the memo cleared."""
    u.x[:] = x0
    u.step(0.002)
    first = u.x.copy()
    u.x[:] = x0
    change_rate()
    u.step(0.002)
    hit = u.x.copy()
    u._memo[:] = 0.0
    u.x[:] = x0
    u.step(0.002)
    fresh = u.x.copy()
    change_input()  # another input value: the memo must not be taken
    u.x[:] = x0
    u.step(0.002)
    other = u.x.copy()
    u._memo[:] = 0.0
    u.x[:] = x0
    u.step(0.002)
    return first, hit, fresh, other, u.x.copy()


def test_arm_memo_gives_the_bits_of_a_computed_slope(paper_model):
    rng = np.random.default_rng(1)
    u = ArmUnit(paper_model.spec, 0, n_substeps=2)
    u.vA[:], u.aA[:], u.tau[:] = rng.normal(size=6) * 0.1, rng.normal(size=6) * 0.1, rng.normal(size=3)
    u.vA_rate[:], u.aA_rate[:] = rng.normal(size=6), rng.normal(size=6)

    def other():
        u.aA[2] = -0.0 if u.aA[2] == 0.0 else u.aA[2] * (1 + 1e-15)

    first, hit, fresh, changed, changed_fresh = _three_steps(u, rng.normal(size=6) * 0.3,
                                                             lambda: u.aA_rate.__imul__(0.5), other)
    assert not np.array_equal(first, hit)  # the rates matter after stage 0
    assert np.array_equal(hit, fresh) and np.array_equal(changed, changed_fresh)


def test_vehicle_memo_gives_the_bits_of_a_computed_slope(paper_model):
    rng = np.random.default_rng(2)
    v = VehicleUnit(paper_model.spec, n_substeps=2)
    for k in range(v.K):
        v.Ma[k], v.Ma_rate[k], v.b[k] = np.eye(6) * 0.5, np.eye(6) * 0.1, rng.normal(size=6)
    x0 = v.x.copy()
    x0[7:13] = rng.normal(size=6) * 0.1
    first, hit, fresh, changed, changed_fresh = _three_steps(v, x0, lambda: v.b_rate.__iadd__(1.0),
                                                             lambda: v.b.__setitem__((0, 0), v.b[0, 0] + 1e-12))
    assert not np.array_equal(first, hit)
    assert np.array_equal(hit, fresh) and np.array_equal(changed, changed_fresh)
