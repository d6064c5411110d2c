"""The system file's URDF arm: ``manipulators[k].urdf`` (docs/urdf.md).

    manipulators:
      - name: alpha
        attachment: {position: [0.2, 0, 0.1], rpy: [0, 0, 0]}   # where the URDF's base link sits in O_0
        urdf: {file: alpha.urdf.xacro, base_link: base, tip_link: jaws, args: {...}, stop_stiffness: 50}

The entry becomes an ordinary arm (attachment, joints, end effector) before the rest of the
file is checked, so every check of the system file applies to the imported numbers too.
"""
from __future__ import annotations

from pathlib import Path

KEYS_REQUIRED = ("urdf",)
KEYS_OPTIONAL = ("name", "attachment")
URDF_REQUIRED = ("file", "base_link", "tip_link")
URDF_OPTIONAL = ("args", "stop_stiffness", "package_dirs")


def expand_urdf_arm(rd, obj: dict, path: str, source: str, fluid_density: float) -> dict | None:
    """The arm mapping (name, attachment, joints, end_effector) of a URDF arm entry, or None
    with the problems in ``rd`` (a system-file FieldReader)."""
    from .. import spatial
    from .read import UrdfError
    from .to_arm import arm_from_urdf

    m = rd.mapping(obj, path, KEYS_REQUIRED, KEYS_OPTIONAL)
    if m is None:
        return None
    u = rd.mapping(m.get("urdf"), f"{path}.urdf", URDF_REQUIRED, URDF_OPTIONAL)
    if u is None or any(k not in u for k in URDF_REQUIRED):
        return None
    for key in ("file", "base_link", "tip_link"):
        if not isinstance(u[key], str) or not u[key]:
            rd.bad(f"{path}.urdf.{key}", f"expected a non-empty string, got {u[key]!r}")
            return None
    args = u.get("args") or {}
    if not isinstance(args, dict):
        rd.bad(f"{path}.urdf.args", f"expected a mapping of xacro arguments, got {type(args).__name__}")
        return None
    dirs = u.get("package_dirs") or []
    if not isinstance(dirs, list) or not all(isinstance(d, str) for d in dirs):
        rd.bad(f"{path}.urdf.package_dirs", "expected a list of folder names")
        return None
    k_stop = None
    if "stop_stiffness" in u:
        k_stop = rd.number(u["stop_stiffness"], f"{path}.urdf.stop_stiffness", positive=True)
    att = m.get("attachment") or {}
    att = rd.mapping(att, f"{path}.attachment", (), ("position", "rpy")) or {}
    pos = rd.vector(att.get("position"), f"{path}.attachment.position", 3, default=[0, 0, 0])
    rpy = rd.vector(att.get("rpy"), f"{path}.attachment.rpy", 3, default=[0, 0, 0])
    src = Path(source)
    base = src.parent if src.name and not source.startswith("<") else Path(".")
    f = Path(u["file"])
    f = f if f.is_absolute() else base / f
    dirs = [str(d if Path(d).is_absolute() else base / d) for d in dirs]
    try:
        arm = arm_from_urdf(f, u["base_link"], u["tip_link"], args=args, stop_stiffness=k_stop, package_dirs=dirs,
                            mount=spatial.homogeneous(spatial.rot_from_rpy(*rpy), pos), fluid_density=fluid_density)
    except UrdfError as exc:
        rd.bad(f"{path}.urdf", str(exc))
        return None
    out = dict(arm.block)
    if "name" in m:
        out["name"] = m["name"]
    return out
