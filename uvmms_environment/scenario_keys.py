"""A scenario's ``tether`` and ``seabed`` keys (docs/environment.md): read and checked, every
problem a (field, message) pair the scenario reader reports as ``file: field: message``.

``read_tether`` / ``read_seabed`` return a ``TetherSpec`` / ``SeabedSpec`` (or None with
problems); ``step_checks.step_findings`` lists what ``uvmms validate`` warns about (a
contact stiffness the scenario's step does not allow)."""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .contact import ContactModel
from .seabed import Seabed
from .tether import TetherModel

TETHER_KEYS = ("anchor", "attachment", "length", "segments", "EA", "damping", "mass_per_length",
               "volume_per_length", "diameter", "drag", "added_mass", "substep")
SEABED_KEYS = ("depth", "slope", "height_map", "contact", "contacts")


@dataclasses.dataclass(frozen=True)
class TetherSpec:
    model: TetherModel
    anchor: tuple  # (3,) m, world: the surface point at t = start_time
    anchor_velocity: tuple  # (3,) m/s, world: its prescribed (constant) velocity
    frame: str  # the system file's frame the attachment is given in ("vehicle", "<arm>.link<l>", ...)
    attachment: tuple  # (3,) m, the attachment point in that frame's axes, from its origin
    body: int = 0  # the body the frame is fixed on (0: the vehicle; b > 0: that link, paper's numbering)
    r_body: tuple = (0.0, 0.0, 0.0)  # (3,) m, the attachment point from that body's origin, its axes


@dataclasses.dataclass(frozen=True)
class SeabedSpec:
    seabed: Seabed
    contact: ContactModel
    points: np.ndarray  # (n, 3) m: contact spheres' centres on the vehicle, vehicle axes (from O_0)
    radii: np.ndarray  # (n,) m


def _number(v):
    """A YAML number or an expression of the files' number grammar ("1.0e4", "pi/2"); else v."""
    if isinstance(v, str):
        from uvmms_physics.expressions import eval_expr
        try:
            return eval_expr(v)
        except (ValueError, SyntaxError, ZeroDivisionError, TypeError):
            return v
    return v


class _Probs(list):
    def num(self, raw, field, default=None, *, positive=False, nonneg=False, unit=""):
        v = raw.get(field.rsplit(".", 1)[-1], default) if isinstance(raw, dict) else default
        v = _number(v)
        if v is None:
            self.append((field, f"missing required key (a number, {unit})"))
            return math.nan
        ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
        if ok and positive and v <= 0:
            self.append((field, f"expected a positive number ({unit}), got {v!r}"))
        elif ok and nonneg and v < 0:
            self.append((field, f"expected a number >= 0 ({unit}), got {v!r}"))
        elif not ok:
            self.append((field, f"expected a finite number ({unit}), got {v!r}"))
            return math.nan
        return float(v)

    def vec(self, v, field, n=3, unit="m"):
        try:
            a = np.asarray([_number(x) for x in v], dtype=float)
        except (TypeError, ValueError):
            a = None
        if a is None or a.shape != (n,) or not np.all(np.isfinite(a)) or any(isinstance(x, bool) for x in v):
            self.append((field, f"expected {n} finite numbers ({unit}), got {v!r}"))
            return None
        return tuple(float(x) for x in a)

    def keys(self, raw, field, allowed):
        if not isinstance(raw, dict):
            self.append((field, f"expected a mapping with keys {', '.join(allowed)}, got {raw!r}"))
            return False
        for k in raw:
            if k not in allowed:
                self.append((f"{field}.{k}", f"unknown key; expected one of {', '.join(allowed)}"))
        return True


def _fmt(v) -> str:
    return "[" + ", ".join(f"{float(x):.4g}" for x in v) + "]"


def _vehicle_start(model, init):
    from uvmms_physics.spatial import quat_from_rpy, quat_to_rot
    return np.asarray(init.position, float), quat_to_rot(quat_from_rpy(*init.rpy))


def start_flow(scenario) -> np.ndarray:
    """The flow velocity at the start (3,) m/s: the scenario's current at t0, else the system's."""
    cs = scenario.current_sampler()
    if cs is not None:
        return np.asarray(cs.inputs(0)[0], float)
    return np.asarray(scenario.model.spec.environment.fluid_velocity, float)


def attachment_start(scenario) -> np.ndarray:
    """The attachment point at the start (3,) m, world."""
    te = scenario.tether
    return body_point(scenario.model, scenario.initial_state, te.body, te.r_body)


