"""Ports: a variable group of a unit's table declared as one typed signal (name, kind,
frame, unit, size), as Drake's vector ports or FMI 3.0's terminals.

A port is what the wiring connects (``uvmms_cosim.ports``); its scalar variables
(``vA_1_1`` ... ``vA_1_6``) are its serialisation in the FMI 2.0 modelDescription, whose
``VendorAnnotations`` carry the port declarations (``<Tool name="uvmms"><Ports>``, written
by ``port_annotations`` at build time, read back by ``orchestrator.ports``).

Kinds (the physical quantity; a connection needs the same kind on both ends):
  twist [omega; v], spatial_acceleration [omega_dot; a], wrench [n; f] (eq. 32),
  articulated_inertia (upper triangle of the 6x6 M_a, kg / kg.m / kg.m2 blocks),
  position (a point, m), attitude (unit quaternion w, x, y, z), euler_angles (ZYX, eq. 11),
  pose (eta = [x, y, z, roll, pitch, yaw], eq. 11),
  linear_velocity, linear_acceleration (3-vectors),
  joint_position, joint_velocity, joint_acceleration, joint_effort (joint vectors),
  thruster_force (one force per thruster along its axis), signal (anything else).
  A ``*_rate`` input (the time rate over the coming step) has the kind of its signal + "_rate".
Frames (both ends must agree): for a vector, the frame of its axes and reference point;
for a position, attitude or pose, the frame it locates (in the world).
  world (NED); body (the unit's own body frame: the vehicle's at O_0, a payload's);
  attachment (the frame A at which a body hangs on its parent: the vehicle's port k, an
  arm's base, a link's joint frame, a payload's grasp); link (a link's own frame);
  end_effector; thruster (each thruster's own axis); none (scalars and joint vectors: the
  joints' own coordinates).
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

KINDS = ("twist", "spatial_acceleration", "wrench", "articulated_inertia", "position", "attitude", "euler_angles",
         "pose", "linear_velocity", "linear_acceleration", "joint_position", "joint_velocity", "joint_acceleration",
         "joint_effort", "thruster_force", "signal")
FRAMES = ("world", "body", "attachment", "link", "end_effector", "thruster", "none")
TOOL = "uvmms"  # the VendorAnnotations tool name
FORMAT = "uvmms-ports/1"


@dataclass(frozen=True)
class PortDecl:
    """The kind and frame of a table group that is a port (its name, unit, size and
    scalar names are the group's)."""

    kind: str
    frame: str

    def __post_init__(self):
        base = self.kind[:-5] if self.kind.endswith("_rate") else self.kind
        if base not in KINDS:
            raise ValueError(f"port kind {self.kind!r}: expected one of {', '.join(KINDS)} (or one + '_rate')")
        if self.frame not in FRAMES:
            raise ValueError(f"port frame {self.frame!r}: expected one of {', '.join(FRAMES)}")


def port_annotations(table) -> ET.Element | None:
    """``<VendorAnnotations><Tool name="uvmms"><Ports format=...><Port .../>`` for the
    modelDescription: one Port per declared group, with its scalar variables in order;
    None when the table declares no port."""
    if not table.ports:
        return None
    va = ET.Element("VendorAnnotations")
    tool = ET.SubElement(va, "Tool", {"name": TOOL})
    pe = ET.SubElement(tool, "Ports", {"format": FORMAT})
    reals = table.reals()
    for group, decl in table.ports.items():
        vs = reals[table.groups[group]]
        if not vs:  # an empty group (e.g. a references unit with no signal to give) is no port
            continue
        units = [v.unit for v in vs]
        ET.SubElement(pe, "Port", {"name": group, "causality": vs[0].causality, "kind": decl.kind,
                                   "frame": decl.frame, "size": str(len(vs)),
                                   "unit": units[0] if len(set(units)) == 1 else " ".join(units),
                                   "variables": " ".join(v.name for v in vs)})
    return va
