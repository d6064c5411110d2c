"""``uvmms import-urdf`` and ``uvmms export-urdf`` (docs/urdf.md).

    uvmms import-urdf ARM.urdf[.xacro] --base-link B --tip-link T [--name arm1]
                      [--position X Y Z] [--rpy R P Y] [--stop-stiffness K] [--xacro-arg NAME=VALUE ...]
                      [--package-dir DIR ...] [--out arm.yaml]
    uvmms export-urdf SYSTEM.yaml [--out system.urdf]

Exit codes: 0 written; 2 the input cannot be read (one line naming the file and the element).
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np


def add_import_arguments(p) -> None:
    p.add_argument("urdf", help="the arm's URDF (.urdf) or xacro (.xacro) file")
    p.add_argument("--base-link", required=True, help="the link mounted on the vehicle")
    p.add_argument("--tip-link", required=True, help="the last link; its origin becomes the end effector")
    p.add_argument("--name", default="arm1", help="the arm's name in the system file (default arm1)")
    p.add_argument("--position", nargs=3, type=float, default=[0.0, 0.0, 0.0], metavar=("X", "Y", "Z"),
                   help="where the base link sits in the vehicle frame O_0, m")
    p.add_argument("--rpy", nargs=3, type=float, default=[0.0, 0.0, 0.0], metavar=("R", "P", "Y"),
                   help="the base link's roll, pitch, yaw in the vehicle axes, rad")
    p.add_argument("--stop-stiffness", type=float, help="make the URDF's position limits stops of this stiffness "
                                                        "(N m/rad or N/m); without it they are comments")
    p.add_argument("--xacro-arg", action="append", default=[], metavar="NAME=VALUE", help="a xacro argument")
    p.add_argument("--package-dir", action="append", default=[], metavar="DIR",
                   help="a folder holding ROS packages, for package:// mesh names (repeatable)")
    p.add_argument("--out", help="write the arm block here (default: standard output)")


def _xacro_args(items) -> dict:
    out = {}
    for it in items:
        name, eq, value = it.partition("=")
        if not eq or not name:
            raise ValueError(f"--xacro-arg {it!r}: expected NAME=VALUE")
        out[name] = value
    return out


def run_import(a) -> int:
    from uvmms_physics import spatial
    from uvmms_physics.urdf import UrdfError, arm_block_yaml, arm_from_urdf
    try:
        args = _xacro_args(a.xacro_arg)
        if a.stop_stiffness is not None and not a.stop_stiffness > 0:
            raise ValueError(f"--stop-stiffness {a.stop_stiffness}: expected a positive number")
        mount = spatial.homogeneous(spatial.rot_from_rpy(*a.rpy), np.array(a.position))
        arm = arm_from_urdf(a.urdf, a.base_link, a.tip_link, args=args, mount=mount, stop_stiffness=a.stop_stiffness,
                            package_dirs=a.package_dir)
    except (UrdfError, ValueError) as exc:
        print(f"uvmms: {exc}", file=sys.stderr)
        return 2
    text = "manipulators:\n" + arm_block_yaml(arm, a.name, a.urdf, a.base_link, a.tip_link)
    for note in arm.notes:
        print(f"uvmms: note: {note}", file=sys.stderr)
    if a.out:
        Path(a.out).write_text(text)
        print(f"wrote {a.out}: arm '{a.name}', {len(arm.block['joints'])} joints")
    else:
        sys.stdout.write(text)
    return 0


def add_export_arguments(p) -> None:
    p.add_argument("system", help="the system file")
    p.add_argument("--out", help="the URDF file to write (default: <system name>.urdf)")


def run_export(a) -> int:
    import uvmms_physics as up
    from uvmms_physics.system_file import SystemFileError
    from uvmms_physics.urdf import system_to_urdf
    from uvmms_physics.urdf.export import shapes_of
    from uvmms_physics.yaml_file import read_yaml_file
    try:
        spec = up.load_system_file(a.system)
        raw = read_yaml_file(a.system, SystemFileError)
    except SystemFileError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    out = Path(a.out or f"{spec.name}.urdf")
    out.write_text(system_to_urdf(spec, shapes_of(raw)))
    print(f"wrote {out}: vehicle, {len(spec.arms)} arm(s), {spec.vehicle.thruster_matrix.shape[1]} thruster frame(s)")
    return 0
