"""``uvmms export RUN --format mcap|rosbag2``: a run folder as ROS 2 messages, for the
field's viewers (Foxglove, PlotJuggler, ``ros2 bag``; docs/viewers.md).

* ``messages``: which topics a run gives and each row as ROS 2 messages (standard types:
  geometry_msgs PoseStamped, TwistStamped, WrenchStamped; sensor_msgs JointState, Imu,
  FluidPressure; tf2_msgs TFMessage with the vehicle and every link from the forward
  kinematics);
* ``writers``: those messages into an MCAP file (``mcap``, ros2msg schemas, CDR) or a
  ROS 2 bag (``rosbags``' rosbag2 writer), CDR-serialised by ``rosbags``' typestore.
No ROS install is needed.
"""
from .writers import FORMATS, ExportError, export_run

__all__ = ["FORMATS", "ExportError", "export_run"]
