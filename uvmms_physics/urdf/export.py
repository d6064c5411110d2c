"""A whole system as URDF (``uvmms export-urdf``): the vehicle as the root link (a floating
base for the viewer: RViz and Foxglove place it by a TF), every arm as a chain of revolute
or prismatic joints whose <origin> is exactly the joint's modified DH transform at q = 0
(axis z), each link's inertial (mass, CoG, inertia about the CoG in link axes) and its
shape as collision and visual geometry; the thrusters and each arm's attachment frame and
end effector as massless links on fixed joints.

What URDF has no element for (buoyancy volume and centre, the paper's or Fossen's fluid
coefficients, stop stiffness and damping, Coulomb smoothing, armature) is kept in
``<uvmms:body>`` / ``<uvmms:joint>`` elements (JSON, namespace ``urn:uvmms:urdf:1``) that
URDF readers ignore and ``uvmms import-urdf`` reads back, so that a round trip gives the
same system-file numbers.
"""
from __future__ import annotations

import json
import math
from xml.sax.saxutils import quoteattr

import numpy as np

from .. import spatial
from ..system_file import SystemSpec, joint_hardware_to_dict, spec_to_dict
from .read import EXT_NS, NO_LIMIT


def _f(x: float) -> str:
    return repr(float(x))


def _v(v) -> str:
    return " ".join(_f(x) for x in v)


def _origin(R, p) -> str:
    return f'<origin xyz="{_v(p)}" rpy="{_v(spatial.rpy_from_rot(R))}"/>'


def _inertial(mass, com, I) -> str:
    return (f'<inertial><origin xyz="{_v(com)}" rpy="0 0 0"/><mass value="{_f(mass)}"/>'
            f'<inertia ixx="{_f(I[0][0])}" ixy="{_f(I[0][1])}" ixz="{_f(I[0][2])}" iyy="{_f(I[1][1])}" '
            f'iyz="{_f(I[1][2])}" izz="{_f(I[2][2])}"/></inertial>')


_TO_Z = {"x": spatial.rot_y(math.pi / 2), "y": spatial.rot_x(-math.pi / 2), "z": np.eye(3)}  # maps z onto the axis


def _geometry(shape: dict) -> str:
    """Collision and visual elements of a system-file shape mapping."""
    c = shape.get("center", [0, 0, 0])
    R = spatial.rot_from_rpy(*shape.get("rpy", [0, 0, 0]))
    kind = shape["type"]
    if kind == "sphere":
        g = f'<sphere radius="{_f(shape["radius"])}"/>'
    elif kind == "cylinder":
        R = R @ _TO_Z[shape.get("axis", "x")]
        g = f'<cylinder radius="{_f(shape["radius"])}" length="{_f(shape["length"])}"/>'
    else:
        g = f'<box size="{_v(shape["size"])}"/>'
    o = _origin(R, c)
    return f"<collision>{o}<geometry>{g}</geometry></collision><visual>{o}<geometry>{g}</geometry></visual>"


_RIGID = ("mass", "inertia", "center_of_gravity")


def _body_link(name: str, body: dict, shape: dict | None) -> str:
    I = np.asarray(body["inertia"], dtype=float)
    if I.ndim == 1:
        I = np.diag(I)
    fluid = {k: v for k, v in body.items() if k not in _RIGID}
    geo = _geometry(shape) if shape else ""
    ext = f"<uvmms:body>{json.dumps(fluid)}</uvmms:body>" if fluid else ""
    return f'<link name="{name}">{_inertial(body["mass"], body["center_of_gravity"], I)}{geo}{ext}</link>'


def _empty(name: str) -> str:
    return f'<link name="{name}"/>'


def _fixed(name, parent, child, R, p) -> str:
    return (f'<joint name="{name}" type="fixed"><parent link="{parent}"/><child link="{child}"/>'
            f"{_origin(R, p)}</joint>")


def _hull(spec) -> dict | None:
    """The vehicle's ``geometry`` box as a shape mapping (for the viewer), or None."""
    g = spec.vehicle.geometry
    return None if g is None else {"type": "box", "size": g[0].tolist(), "center": g[1].tolist()}


def shapes_of(data: dict) -> dict:
    """{"vehicle" | (arm index, joint index): shape mapping} of a system file's raw mapping
    (the shapes as written; the spec keeps only the coefficients derived from them)."""
    out = {}
    try:
        if "shape" in data["vehicle"]["body"]:
            out["vehicle"] = data["vehicle"]["body"]["shape"]
        for k, arm in enumerate(data.get("manipulators") or []):
            for l, j in enumerate(arm.get("joints") or []):
                if isinstance(j.get("link"), dict) and "shape" in j["link"]:
                    out[(k, l)] = j["link"]["shape"]
    except (KeyError, TypeError, AttributeError):
        pass
    return out


