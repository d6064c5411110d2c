"""A URDF chain as a system-file arm: modified DH frames (eq. 19), bodies in those frames.

URDF places joint i by an arbitrary <origin> (xyz, rpy) in its parent link's frame and moves
it about (or along) an arbitrary <axis>. The system file's joints are Craig's modified DH
transforms Rx(alpha) Tx(a) Rz(theta) Tz(d), the joint axis being z of the link frame. Any
serial chain can be written so once the link frames are chosen as DH frames (Craig,
Introduction to Robotics, 3rd ed., section 3.4): z_l on joint axis l, x_l along the common
normal from axis l to axis l+1, the origin at that normal's foot on axis l. The attachment
frame A (position and rpy, free on the vehicle) is frame 1 at q = 0, so joint 1 has
alpha = a = theta = d = 0. Each URDF link's inertial and collision geometry is then
transformed from the URDF link frame into its DH frame, a constant transform since both are
fixed to the same link. Nothing is approximated: the forward kinematics of the result
equals the URDF's (checked at random joint positions before returning, to 1e-9 m / rad).

Where the URDF already is in that form (axis z, an <origin> of the DH form, no fixed joints
between moving ones: what ``uvmms export-urdf`` writes), its numbers are taken as they are.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import spatial
from .chain import Chain, serial_chain
from .read import NO_LIMIT, UrdfError, load_robot, raw_extras
from .shape_geometry import mesh_context, shape_mapping

EPS = 1e-10  # m: below this two axes intersect
# rad: axes closer than this to parallel are taken as parallel. URDFs round their angles
# (3.14159 for pi leaves two "parallel" axes 2.7e-6 rad apart, whose exact common normal
# then lies kilometres away); the import says so, with the bound on the position error.
PARALLEL_TOL = 1e-5
DEFAULT_SMOOTHING_VELOCITY = 0.01  # rad/s or m/s: v_s for URDF <dynamics friction> (URDF has none)


@dataclass
class ImportedArm:
    """An arm read from URDF: ``block`` the system-file arm mapping (without ``name``), with
    the attachment composed from ``mount`` (pose of the URDF base link in O_0) and the chain;
    ``sources`` per joint index a list of (key, URDF element) for the comments; ``notes`` the
    messages for the user (merged links, shapes chosen, defaults)."""

    block: dict
    sources: list
    notes: list
    base_mass: float  # kg rigidly attached to the base link (belongs to the vehicle body)


def _rot_angle(R) -> float:
    return math.acos(max(-1.0, min(1.0, (np.trace(R) - 1.0) / 2.0)))


def _perp(v, z):
    """v made perpendicular to unit z, normalised; None if v is (nearly) along z."""
    w = v - (v @ z) * z
    n = np.linalg.norm(w)
    return None if n < 1e-9 else w / n


def _any_perp(z, hint):
    for v in (hint, np.array([1.0, 0, 0]), np.array([0, 1.0, 0])):
        w = _perp(np.asarray(v, dtype=float), z)
        if w is not None:
            return w
    raise AssertionError("no perpendicular")  # unreachable for a unit z


def _common_normal(p1, z1, p2, z2, o1_hint):
    """(foot on line 1, foot on line 2, unit x from 1 to 2 or None) of two lines; axes
    within PARALLEL_TOL of parallel are taken as parallel (the normal through the hint)."""
    c = np.cross(z1, z2)
    if np.linalg.norm(c) > PARALLEL_TOL:
        d = p2 - p1
        # minimise |p1 + t1 z1 - p2 - t2 z2|
        A = np.array([[z1 @ z1, -(z1 @ z2)], [z1 @ z2, -(z2 @ z2)]])
        t1, t2 = np.linalg.solve(A, np.array([d @ z1, d @ z2]))
        f1, f2 = p1 + t1 * z1, p2 + t2 * z2
        dist = np.linalg.norm(f2 - f1)
        x = (f2 - f1) / dist if dist > EPS else c / np.linalg.norm(c)
        return f1, f2, x
    # parallel: the normal through the hint point on line 1
    f1 = p1 + ((o1_hint - p1) @ z1) * z1
    f2 = p2 + ((f1 - p2) @ z2) * z2
    w = _perp(f2 - f1, z1) if np.linalg.norm(f2 - f1) > EPS else None
    return f1, f2, w


def _frame(o, x, z):
    T = np.eye(4)
    T[:3, 0], T[:3, 2], T[:3, 1] = x, z, np.cross(z, x)
    T[:3, 3] = o
    return T


def _dh_of(Fp, Fc):
    """(alpha, a, theta, d) with Fc = Fp dh_modified(alpha, a, theta, d) (both DH frames)."""
    T = np.linalg.inv(Fp) @ Fc
    z = T[:3, 2]
    alpha = math.atan2(-z[1], z[2])
    # Rx(alpha)^T T: a pure Tx(a) Rz(theta) Tz(d)
    Rx = spatial.rot_x(alpha)
    R = Rx.T @ T[:3, :3]
    p = Rx.T @ T[:3, 3]
    theta = math.atan2(R[1, 0], R[0, 0])
    a, d = float(p[0]), float(p[2])
    return alpha, a, theta, d


def _dh_form(T):
    """(alpha, a, theta, d) if the 4x4 T is exactly a modified DH transform, else None."""
    alpha, a, theta, d = _dh_of(np.eye(4), T)
    if np.max(np.abs(spatial.dh_modified(alpha, a, theta, d) - T)) < 1e-12:
        return alpha, a, theta, d
    return None


def _clean(x: float) -> float:
    return 0.0 if abs(x) < 1e-15 else float(x)


def _body_block(body, X, source, link_el, notes, fluid_density):
    """The system-file body mapping of a merged chain body, moved into its DH frame by X
    (pose of the body's frame in the DH frame)."""
    R, p = X[:3, :3], X[:3, 3]
    com = R @ body.com + p
    I = R @ body.inertia @ R.T
    out = {"mass": body.mass, "inertia": [[_clean(v) for v in row] for row in 0.5 * (I + I.T)],
           "center_of_gravity": [_clean(v) for v in com]}
    extra = body.extras.get("body")
    if extra:  # written by uvmms export-urdf: the body's fluid data as it was
        out.update(extra)
        return out
    shapes = []
    for geom, Tg, el in body.collisions:
        sh = shape_mapping(geom, X @ Tg, el, notes)
        if sh is not None:
            shapes.append((sh.pop("_volume"), sh, el))
    if not shapes:
        out["volume"] = 0.0
        notes.append(f"{link_el}: no collision geometry: the link displaces no water (volume 0)")
    else:
        shapes.sort(key=lambda s: -s[0])
        out["shape"] = shapes[0][1]
        if len(shapes) > 1:
            notes.append(f"{link_el}: {len(shapes)} collision geometries; the largest ({shapes[0][2]}) is the "
                         f"link's shape for buoyancy and hydrodynamics, the others ({', '.join(s[2] for s in shapes[1:])}) "
                         "are left out")
    return out


def convert_chain(chain: Chain, source: str, mount=None, stop_stiffness=None, fluid_density=1000.0) -> ImportedArm:
    """The system-file arm of a chain; ``mount`` the 4x4 pose of the URDF base link in O_0."""
    mount = np.eye(4) if mount is None else np.asarray(mount, dtype=float)
    notes = list(chain.notes)
    J = chain.joints
    n = len(J)
    # the joint frames and axes in base-link coordinates, q = 0
    Tj, cum = [], np.eye(4)
    for cj in J:
        cum = cum @ cj.T_fixed @ cj.T_origin
        Tj.append(cum.copy())
    T_tip = cum @ chain.T_tip
    fast = (all(np.allclose(cj.axis, [0, 0, 1], rtol=0, atol=1e-15) for cj in J)
            and all(np.array_equal(cj.T_fixed, np.eye(4)) for cj in J[1:])
            and all(_dh_form(cj.T_origin) is not None for cj in J))
    snap_tol = 0.0  # m, the position error bound of axes made parallel (none: exact)
    if fast:  # already modified DH in its own frames (e.g. written by export-urdf)
        F = Tj
        dh = [_dh_form(cj.T_origin) for cj in J]
        A = J[0].T_fixed
    else:
        z = [T[:3, :3] @ cj.axis for T, cj in zip(Tj, J)]
        pts = [T[:3, 3] for T in Tj]
        o, x = [None] * n, [None] * n
        foot_prev = pts[0]
        for l in range(n):
            if l < n - 1:
                f1, f2, xl = _common_normal(pts[l], z[l], pts[l + 1], z[l + 1], foot_prev)
                if xl is None:  # collinear axes: keep the previous x (or the joint frame's)
                    hint = x[l - 1] if l else Tj[l][:3, 0]
                    xl = _any_perp(z[l], hint)
                o[l], x[l] = f1, xl
                foot_prev = f2
            else:
                o[l] = foot_prev if n > 1 else pts[0]
                hint = x[l - 1] if l else Tj[l][:3, 0]
                x[l] = _any_perp(z[l], hint)
        F = [_frame(o[l], x[l], z[l]) for l in range(n)]
        A = F[0]
        dh = [(0.0, 0.0, 0.0, 0.0)] + [_dh_of(F[l - 1], F[l]) for l in range(1, n)]
        # the frames the model will use: rebuilt from the DH numbers (equal to F unless
        # nearly parallel axes were made parallel)
        for l in range(1, n):
            F[l] = F[l - 1] @ spatial.dh_modified(*dh[l])
        snapped = [float(np.arcsin(min(1.0, np.linalg.norm(np.cross(z[l], z[l + 1])))))
                   for l in range(n - 1) if 1e-12 < np.linalg.norm(np.cross(z[l], z[l + 1])) <= PARALLEL_TOL]
        if snapped:
            reach = sum(np.linalg.norm(pts[l + 1] - pts[l]) for l in range(n - 1)) + np.linalg.norm(T_tip[:3, 3] - pts[-1])
            snap_tol = 2.0 * sum(snapped) * max(reach, 1.0)
            notes.append(f"{len(snapped)} pair(s) of joint axes within {max(snapped):.2g} rad of parallel were taken as "
                         f"parallel (rounded angles in the URDF); positions move by at most {snap_tol:.2g} m")
        notes.append("the URDF's joint frames are not modified DH: link frames were moved to DH frames "
                     "(inertials and shapes transformed with them)")
    # A in O_0
    TA = mount @ A
    att_rpy = spatial.rpy_from_rot(TA[:3, :3])
    joints, sources = [], []
    for l, cj in enumerate(J):
        X = np.linalg.inv(F[l]) @ Tj[l]  # the URDF link (joint) frame in DH frame l
        link_el = f"link '{cj.body.links[0]}'"
        alpha, a, theta, d = dh[l]
        jb = {"type": cj.type, "dh": {"alpha": _clean(alpha), "a": _clean(a), "theta": _clean(theta), "d": _clean(d)}}
        src = [("joint", f"<joint name='{cj.name}' type='{cj.urdf_type}'> <origin>, <axis>")]
        lim = cj.limit
        if lim is not None and lim.effort is not None and 0 < float(lim.effort) < NO_LIMIT:
            jb["effort_limit"] = float(lim.effort)
            src.append(("effort_limit", f"<joint name='{cj.name}'> <limit effort>"))
        if cj.urdf_type != "continuous" and lim is not None and lim.lower is not None and lim.upper is not None \
                and float(lim.upper) > float(lim.lower) and max(abs(float(lim.lower)), abs(float(lim.upper))) < NO_LIMIT:
            if stop_stiffness is not None:
                jb["limits"] = {"lower": float(lim.lower), "upper": float(lim.upper), "stiffness": float(stop_stiffness)}
                src.append(("limits", f"<joint name='{cj.name}'> <limit lower upper>; stiffness given on import"))
            else:
                src.append(("limits", f"<joint name='{cj.name}'> <limit lower={float(lim.lower):g} "
                                      f"upper={float(lim.upper):g}> not made stops (no stop stiffness given)"))
        if lim is not None and lim.velocity is not None and float(lim.velocity) < NO_LIMIT:
            src.append(("velocity", f"<limit velocity={float(lim.velocity):g}> (not modelled)"))
        dyn = cj.dynamics
        fr = {}
        if dyn is not None and dyn.damping:
            fr["viscous"] = float(dyn.damping)
        if dyn is not None and dyn.friction:
            fr["coulomb"] = float(dyn.friction)
            fr["smoothing_velocity"] = DEFAULT_SMOOTHING_VELOCITY
        if fr:
            jb["friction"] = fr
            src.append(("friction", f"<joint name='{cj.name}'> <dynamics damping friction>"
                        + (f"; smoothing velocity {DEFAULT_SMOOTHING_VELOCITY} (URDF has none)" if "coulomb" in fr else "")))
        ext = cj.extras.get("joint")
        if ext:
            jb.update(ext)
        jb["link"] = _body_block(cj.body, X, source, link_el, notes, fluid_density)
        src.append(("link", f"{link_el}" + (f" with {', '.join(repr(s) for s in cj.body.links[1:])} merged"
                                            if len(cj.body.links) > 1 else "") + ": <inertial>, <collision>"))
        joints.append(jb)
        sources.append(src)
    ee = np.linalg.inv(F[-1]) @ T_tip
    block = {"attachment": {"position": [_clean(v) for v in TA[:3, 3]], "rpy": [_clean(v) for v in att_rpy]},
             "joints": joints, "end_effector": [_clean(v) for v in ee[:3, 3]]}
    _check_kinematics(chain, block, F, Tj, mount, source, 1e-9 + snap_tol)
    return ImportedArm(block=block, sources=sources, notes=notes, base_mass=chain.base_body.mass)


def _check_kinematics(chain, block, F, Tj, mount, source, tol):
    """The DH arm's frames equal the URDF's moving frames times their constant offsets, at
    random joint positions (a guard on the conversion: 1e-9 m and rad)."""
    rng = np.random.default_rng(0)
    J = chain.joints
    TA = spatial.homogeneous(spatial.rot_from_rpy(*block["attachment"]["rpy"]), np.array(block["attachment"]["position"]))
    offsets = [np.linalg.inv(F[l]) @ Tj[l] for l in range(len(J))]
    for _ in range(5):
        q = rng.uniform(-2, 2, len(J))
        ours, urdf = TA.copy(), mount.copy()
        for l, (cj, jb) in enumerate(zip(J, block["joints"])):
            dh = jb["dh"]
            th, d = dh["theta"], dh["d"]
            if cj.type == "revolute":
                th += q[l]
            else:
                d += q[l]
            ours = ours @ spatial.dh_modified(dh["alpha"], dh["a"], th, d)
            move = np.eye(4)
            if cj.type == "revolute":
                move[:3, :3] = _axis_angle(cj.axis, q[l])
            else:
                move[:3, 3] = cj.axis * q[l]
            urdf = urdf @ cj.T_fixed @ cj.T_origin @ move
            err = np.max(np.abs(ours @ offsets[l] - urdf))
            if err > tol:
                raise UrdfError(source, f"joint '{cj.name}'", f"internal error: DH conversion off by {err:.3g}")


def _axis_angle(u, angle):
    u = np.asarray(u, dtype=float)
    K = spatial.skew(u)
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * (K @ K)


def arm_from_urdf(path, base_link: str, tip_link: str, *, args=None, mount=None, stop_stiffness=None,
                  package_dirs=(), fluid_density=1000.0) -> ImportedArm:
    """Read ``path`` (URDF or xacro), walk base_link -> tip_link, return the arm."""
    path = Path(path)
    robot, text = load_robot(path, args)
    extras = raw_extras(text, str(path))
    chain = serial_chain(robot, base_link, tip_link, str(path))
    for cj in chain.joints:
        cj.extras = extras.get(("joint", cj.name), {})
        cj.body.extras = extras.get(("link", cj.body.links[0]), {})
    with mesh_context(path.parent, package_dirs, str(path)):
        return convert_chain(chain, str(path), mount=mount, stop_stiffness=stop_stiffness, fluid_density=fluid_density)


def _fmt(v) -> str:
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, list):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {_fmt(x)}" for k, x in v.items()) + "}"
    return str(v) if not isinstance(v, str) else v


