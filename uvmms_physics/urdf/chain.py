"""The serial chain of a URDF from a base link to a tip link.

Walks the tree from the tip up to the base, keeps the moving joints (revolute, continuous,
prismatic) and merges every link that is rigidly attached to a moving link (through fixed
joints, and off-chain joints locked at zero) into that link's body, exactly: total mass,
combined centre of gravity, inertia by the parallel-axis theorem (Steiner).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .read import UrdfError

MOVING = {"revolute": "revolute", "continuous": "revolute", "prismatic": "prismatic"}
UNSUPPORTED = ("floating", "planar")


def origin_of(T) -> np.ndarray:
    return np.eye(4) if T is None else np.asarray(T, dtype=float)


@dataclass
class Body:
    """A rigid body in some frame F: mass (kg), CoG (3,) in F, inertia about the CoG in F axes,
    collision geometries as (yourdfpy Geometry, 4x4 pose in F, element name)."""

    mass: float = 0.0
    com: np.ndarray = field(default_factory=lambda: np.zeros(3))
    inertia: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))
    collisions: list = field(default_factory=list)
    links: list = field(default_factory=list)  # names of the URDF links merged into this body
    extras: dict = field(default_factory=dict)  # uvmms extension data of the link (export round trip)

    def add(self, other: "Body", T) -> None:
        """Merge ``other`` (given in frame G) into this body, with G's pose T (4x4) in F."""
        T = origin_of(T)
        R, p = T[:3, :3], T[:3, 3]
        for geom, Tg, name in other.collisions:
            self.collisions.append((geom, T @ Tg, name))
        self.links.extend(other.links)
        if other.mass == 0.0:
            return
        c2 = R @ other.com + p
        I2 = R @ other.inertia @ R.T
        m = self.mass + other.mass
        c = (self.mass * self.com + other.mass * c2) / m

        def steiner(mass, I, d):  # inertia about c of a body with CoG at c + d
            return I + mass * (float(d @ d) * np.eye(3) - np.outer(d, d))

        I = steiner(self.mass, self.inertia, self.com - c) + steiner(other.mass, I2, c2 - c)
        self.mass, self.com, self.inertia = m, c, 0.5 * (I + I.T)


@dataclass
class ChainJoint:
    """One moving joint: ``T_fixed`` the fixed offsets from the previous moving joint's frame
    (or the base link) to this joint's parent link frame, ``T_origin`` its own <origin>,
    ``axis`` (3,) unit, in the joint frame; ``body`` the moving link (with everything rigidly
    attached to it) in the joint frame."""

    name: str
    type: str  # "revolute" or "prismatic"
    urdf_type: str
    T_fixed: np.ndarray
    T_origin: np.ndarray
    axis: np.ndarray
    body: Body
    limit: object = None  # yourdfpy Limit or None
    dynamics: object = None  # yourdfpy Dynamics or None
    extras: dict = field(default_factory=dict)


@dataclass
class Chain:
    joints: list  # [ChainJoint] base to tip
    T_tip: np.ndarray  # the tip link's frame in the last moving joint's frame
    base_body: Body  # what is rigidly attached to the base link (it belongs to the vehicle)
    notes: list  # one-line messages (locked off-chain joints, ...)


def link_body(link, source: str) -> Body:
    """The body of one URDF link in its own frame (no merging)."""
    b = Body(links=[link.name])
    for i, c in enumerate(link.collisions or []):
        b.collisions.append((c.geometry, origin_of(c.origin), f"link '{link.name}' collision {i + 1}"))
    inert = link.inertial
    if inert is None:
        return b
    m = float(inert.mass) if inert.mass is not None else float("nan")
    el = f"link '{link.name}' <inertial>"
    if not np.isfinite(m) or m < 0:
        raise UrdfError(source, f"{el} <mass>", f"expected a non-negative mass (kg), got {inert.mass!r}")
    I = np.asarray(inert.inertia, dtype=float) if inert.inertia is not None else np.zeros((3, 3))
    if not np.all(np.isfinite(I)):
        raise UrdfError(source, f"{el} <inertia>", "expected finite numbers")
    eig = np.linalg.eigvalsh(0.5 * (I + I.T))
    if m > 0 and (eig.min() <= 0 or eig[0] + eig[1] < eig[2] * (1 - 1e-9)):
        why = "not positive definite" if eig.min() <= 0 else "its principal moments violate the triangle inequality"
        raise UrdfError(source, f"{el} <inertia>", f"a negative or indefinite inertia ({why}; principal moments "
                                                   f"{', '.join(f'{e:.6g}' for e in eig)} kg m^2)")
    T = origin_of(inert.origin)
    if m > 0:
        R = T[:3, :3]
        b.mass, b.com, b.inertia = m, T[:3, 3].copy(), R @ I @ R.T
    return b


