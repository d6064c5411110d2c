"""Random URDF arms for the tests: arbitrary joint origins (xyz, rpy) and axes, revolute,
continuous and prismatic joints, fixed joints inside the chain (massive and massless links),
an off-chain fixed link, non-diagonal inertias, cylinder / box / sphere collisions."""
from __future__ import annotations

import numpy as np

from uvmms_physics import spatial


def _inertia(rng, scale):
    """A physical inertia (triangle inequality) in random axes, kg m^2."""
    a, b = rng.uniform(0.3, 1.0, 2)
    p = np.array([a, b, rng.uniform(abs(a - b) + 0.05, a + b - 0.01)]) * scale
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return Q @ np.diag(p) @ Q.T


def _origin(rng, length=0.15):
    xyz = rng.uniform(-length, length, 3)
    rpy = rng.uniform(-np.pi, np.pi, 3) * np.array([1, 0.45, 1])
    return f'<origin xyz="{" ".join(repr(float(v)) for v in xyz)}" rpy="{" ".join(repr(float(v)) for v in rpy)}"/>'


def _link(rng, name, massive=True, collision=True):
    if not massive:
        return f'<link name="{name}"/>'
    m = float(rng.uniform(0.1, 1.2))
    I = _inertia(rng, m * 0.01)
    inert = (f'<inertial>{_origin(rng, 0.05)}<mass value="{m!r}"/>'
             f'<inertia ixx="{float(I[0, 0])!r}" ixy="{float(I[0, 1])!r}" ixz="{float(I[0, 2])!r}" '
             f'iyy="{float(I[1, 1])!r}" iyz="{float(I[1, 2])!r}" izz="{float(I[2, 2])!r}"/></inertial>')
    col = ""
    if collision:
        kind = rng.integers(3)
        g = ('<cylinder radius="0.02" length="0.12"/>', '<box size="0.04 0.05 0.1"/>', '<sphere radius="0.03"/>')[kind]
        col = f"<collision>{_origin(rng, 0.05)}<geometry>{g}</geometry></collision>"
    return f'<link name="{name}">{inert}{col}</link>'


def random_urdf(rng, n_moving: int, *, prismatic=True, fixed_inside=True, dh_form=False) -> str:
    """URDF text with links base .. tip: n_moving moving joints, fixed joints between some."""
    parts = ['<?xml version="1.0"?>', '<robot name="gen">', '<link name="base"/>']
    parts.append('<link name="mount"/>')
    parts.append(f'<joint name="base_to_mount" type="fixed"><parent link="base"/><child link="mount"/>{_origin(rng)}</joint>')
    parent = "mount"
    for i in range(n_moving):
        kind = "revolute"
        if prismatic and i == 1:
            kind = "prismatic"
        elif i == n_moving - 1 and n_moving > 2:
            kind = "continuous"
        child = f"link{i + 1}"
        parts.append(_link(rng, child))
        if dh_form:
            a, al, th, d = (float(v) for v in (rng.uniform(-0.2, 0.2), rng.uniform(-3, 3), rng.uniform(-3, 3),
                                           rng.uniform(-0.2, 0.2)))
            T = spatial.dh_modified(al, a, th, d)
            rpy = spatial.rpy_from_rot(T[:3, :3])
            origin = f'<origin xyz="{" ".join(repr(float(v)) for v in T[:3, 3])}" rpy="{" ".join(repr(float(v)) for v in rpy)}"/>'
            axis = np.array([0.0, 0.0, 1.0])
        else:
            origin = _origin(rng)
            axis = rng.normal(size=3)
            axis /= np.linalg.norm(axis)
        lim = '<limit effort="5.0" lower="-2.0" upper="2.0" velocity="1.0"/>' if kind != "continuous" else ""
        dyn = '<dynamics damping="0.05" friction="0.1"/>' if i == 0 else ""
        parts.append(f'<joint name="j{i + 1}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
                     f'{origin}<axis xyz="{" ".join(repr(float(v)) for v in axis)}"/>{lim}{dyn}</joint>')
        parent = child
        if fixed_inside and i == 0 and not dh_form:
            # a massive link fixed to link 1 inside the chain, and an off-chain sensor on it
            parts.append(_link(rng, "bracket"))
            parts.append(f'<joint name="bracket_fix" type="fixed"><parent link="{parent}"/><child link="bracket"/>'
                         f"{_origin(rng)}</joint>")
            parts.append(_link(rng, "sensor", collision=False))
            parts.append(f'<joint name="sensor_fix" type="fixed"><parent link="bracket"/><child link="sensor"/>'
                         f"{_origin(rng, 0.05)}</joint>")
            parent = "bracket"
    parts.append('<link name="tip"/>')
    parts.append(f'<joint name="tip_fix" type="fixed"><parent link="{parent}"/><child link="tip"/>{_origin(rng)}</joint>')
    parts.append("</robot>")
    return "\n".join(parts) + "\n"
