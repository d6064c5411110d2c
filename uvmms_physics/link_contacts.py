"""Contact spheres on an arm's links (system file ``manipulators[k].contacts``): where the
seabed touches a link (``uvmms_environment.link_contact`` turns them into wrenches).

Each entry names a link (1-based, as the FMI names count them) and gives a sphere's
centre (m, link frame) and radius (m; 0: a point), or neither, and then the spheres come
from the link's ``shape``:

    sphere    one sphere: the shape's centre and radius
    cylinder  two spheres of radius r' = min(r, L/2) on the axis, centres at
              +-(L/2 - r') from the centre (one if L <= 2 r; they touch the end faces and the mantle:
              a capsule inside the cylinder, whose lowest point on a plane is the
              cylinder's to within r - r' at its rim)
    box       its eight corners (points)

A centre must lie inside the link's shape (when it has one: a link without a shape has
no volume to check against). ``read_arm_contacts`` reports every problem as
(field, message), like the rest of the system file."""
from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from . import spatial

_AXES = {"x": 0, "y": 1, "z": 2}
_ENTRY_KEYS = ("link", "position", "radius")


@dataclasses.dataclass(frozen=True, eq=False)
class LinkContacts:
    """Contact spheres of one arm: ``link`` (n,) int, 1-based; ``points`` (n, 3) m, centres
    in their link's frame; ``radii`` (n,) m."""

    link: np.ndarray
    points: np.ndarray
    radii: np.ndarray

    def __len__(self) -> int:
        return int(self.link.shape[0])

    def to_list(self) -> list[dict]:
        """The system file's form (explicit spheres: a shape's already expanded)."""
        return [{"link": int(l), "position": [float(x) for x in p], "radius": float(r)}
                for l, p, r in zip(self.link, self.points, self.radii)]


def _shape_frame(shape: dict) -> tuple[np.ndarray, np.ndarray]:
    """(centre (3,), R (3, 3) shape axes to link axes) of a raw ``shape`` mapping."""
    c = np.asarray(shape.get("center", [0.0, 0.0, 0.0]), float)
    rpy = [_num(x) for x in shape.get("rpy", [0.0, 0.0, 0.0])]
    return c, spatial.rot_from_rpy(*rpy)


def _num(x) -> float:
    if isinstance(x, str):
        from .expressions import eval_expr
        return float(eval_expr(x))
    return float(x)


def shape_spheres(shape: dict) -> tuple[np.ndarray, np.ndarray]:
    """The default contact spheres (centres (n, 3) link frame, radii (n,)) of a link's raw
    ``shape`` mapping, already validated by ``shapes.read_shape`` (module docstring)."""
    c, R = _shape_frame(shape)
    kind = shape["type"]
    if kind == "sphere":
        return c[None].copy(), np.array([_num(shape["radius"])])
    if kind == "cylinder":
        r, L = _num(shape["radius"]), _num(shape["length"])
        a = R[:, _AXES[shape.get("axis", "x")]]
        rr = min(r, 0.5 * L)
        s = 0.5 * L - rr
        if s <= 0.0:  # a disc no thicker than its diameter: one sphere
            return c[None].copy(), np.array([rr])
        return np.array([c - s * a, c + s * a]), np.array([rr, rr])
    size = np.asarray([_num(x) for x in shape["size"]])
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * (0.5 * size)
    return c + corners @ R.T, np.zeros(8)


def inside_shape(shape: dict, p, tol: float = 1e-9) -> bool:
    """Whether the point p (3,) m, link frame, lies in the link's raw ``shape`` (validated)."""
    c, R = _shape_frame(shape)
    u = R.T @ (np.asarray(p, float) - c)  # shape axes
    kind = shape["type"]
    if kind == "sphere":
        return bool(np.linalg.norm(u) <= _num(shape["radius"]) + tol)
    if kind == "cylinder":
        j = _AXES[shape.get("axis", "x")]
        radial = math.hypot(*[u[i] for i in range(3) if i != j])
        return bool(abs(u[j]) <= 0.5 * _num(shape["length"]) + tol and radial <= _num(shape["radius"]) + tol)
    half = 0.5 * np.asarray([_num(x) for x in shape["size"]])
    return bool(np.all(np.abs(u) <= half + tol))


def read_arm_contacts(rd, obj: Any, path: str, link_shapes: list) -> LinkContacts | None:
    """The ``contacts`` list of a manipulator (``rd`` the system file's FieldReader, ``path``
    its field, ``link_shapes`` each link's raw ``shape`` mapping if valid, else None, in
    joint order). Problems go to ``rd.bad``; None when there are any."""
    n0 = len(rd.problems)
    L = len(link_shapes)
    if not isinstance(obj, list) or not obj:
        rd.bad(path, f"expected a list of contact spheres {{link: l, position: [x, y, z], radius: r}} "
                     f"(or {{link: l}}: from the link's shape), got {obj!r}"[:200])
        return None
    links, pts, rad = [], [], []
    for i, e in enumerate(obj):
        f = f"{path}[{i}]"
        m = rd.mapping(e, f, {"link"}, {"position", "radius"})
        if m is None or "link" not in m:
            continue
        l = m["link"]
        if isinstance(l, bool) or not isinstance(l, int) or not 1 <= l <= L:
            rd.bad(f"{f}.link", f"unknown link {l!r}: expected a link number 1..{L} of this arm")
            continue
        shape = link_shapes[l - 1]
        if "position" not in m:
            if "radius" in m:
                rd.bad(f"{f}.position", "missing: a radius needs its sphere's centre (m, link frame)")
            elif shape is None:
                rd.bad(f"{f}.position", f"missing: link {l} has no shape to take contact spheres from; give "
                                        "position [x, y, z] (m, link frame) and radius (m)")
            else:
                p, r = shape_spheres(shape)
                links += [l] * len(r)
                pts += list(p)
                rad += list(r)
            continue
        p = rd.vector(m["position"], f"{f}.position", 3)
        r = rd.number(m.get("radius"), f"{f}.radius", nonneg=True, default=0.0)
        if not np.all(np.isfinite(p)) or not math.isfinite(r):
            continue
        if shape is not None and not inside_shape(shape, p):
            rd.bad(f"{f}.position", f"{p.tolist()} m is inside no body: outside link {l}'s shape "
                                    f"({shape['type']} about {list(shape.get('center', [0, 0, 0]))} m)")
            continue
        links.append(l)
        pts.append(p)
        rad.append(r)
    if len(rd.problems) > n0:
        return None
    return LinkContacts(np.array(links, dtype=np.int64), np.array(pts, float).reshape(-1, 3), np.array(rad, float))