def body_point(model, init, body: int, r) -> np.ndarray:
    """The point r (3,) m of body ``body`` (its axes, from its origin) at the initial state
    ``init`` (3,) m, world: on the vehicle p + R r, on a link through the forward kinematics
    at the starting joint positions."""
    from uvmms_physics.spatial import quat_from_rpy, quat_to_rot

    Q = quat_from_rpy(*init.rpy)
    if body == 0:
        return np.asarray(init.position, float) + quat_to_rot(Q) @ np.asarray(r, float)
    from uvmms_physics.dynamics import forward_kinematics
    from uvmms_physics.model import create_data

    data = create_data(model)
    forward_kinematics(model, data, np.asarray(init.position, float), Q, np.zeros(6), np.asarray(init.q, float),
                       np.zeros(model.nq))
    return data.pw[body] + data.Rw[body] @ np.asarray(r, float)


def read_tether(raw, model, init, fluid_density: float, gravity: float, where: str = "tether"):
    """(TetherSpec or None, problems) of a scenario's ``tether`` mapping; ``model`` the
    system's Model (its vehicle), ``init`` the scenario's initial state."""
    P = _Probs()
    if not P.keys(raw, where, TETHER_KEYS):
        return None, P
    anc = raw.get("anchor")
    a_pos, a_vel = None, (0.0, 0.0, 0.0)
    if P.keys(anc, f"{where}.anchor", ("position", "velocity")):
        if "position" not in anc:
            P.append((f"{where}.anchor.position", "missing required key (3 numbers, m, world NED)"))
        else:
            a_pos = P.vec(anc["position"], f"{where}.anchor.position")
        if "velocity" in anc:
            a_vel = P.vec(anc["velocity"], f"{where}.anchor.velocity", unit="m/s") or a_vel
    att = raw.get("attachment")
    frame, r_a, body, r_b = "vehicle", None, 0, None
    if P.keys(att, f"{where}.attachment", ("frame", "position")):
        from uvmms_sensors.config import frames  # the system file's frames, as the sensors resolve them

        fr = frames(model) if model is not None else {"vehicle": (0, np.zeros(3), np.eye(3))}
        frame = att.get("frame", "vehicle")
        if not isinstance(frame, str) or frame not in fr:
            P.append((f"{where}.attachment.frame", f"unknown frame {frame!r}; the system file's frames are "
                                                   f"{sorted(fr)}"))
            frame = "vehicle"
        r_a = P.vec(att.get("position", [0.0, 0.0, 0.0]), f"{where}.attachment.position")
        if r_a is not None:
            body, r0, R0 = fr[frame]
            r_b = tuple(float(c) for c in np.asarray(r0, float) + np.asarray(R0, float) @ np.asarray(r_a))
        if r_b is not None and body == 0 and model is not None and model.spec.vehicle.geometry is not None:
            size, center = (np.asarray(x, float) for x in model.spec.vehicle.geometry)
            if np.any(np.abs(np.asarray(r_b) - center) > 0.5 * size + 1e-9):
                P.append((f"{where}.attachment.position", f"{_fmt(r_a)} m in frame {frame} ({_fmt(r_b)} m from O_0) "
                                                          f"is outside the vehicle's hull box "
                                                          f"(size {_fmt(size)} m about {_fmt(center)} m)"))
    length = P.num(raw, f"{where}.length", positive=True, unit="m")
    seg = raw.get("segments", 50)
    if not (isinstance(seg, int) and not isinstance(seg, bool) and seg >= 1):
        P.append((f"{where}.segments", f"expected a whole number >= 1, got {seg!r}"))
        seg = 1
    EA = P.num(raw, f"{where}.EA", positive=True, unit="N")
    damping = P.num(raw, f"{where}.damping", 0.0, nonneg=True, unit="N s")
    mu = P.num(raw, f"{where}.mass_per_length", positive=True, unit="kg/m")
    d = P.num(raw, f"{where}.diameter", positive=True, unit="m")
    vol = P.num(raw, f"{where}.volume_per_length", (math.pi * d * d / 4) if math.isfinite(d) else 0.0,
                nonneg=True, unit="m^3/m")
    coef = {}
    for key, names, dflt in (("drag", ("normal", "tangential"), (1.2, 0.008)),
                             ("added_mass", ("normal", "tangential"), (1.0, 0.0))):
        sub = raw.get(key, {})
        if P.keys(sub, f"{where}.{key}", names):
            for nm, dv in zip(names, dflt):
                coef[(key, nm)] = P.num(sub, f"{where}.{key}.{nm}", dv, nonneg=True, unit="1")
    substep = P.num(raw, f"{where}.substep", 0.0, nonneg=True, unit="s")
    if P:
        return None, P
    m = TetherModel(length=length, n_segments=seg, EA=EA, damping=damping, mass_per_length=mu,
                    volume_per_length=vol, diameter=d, Cdn=coef[("drag", "normal")],
                    Cdt=coef[("drag", "tangential")], Can=coef[("added_mass", "normal")],
                    Cat=coef[("added_mass", "tangential")], fluid_density=fluid_density, gravity=gravity,
                    substep=substep)
    for f, msg in m.validate():
        P.append((f"{where}.{f}", msg))
    dist = float(np.linalg.norm(body_point(model, init, body, r_b) - np.asarray(a_pos)))
    if dist >= length:
        P.append((f"{where}.length", f"{length:g} m is shorter than the distance from the anchor to the attachment "
                                     f"at the start ({dist:.4g} m)"))
    if P:
        return None, P
    return TetherSpec(m, a_pos, a_vel, frame, r_a, body, r_b), P