def serial_chain(robot, base_link: str, tip_link: str, source: str) -> Chain:
    links = {lk.name: lk for lk in robot.links}
    for role, name in (("--base-link", base_link), ("--tip-link", tip_link)):
        if name not in links:
            raise UrdfError(source, f"link '{name}'", f"no such link (the {role}); links: {sorted(links)[:12]}"
                                                      f"{' ...' if len(links) > 12 else ''}")
    by_child = {}
    children = {}
    for j in robot.joints:
        by_child[j.child] = j
        children.setdefault(j.parent, []).append(j)
    path = []  # joints from tip up to base
    cur = tip_link
    while cur != base_link:
        j = by_child.get(cur)
        if j is None:
            raise UrdfError(source, f"link '{tip_link}'", f"no path from the base link '{base_link}' to the tip link "
                                                         f"'{tip_link}' (the tip is not below the base)")
        path.append(j)
        cur = j.parent
    path.reverse()
    on_chain = {j.name for j in path}
    notes: list[str] = []

    def subtree(link_name: str) -> Body:
        """The link and every descendant off the chain, rigidly (joints locked at 0), in its frame."""
        b = link_body(links[link_name], source)
        for j in children.get(link_name, []):
            if j.name in on_chain:
                continue
            if j.type in MOVING:
                notes.append(f"joint '{j.name}' ({j.type}) is not on the chain from '{base_link}' to '{tip_link}': "
                             "its link is locked at 0 and its mass merged")
            b.add(subtree(j.child), origin_of(j.origin))
        return b

    base_body = subtree(base_link)
    joints: list[ChainJoint] = []
    T_acc = np.eye(4)
    body = base_body
    for j in path:
        el = f"joint '{j.name}'"
        if j.type in UNSUPPORTED:
            raise UrdfError(source, el, f"a {j.type} joint in the chain; an arm has revolute, continuous, prismatic "
                                        "or fixed joints only")
        if j.type == "fixed":
            T_acc = T_acc @ origin_of(j.origin)
            body.add(subtree(j.child), T_acc)
            continue
        if j.type not in MOVING:
            raise UrdfError(source, el, f"unknown joint type {j.type!r}")
        axis = np.array([1.0, 0.0, 0.0]) if j.axis is None else np.asarray(j.axis, dtype=float)
        n = float(np.linalg.norm(axis))
        if not np.isfinite(n) or n < 1e-9:
            raise UrdfError(source, f"{el} <axis>", f"expected a non-zero axis, got {axis.tolist()}")
        child = subtree(j.child)
        joints.append(ChainJoint(name=j.name, type=MOVING[j.type], urdf_type=j.type, T_fixed=T_acc,
                                 T_origin=origin_of(j.origin), axis=axis / n, body=child, limit=j.limit,
                                 dynamics=j.dynamics))
        body, T_acc = child, np.eye(4)
    if not joints:
        raise UrdfError(source, f"link '{tip_link}'", f"no moving joint between '{base_link}' and '{tip_link}'")
    for cj in joints:
        if cj.body.mass <= 0:
            raise UrdfError(source, f"link '{cj.body.links[0]}'",
                            f"has no <inertial> with a positive mass (nor has anything fixed to it); every link "
                            f"moved by a joint needs one (moved by joint '{cj.name}')")
    return Chain(joints=joints, T_tip=T_acc, base_body=base_body, notes=notes)
