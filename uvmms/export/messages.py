"""A run's recorded rows as ROS 2 messages (the topic table and one row's messages).

Frames (frame_id): ``world_ned`` the world frame (NED, z down, as the run); ``world`` the
same origin with ROS's ENU axes (a static transform world -> world_ned, so z-up viewers
draw it upright); ``vehicle`` the vehicle frame at O_0 (forward, starboard, down);
``<arm>_attachment`` the arm's attachment frame A_k (the reaction wrench's frame);
``<arm>_link<l>`` link l (the frame of its joint l, modified DH); ``<arm>_end_effector``
(``r_ee`` in the last link, link axes). These are the link names of ``uvmms export-urdf``
(its link frames are these frames), so a viewer draws the exported URDF with this TF;
the tree is the URDF's: vehicle -> attachment -> link1 -> ... -> end effector.

Topics (message types from ROS 2 Humble, through ``rosbags``' typestore):
  /tf_static                 tf2_msgs/msg/TFMessage  world -> world_ned (once)
  /tf                        tf2_msgs/msg/TFMessage  world_ned -> vehicle -> every arm's frames
  /vehicle/pose              geometry_msgs/msg/PoseStamped   p, Q (from roll, pitch, yaw: ZYX) in world_ned
  /vehicle/twist             geometry_msgs/msg/TwistStamped  body twist [omega; v] in vehicle
  /vehicle/imu               sensor_msgs/msg/Imu   orientation and angular velocity of the true state
                             (linear acceleration not recorded: covariance[0] = -1, ROS's "not given");
                             a run with IMU sensors has /sensors/<imu>/imu instead (``sensors``)
  /vehicle/pressure          sensor_msgs/msg/FluidPressure   p_atm + rho g z of the true depth (Pa); a run
                             with depth sensors has /sensors/<depth>/pressure instead (``sensors``)
  /vehicle/thrust_wrench     geometry_msgs/msg/WrenchStamped  w_thr in vehicle (when recorded)
  /<arm>/joint_states        sensor_msgs/msg/JointState  q, qd, tau of the joints <arm>_joint<l> (the URDF's)
  /<arm>/wrench              geometry_msgs/msg/WrenchStamped  reaction w at A_k in A_k axes (when recorded)
Every field is float64 in these types: the values are the CSV's, bit for bit.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

P_ATM = 101325.0  # Pa, the surface pressure added to rho g z
WORLD, WORLD_NED, BASE = "world", "world_ned", "vehicle"
# world (ENU) -> world_ned: x_enu = y_ned, y_enu = x_ned, z_enu = -z_ned; (x, y, z, w)
ENU_TO_NED = (0.7071067811865476, 0.7071067811865476, 0.0, 0.0)


class MissingSignal(ValueError):
    pass


@dataclass
class Layout:
    """Column positions of what the messages need, found once from the CSV's names."""

    p: list
    rpy: list
    nu: list | None
    w_thr: list | None
    arms: list  # per arm: (name, q cols, qd cols or None, tau cols or None, w cols or None, joint names)
    true_imu: bool = True  # /vehicle/imu of the true state (False: the run's IMUs are exported, sensors.py)
    true_pressure: bool = True  # /vehicle/pressure of the true depth (False: the run's depth sensors)


def layout(columns: list[str], model) -> Layout:
    """The columns of ``columns`` the topics read; MissingSignal naming what a run lacks."""
    at = {c: i for i, c in enumerate(columns)}

    def cols(names, required=False):
        if all(n in at for n in names):
            return [at[n] for n in names]
        if required:
            missing = [n for n in names if n not in at]
            raise MissingSignal(f"signals.csv has no column {missing[0]!r} (an export needs the vehicle's "
                                "position and roll, pitch, yaw and every joint position)")
        return None

    arms = []
    for arm in model.spec.arms:
        L = range(1, len(arm.joints) + 1)
        arms.append((arm.name, cols([f"{arm.name}.q_{l}" for l in L], True), cols([f"{arm.name}.qd_{l}" for l in L]),
                     cols([f"{arm.name}.tau_{l}" for l in L]), cols([f"{arm.name}.w_{i}" for i in range(1, 7)]),
                     [f"{arm.name}_joint{l}" for l in L]))
    return Layout(p=cols([f"vehicle.p_{i}" for i in (1, 2, 3)], True),
                  rpy=cols(["vehicle.roll", "vehicle.pitch", "vehicle.yaw"], True),
                  nu=cols([f"vehicle.nu_{i}" for i in range(1, 7)]),
                  w_thr=cols([f"vehicle.w_thr_{i}" for i in range(1, 7)]), arms=arms)


