"""The compiled attitude of the manipulator unit's monitors (``unit_kernels.rot_to_quat_into``)
against ``spatial.rot_to_quat``, which it replaces in ``ManipulatorSlave.compute_monitors``:
the same bits, in every branch of Shepperd's method (the output Q_ee_* must not move)."""
from __future__ import annotations

import numpy as np

from uvmms_physics import spatial
from uvmms_physics.unit_kernels import rot_to_quat_into


def _rotations(n: int, rng) -> list[np.ndarray]:
    """Random rotations, plus rotations by pi about each axis and near them, where the
    trace is at most 0 and each of the three other branches is taken."""
    Rs = []
    for _ in range(n):
        Q = rng.standard_normal(4)
        Rs.append(spatial.quat_to_rot(Q / np.linalg.norm(Q)))
    for axis in np.eye(3):
        for eps in (0.0, 1e-9, 1e-3, 0.3):
            Q = np.concatenate([[eps], axis + 0.1 * eps * rng.standard_normal(3)])
            Rs.append(spatial.quat_to_rot(Q / np.linalg.norm(Q)))
    Rs.append(np.eye(3))
    return Rs


def test_rot_to_quat_into_gives_the_bits_of_spatial_rot_to_quat():
    rng = np.random.default_rng(28)
    Q = np.empty(4)
    branches = set()
    for R in _rotations(4000, rng):
        ref = spatial.rot_to_quat(R)
        rot_to_quat_into(R, Q)
        assert ref.tobytes() == Q.tobytes(), (R, ref, Q)
        t = np.trace(R)
        branches.add(0 if t > 0 else 1 + int(np.argmax([R[0, 0] > max(R[1, 1], R[2, 2]),
                                                        R[1, 1] > R[2, 2], True])))
    assert branches == {0, 1, 2, 3}  # every branch of Shepperd's method was compared


def test_rot_to_quat_into_writes_a_view_in_place():
    """The adapter passes a view of its buffer (Q_ee_*): written there, nothing else."""
    buf = np.full(10, 7.0)
    R = spatial.rot_from_rpy(0.3, -1.2, 2.9)
    rot_to_quat_into(R, buf[3:7])
    assert buf[3:7].tobytes() == spatial.rot_to_quat(R).tobytes()
    assert np.all(buf[:3] == 7.0) and np.all(buf[7:] == 7.0)
