"""Robot descriptions in URDF: arms read from URDF/xacro into the system file's joint
convention (modified DH, eq. 19), and a whole system written back out as URDF.

    read.py     URDF or xacro file -> yourdfpy Robot, with one-line errors naming file and element
    chain.py    the serial chain from a base link to a tip link -> moving joints, merged bodies
    to_arm.py   chain -> a system-file arm (modified DH frames, bodies in those frames)
    export.py   SystemSpec -> URDF text (vehicle as floating base, arms, thrusters as frames)

The URDF packages (yourdfpy, xacro) are the ``urdf`` extra; everything else in the physics
package works without them.
"""
from .read import UrdfError  # noqa: F401
from .to_arm import arm_from_urdf, arm_block_yaml  # noqa: F401
from .export import system_to_urdf  # noqa: F401