def arm_block_yaml(arm: ImportedArm, name: str, urdf_source: str, base_link: str, tip_link: str) -> str:
    """The arm as a system-file ``manipulators`` entry (YAML text), each number's URDF
    element named in a comment."""
    b = arm.block
    lines = [f"  # imported by 'uvmms import-urdf' from {urdf_source} (base link '{base_link}', tip link '{tip_link}')"]
    for note in arm.notes:
        lines.append(f"  # note: {note}")
    if arm.base_mass:
        lines.append(f"  # note: {arm.base_mass:.6g} kg is rigidly attached to the base link: add it to the vehicle body")
    lines += [f"  - name: {name}",
              f"    attachment: {_fmt(b['attachment'])}   # the base link's mount composed with joint 1's frame",
              "    joints:"]
    for jb, src in zip(b["joints"], arm.sources):
        srcd = dict(src)
        lines.append(f"      - type: {jb['type']}   # {srcd['joint']}")
        lines.append(f"        dh: {_fmt(jb['dh'])}")
        for key in ("effort_limit", "limits", "friction", "armature"):
            if key in jb:
                lines.append(f"        {key}: {_fmt(jb[key])}" + (f"   # {srcd[key]}" if key in srcd else ""))
        for key in ("limits", "velocity"):
            if key in srcd and key not in jb:
                lines.append(f"        # {srcd[key]}")
        lines.append(f"        link:   # {srcd['link']}")
        for k, v in jb["link"].items():
            lines.append(f"          {k}: {_fmt(v)}")
    lines.append(f"    end_effector: {_fmt(b['end_effector'])}   # origin of link '{tip_link}'")
    return "\n".join(lines) + "\n"