def default_contact_points(model) -> tuple[np.ndarray, np.ndarray]:
    """The eight corners of the vehicle's hull box (system file ``vehicle.geometry``) as
    contact points (radius 0); none without a geometry."""
    g = model.spec.vehicle.geometry
    if g is None:
        return np.zeros((0, 3)), np.zeros(0)
    size, center = (np.asarray(x, float) for x in g)
    pts = np.array([center + 0.5 * size * [sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    return pts, np.zeros(len(pts))


def read_seabed(raw, model, init, where: str = "seabed"):
    """(SeabedSpec or None, problems) of a scenario's ``seabed`` mapping."""
    P = _Probs()
    if not P.keys(raw, where, SEABED_KEYS):
        return None, P
    depth = P.num(raw, f"{where}.depth", unit="m, positive down")
    slope = P.vec(raw.get("slope", [0.0, 0.0]), f"{where}.slope", 2, "rad") or (0.0, 0.0)
    if any(abs(s) >= math.pi / 2 for s in slope):
        P.append((f"{where}.slope", f"expected angles within (-pi/2, pi/2) rad, got {list(slope)}"))
    gx = gy = zs = None
    hm = raw.get("height_map")
    if hm is not None and P.keys(hm, f"{where}.height_map", ("x", "y", "depths")):
        for key in ("x", "y", "depths"):
            if key not in hm:
                P.append((f"{where}.height_map.{key}", "missing required key"))
        if all(k in hm for k in ("x", "y", "depths")):
            try:
                gx, gy, zs = (np.asarray(hm[k], dtype=float) for k in ("x", "y", "depths"))
            except (TypeError, ValueError):
                P.append((f"{where}.height_map", "expected x (nx numbers), y (ny numbers), depths (nx rows of ny "
                                                 "numbers), m"))
            else:
                for k, a in (("x", gx), ("y", gy)):
                    if a.ndim != 1 or len(a) < 2 or not np.all(np.diff(a) > 0) or not np.all(np.isfinite(a)):
                        P.append((f"{where}.height_map.{k}", f"expected at least 2 increasing finite numbers (m), "
                                                             f"got {hm[k]!r}"))
                if zs.shape != (gx.size, gy.size) or not np.all(np.isfinite(zs)):
                    P.append((f"{where}.height_map.depths", f"expected {gx.size} rows of {gy.size} finite depths "
                                                            f"(m), got shape {zs.shape}"))
    c = raw.get("contact", {})
    k = cd = mu = veps = math.nan
    if P.keys(c, f"{where}.contact", ("stiffness", "damping", "friction", "slip_velocity")):
        k = P.num(c, f"{where}.contact.stiffness", positive=True, unit="N/m")
        cd = P.num(c, f"{where}.contact.damping", nonneg=True, unit="N s/m")
        mu = P.num(c, f"{where}.contact.friction", 0.5, nonneg=True, unit="1")
        veps = P.num(c, f"{where}.contact.slip_velocity", 1.0e-3, positive=True, unit="m/s")
    pts, rad = default_contact_points(model) if model is not None else (np.zeros((0, 3)), np.zeros(0))
    cs = raw.get("contacts")
    if cs is not None and P.keys(cs, f"{where}.contacts", ("vehicle",)) and "vehicle" in cs:
        lst = cs["vehicle"]
        if not isinstance(lst, list) or not lst:
            P.append((f"{where}.contacts.vehicle",
                      f"expected a list of {{position: [x, y, z], radius: r}}, got {lst!r}"))
        else:
            pl, rl = [], []
            g = model.spec.vehicle.geometry if model is not None else None
            for i, e in enumerate(lst):
                f = f"{where}.contacts.vehicle[{i}]"
                if not P.keys(e, f, ("position", "radius")):
                    continue
                p = P.vec(e.get("position"), f"{f}.position")
                r = P.num(e, f"{f}.radius", 0.0, nonneg=True, unit="m")
                if p is not None and g is not None:
                    size, center = (np.asarray(x, float) for x in g)
                    if np.any(np.abs(np.asarray(p) - center) > 0.5 * size + 1e-9):
                        P.append((f"{f}.position", f"{list(p)} m is inside no body: outside the vehicle's hull "
                                                   f"box (size {list(size)} m about {list(center)} m)"))
                if p is not None:
                    pl.append(p)
                    rl.append(r)
            pts, rad = np.array(pl, float).reshape(-1, 3), np.array(rl, float)
    if P:
        return None, P
    bed = Seabed(depth=depth, slope=slope) if gx is None else Seabed(
        depth=depth, slope=slope, grid_x=tuple(gx), grid_y=tuple(gy), depths=tuple(map(tuple, zs)))
    if model is not None and len(pts):
        p0, R0 = _vehicle_start(model, init)
        h, _ = bed.height_and_normal(p0 + pts @ R0.T)
        if np.any(h - rad < 0):
            i = int(np.argmin(h - rad))
            P.append((f"{where}.depth", f"the seabed is above the vehicle's start: contact point {i} "
                                        f"({list(pts[i])} m) is {-(h[i] - rad[i]):.4g} m below the bottom"))
    if model is not None and not P:
        _links_above(P, where, bed, model, init)
    if P:
        return None, P
    return SeabedSpec(bed, ContactModel(k, cd, mu, veps), pts, rad), P


def _links_above(P, where: str, bed: Seabed, model, init) -> None:
    """The seabed above an arm's contact sphere (system file ``manipulators[k].contacts``) at
    the start: a problem of ``<where>.depth`` naming the arm, the sphere and its link."""
    from uvmms_physics.dynamics import forward_kinematics
    from uvmms_physics.model import create_data

    arms = [(k, a) for k, a in enumerate(model.spec.arms) if a.contacts is not None and len(a.contacts)]
    if not arms or getattr(init, "q", None) is None:
        return
    from uvmms_physics.spatial import quat_from_rpy
    data = create_data(model)
    forward_kinematics(model, data, np.asarray(init.position, float), quat_from_rpy(*init.rpy), np.zeros(6),
                       np.asarray(init.q, float), np.zeros(model.nq))
    for k, a in arms:
        c = a.contacts
        b = int(model.arm_lo[k]) + c.link - 1
        pw = data.pw[b] + np.einsum("nij,nj->ni", data.Rw[b], c.points)
        h, _ = bed.height_and_normal(pw)
        if np.any(h - c.radii < 0):
            i = int(np.argmin(h - c.radii))
            P.append((f"{where}.depth", f"the seabed is above arm {a.name}'s start: its contact sphere {i + 1} "
                                        f"(link {int(c.link[i])}) is {-(h[i] - c.radii[i]):.4g} m below the bottom"))


def read_environment(bad, top: dict, model, init) -> tuple[TetherSpec | None, SeabedSpec | None]:
    """The scenario reader's one call: ``tether`` and ``seabed`` of the top mapping, each
    problem passed to ``bad(field, message)``."""
    env = model.spec.environment
    tether = seabed = None
    if top.get("tether") is not None:
        tether, probs = read_tether(top["tether"], model, init, env.fluid_density, env.gravity)
        for f, m in probs:
            bad(f, m)
    if top.get("seabed") is not None:
        seabed, probs = read_seabed(top["seabed"], model, init)
        for f, m in probs:
            bad(f, m)
    if tether is not None and seabed is not None:
        h, _ = seabed.seabed.height_and_normal(np.asarray(tether.anchor)[None])
        if h[0] < 0:
            bad("tether.anchor.position", f"{list(tether.anchor)} m is {-h[0]:.4g} m below the seabed")
    return tether, seabed

