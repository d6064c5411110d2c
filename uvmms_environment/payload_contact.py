"""A free payload's compliant contact with the seabed (before its pick-up, or after its
release): ``contact.body_wrench`` on spheres fixed in the payload's frame, sampled at the
communication points and held over the step, like the vehicle's (``attached.SeabedRun``).
One implementation for the payload FMU and the monolithic reference: both give it to
``uvmms_physics.payload.PayloadUnit`` as its ``contact``."""
from __future__ import annotations

import numpy as np

from . import contact
from .seabed import Seabed


def default_points(body: dict) -> tuple[np.ndarray, np.ndarray]:
    """Contact spheres (centres (n, 3) m in the payload's frame, radii (n,) m) from its
    ``shape``: a box's 8 corners, a cylinder's 8 points on its two rims, a sphere's centre
    with its radius; none without a shape."""
    s = body.get("shape") if isinstance(body, dict) else None
    if not isinstance(s, dict):
        return np.zeros((0, 3)), np.zeros(0)
    c = np.asarray(s.get("center", [0.0, 0.0, 0.0]), float)
    kind = s.get("type")
    if kind == "box":
        h = 0.5 * np.asarray(s["size"], float)
        pts = np.array([[i * h[0], j * h[1], k * h[2]] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)])
        return pts + c, np.zeros(8)
    if kind == "cylinder":
        a = "xyz".index(s.get("axis", "z"))
        u, v = [i for i in range(3) if i != a]
        pts = []
        for end in (-0.5, 0.5):
            for ang in np.arange(4) * np.pi / 2:
                p = np.zeros(3)
                p[a] = end * float(s["length"])
                p[u], p[v] = float(s["radius"]) * np.cos(ang), float(s["radius"]) * np.sin(ang)
                pts.append(p)
        return np.array(pts) + c, np.zeros(8)
    if kind == "sphere":
        return c[None, :], np.array([float(s["radius"])])
    return np.zeros((0, 3)), np.zeros(0)


class PayloadContact:
    """``contact(x)`` -> the wrench on the payload at its origin, body axes (6,), at its
    state x = [p (3), Q (4), nu (6)]; ``force`` (3,) N world and ``normal`` (N, the sum of
    the normal forces) of the last call."""

    def __init__(self, seabed: Seabed, model: contact.ContactModel, points, radii):
        self.seabed, self.model = seabed, model
        self.points, self.radii = np.asarray(points, float).reshape(-1, 3), np.asarray(radii, float)
        self.force, self.normal = np.zeros(3), 0.0

    def __call__(self, x) -> np.ndarray:
        from uvmms_physics.spatial import quat_to_rot

        x = np.asarray(x, float)
        R = quat_to_rot(x[3:7] / np.linalg.norm(x[3:7]))
        W, fn, _ = contact.body_wrench(self.model, self.seabed, x[0:3], R, R @ x[10:13], R @ x[7:10], self.points,
                                       self.radii)
        self.force, self.normal = R @ W[3:6], float(np.sum(fn))
        return W

    @classmethod
    def from_data(cls, d: dict) -> "PayloadContact":
        """From the mapping ``to_data`` gives (the payload FMU's build data)."""
        hm = d.get("height_map")
        bed = Seabed(depth=float(d["depth"]), slope=tuple(d["slope"])) if not hm else Seabed(
            depth=float(d["depth"]), slope=tuple(d["slope"]), grid_x=tuple(hm["x"]), grid_y=tuple(hm["y"]),
            depths=tuple(map(tuple, hm["depths"])))
        return cls(bed, contact.ContactModel(**d["contact"]), d["points"], d["radii"])

    @classmethod
    def for_scenario(cls, sc) -> "PayloadContact | None":
        """The scenario's seabed (``seabed``) on its payload's default spheres, or None."""
        sb = getattr(sc, "seabed", None)
        if sb is None or sc.payload is None:
            return None
        pts, rad = default_points(sc.payload.body_dict)
        return cls(sb.seabed, sb.contact, pts, rad) if len(rad) else None

    def to_data(self) -> dict:
        b, c = self.seabed, self.model
        return {"depth": b.depth, "slope": list(b.slope),
                "height_map": None if not b.is_map else {"x": list(b.grid_x), "y": list(b.grid_y),
                                                        "depths": [list(r) for r in b.depths]},
                "contact": {"stiffness": c.stiffness, "damping": c.damping, "friction": c.friction,
                            "slip_velocity": c.slip_velocity},
                "points": self.points.tolist(), "radii": self.radii.tolist()}