def topics(lay: Layout) -> list[tuple[str, str]]:
    """(topic, message type) of every topic the run gives."""
    out = [("/tf_static", "tf2_msgs/msg/TFMessage"), ("/tf", "tf2_msgs/msg/TFMessage"),
           ("/vehicle/pose", "geometry_msgs/msg/PoseStamped")]
    if lay.true_pressure:
        out.append(("/vehicle/pressure", "sensor_msgs/msg/FluidPressure"))
    if lay.nu is not None:
        out += [("/vehicle/twist", "geometry_msgs/msg/TwistStamped")]
        if lay.true_imu:
            out.append(("/vehicle/imu", "sensor_msgs/msg/Imu"))
    if lay.w_thr is not None:
        out.append(("/vehicle/thrust_wrench", "geometry_msgs/msg/WrenchStamped"))
    for name, _, _, _, w, _ in lay.arms:
        out.append((f"/{name}/joint_states", "sensor_msgs/msg/JointState"))
        if w is not None:
            out.append((f"/{name}/wrench", "geometry_msgs/msg/WrenchStamped"))
    return out


def link_frames(model) -> list[tuple[str, str]]:
    """(frame, parent frame) of every body after the vehicle, in body order."""
    out = []
    for k, arm in enumerate(model.spec.arms):
        lo, hi = int(model.arm_lo[k]), int(model.arm_hi[k])
        for b in range(lo, hi):
            out.append((f"{arm.name}_link{b - lo + 1}", f"{arm.name}_attachment" if b == lo else
                        f"{arm.name}_link{b - lo}"))
    return out