def _numbers(shape: dict) -> dict:
    """A shape mapping with its expressions ('pi/2') evaluated."""
    from ..expressions import eval_expr as _eval_expr

    def ev(x):
        if isinstance(x, str) and x not in ("x", "y", "z", "sphere", "cylinder", "box"):
            return _eval_expr(x)
        if isinstance(x, list):
            return [ev(v) for v in x]
        return x
    return {k: ev(v) for k, v in shape.items()}


def system_to_urdf(spec: SystemSpec, shapes: dict | None = None) -> str:
    """URDF text of a system (vehicle root link named 'vehicle'); ``shapes`` (from
    :func:`shapes_of`) adds each body's shape as collision and visual geometry."""
    shapes = {k: _numbers(v) for k, v in (shapes or {}).items()}
    from ..thruster_layout import thruster_positions
    d = spec_to_dict(spec)
    out = [f'<?xml version="1.0"?>',
           f"<!-- {spec.name}: written by 'uvmms export-urdf' from {spec.source}. Frames: the vehicle frame O_0 "
           "(x forward, y starboard, z down); joint origins are the modified DH transforms at q = 0. -->",
           f'<robot name={quoteattr(spec.name)} xmlns:uvmms="{EXT_NS}">',
           _body_link("vehicle", d["vehicle"]["body"], shapes.get("vehicle") or _hull(spec))]
    T = spec.vehicle.thruster_matrix
    for i, (r, dvec) in enumerate(thruster_positions(T)):
        # a frame whose x axis is the thrust direction (for viewers; the wrench is [d; r x d])
        x = dvec / np.linalg.norm(dvec)
        helper = np.array([0.0, 0.0, 1.0]) if abs(x[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
        y = np.cross(helper, x)
        y /= np.linalg.norm(y)
        R = np.column_stack([x, y, np.cross(x, y)])
        out.append(_empty(f"thruster_{i + 1}"))
        out.append(_fixed(f"thruster_{i + 1}_joint", "vehicle", f"thruster_{i + 1}", R, r))
    for k, (arm, ad) in enumerate(zip(spec.arms, d.get("manipulators", []))):
        a = arm.name
        out.append(_empty(f"{a}_attachment"))
        out.append(_fixed(f"{a}_attachment_joint", "vehicle", f"{a}_attachment",
                          spatial.rot_from_rpy(*arm.attachment_rpy), arm.attachment_position))
        parent = f"{a}_attachment"
        for l, (j, jd) in enumerate(zip(arm.joints, ad["joints"])):
            link = f"{a}_link{l + 1}"
            Tdh = spatial.dh_modified(j.alpha, j.a, j.theta, j.d)
            lim = []
            if math.isfinite(j.effort_limit):
                lim.append(f'effort="{_f(j.effort_limit)}"')
            if j.has_limits:
                if math.isfinite(j.lower):
                    lim.append(f'lower="{_f(j.lower)}"')
                if math.isfinite(j.upper):
                    lim.append(f'upper="{_f(j.upper)}"')
            # URDF wants a <limit> with a velocity on revolute and prismatic joints: the system
            # file has no velocity limit (NO_LIMIT stands for none); a revolute joint without
            # stops is written 'continuous', a prismatic one gets stops at -+NO_LIMIT
            jtype = "continuous" if (j.type == "revolute" and not j.has_limits) else j.type
            if j.type == "prismatic" and not j.has_limits:
                lim += [f'lower="{_f(-NO_LIMIT)}"', f'upper="{_f(NO_LIMIT)}"']
            if "effort" not in " ".join(lim):
                lim.insert(0, f'effort="{_f(NO_LIMIT)}"')
            limit = f'<limit {" ".join(lim)} velocity="{_f(NO_LIMIT)}"/>'
            dyn = (f'<dynamics damping="{_f(j.viscous)}" friction="{_f(j.coulomb)}"/>' if j.has_friction else "")
            hw = joint_hardware_to_dict(j)
            ext = f"<uvmms:joint>{json.dumps(hw)}</uvmms:joint>" if hw else ""
            out.append(_body_link(link, jd["link"], shapes.get((k, l))))
            out.append(f'<joint name="{a}_joint{l + 1}" type="{jtype}"><parent link="{parent}"/>'
                       f'<child link="{link}"/>{_origin(Tdh[:3, :3], Tdh[:3, 3])}<axis xyz="0 0 1"/>'
                       f"{limit}{dyn}{ext}</joint>")
            parent = link
        out.append(_empty(f"{a}_end_effector"))
        out.append(_fixed(f"{a}_end_effector_joint", parent, f"{a}_end_effector", np.eye(3), arm.end_effector))
    out.append("</robot>")
    return "\n".join(out) + "\n"