class RowMessages:
    """Builds the messages of one row (``messages(row)`` -> [(topic, message)])."""

    def __init__(self, model, lay: Layout, typestore):
        import uvmms_physics as up

        self.model, self.lay, self.ts = model, lay, typestore
        self.data = up.create_data(model)
        self.frames = link_frames(model)
        self.rho, self.g = float(model.rho), float(model.gravity)
        T = typestore.types
        self.T = T

    # -- message pieces ----------------------------------------------------------------------
    def header(self, t, frame):
        T = self.T
        ns = int(round(t * 1e9))
        return T["std_msgs/msg/Header"](stamp=T["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9),
                                        frame_id=frame)

    def quat(self, R):
        from uvmms_physics import spatial

        w, x, y, z = spatial.rot_to_quat(R)
        return self.T["geometry_msgs/msg/Quaternion"](x=float(x), y=float(y), z=float(z), w=float(w))

    def vec(self, v):
        return self.T["geometry_msgs/msg/Vector3"](x=float(v[0]), y=float(v[1]), z=float(v[2]))

    def transform(self, t, parent, child, R, p):
        T = self.T
        return T["geometry_msgs/msg/TransformStamped"](
            header=self.header(t, parent), child_frame_id=child,
            transform=T["geometry_msgs/msg/Transform"](translation=self.vec(p), rotation=self.quat(R)))

    def wrench(self, t, frame, w):
        T = self.T
        return T["geometry_msgs/msg/WrenchStamped"](header=self.header(t, frame),
                                                    wrench=T["geometry_msgs/msg/Wrench"](force=self.vec(w[3:]),
                                                                                       torque=self.vec(w[:3])))

    def static_tf(self, t):
        T = self.T
        q = T["geometry_msgs/msg/Quaternion"](x=ENU_TO_NED[0], y=ENU_TO_NED[1], z=ENU_TO_NED[2], w=ENU_TO_NED[3])
        tf = T["geometry_msgs/msg/TransformStamped"](
            header=self.header(t, WORLD), child_frame_id=WORLD_NED,
            transform=T["geometry_msgs/msg/Transform"](translation=self.vec((0.0, 0.0, 0.0)), rotation=q))
        return T["tf2_msgs/msg/TFMessage"](transforms=[tf])

    # -- one row ---------------------------------------------------------------------------------
    def messages(self, row: np.ndarray) -> list[tuple[str, object]]:
        import uvmms_physics as up
        from uvmms_physics import spatial

        T, lay, m = self.T, self.lay, self.model
        t = float(row[0])
        p, rpy = row[lay.p], row[lay.rpy]
        q = np.concatenate([row[a[1]] for a in lay.arms]) if lay.arms else np.zeros(0)
        Q = spatial.quat_from_rpy(*rpy)
        kin = up.forward_kinematics(m, self.data, p, Q, np.zeros(6), q, np.zeros(m.nq))
        R, P = kin.R, kin.p
        tfs = [self.transform(t, WORLD_NED, BASE, R[0], P[0])]
        for k, (name, *_rest) in enumerate(lay.arms):  # A_k, fixed on the vehicle
            tfs.append(self.transform(t, BASE, f"{name}_attachment", m.oTA[k, :3, :3], m.oTA[k, :3, 3]))
        for b, (frame, parent) in enumerate(self.frames, start=1):
            if parent.endswith("_attachment"):  # link 1 in A_k: (oTA)^-1 times the link in the vehicle frame
                k = int(m.arm_of[b])
                RA, pA = m.oTA[k, :3, :3], m.oTA[k, :3, 3]
                Rv, pv = R[0].T @ R[b], R[0].T @ (P[b] - P[0])
                tfs.append(self.transform(t, parent, frame, RA.T @ Rv, RA.T @ (pv - pA)))
            else:
                pb = int(m.parent[b])
                tfs.append(self.transform(t, parent, frame, R[pb].T @ R[b], R[pb].T @ (P[b] - P[pb])))
        for k, (name, *_rest) in enumerate(lay.arms):
            last = int(m.arm_hi[k]) - 1
            tfs.append(self.transform(t, f"{name}_link{last - int(m.arm_lo[k]) + 1}", f"{name}_end_effector",
                                      np.eye(3), m.r_ee[k]))
        pose = T["geometry_msgs/msg/Pose"](position=T["geometry_msgs/msg/Point"](x=float(p[0]), y=float(p[1]),
                                                                               z=float(p[2])), orientation=self.quat(R[0]))
        out = [("/tf", T["tf2_msgs/msg/TFMessage"](transforms=tfs)),
               ("/vehicle/pose", T["geometry_msgs/msg/PoseStamped"](header=self.header(t, WORLD_NED), pose=pose))]
        if lay.true_pressure:
            out.append(("/vehicle/pressure", T["sensor_msgs/msg/FluidPressure"](
                header=self.header(t, BASE), fluid_pressure=P_ATM + self.rho * self.g * float(p[2]), variance=0.0)))
        if lay.nu is not None:
            nu = row[lay.nu]
            out.append(("/vehicle/twist", T["geometry_msgs/msg/TwistStamped"](
                header=self.header(t, BASE), twist=T["geometry_msgs/msg/Twist"](linear=self.vec(nu[3:]),
                                                                               angular=self.vec(nu[:3])))))
            not_given = np.zeros(9)
            not_given[0] = -1.0
            if lay.true_imu:
                out.append(("/vehicle/imu", T["sensor_msgs/msg/Imu"](
                    header=self.header(t, BASE), orientation=self.quat(R[0]), orientation_covariance=np.zeros(9),
                    angular_velocity=self.vec(nu[:3]), angular_velocity_covariance=np.zeros(9),
                    linear_acceleration=self.vec((0.0, 0.0, 0.0)), linear_acceleration_covariance=not_given)))
        if lay.w_thr is not None:
            out.append(("/vehicle/thrust_wrench", self.wrench(t, BASE, row[lay.w_thr])))
        for name, qc, qdc, tauc, wc, joints in lay.arms:
            empty = np.zeros(0)
            out.append((f"/{name}/joint_states", T["sensor_msgs/msg/JointState"](
                header=self.header(t, BASE), name=list(joints), position=row[qc].astype(float),
                velocity=row[qdc].astype(float) if qdc else empty, effort=row[tauc].astype(float) if tauc else empty)))
            if wc is not None:
                out.append((f"/{name}/wrench", self.wrench(t, f"{name}_attachment", row[wc])))
        return out
