<?xml version="1.0"?>
<!--
  An Alpha 5-class electric arm (four revolute joints E, D, C, B and a jaw), written for
  uvmms (MIT, this repository) as a URDF with xacro arguments.

  Kinematics [RR]: the joint origins, axes and housing cylinders of Reach Robotics'
  published description, ROS2/reach_alpha_description/urdf/alpha_5.urdf.xacro (and
  end_effectors/standard_jaws.urdf.xacro) in github.com/Reach-Robotics/reach_robotics_sdk,
  commit 935ba1e10fb556174b28024b930f8b8e2a786b70 (2026-04-29). Only those dimensions are
  taken; that file itself is not redistributed here (its licence limits it to use with
  Reach Robotics products), and it carries no <inertial> elements at all.
  Masses [RA]: the module masses of systems/bluerov2_heavy.yaml's Alpha 5-class arm
  (base-to-shoulder 0.194 kg, upper arm 0.429 kg, forearm 0.115 kg, wrist and jaws 0.333 kg).
  Inertias [A]: uniform solid cylinders (m r^2 / 2 about the axis, m (3 r^2 + L^2) / 12
  across) of the main housing of each link, at the housing's centre; the jaw fingers 0.020 kg
  each as uniform boxes [A]. These are assumptions, not vendor data.
  The jaw fingers are revolute joints (mimic) off the chain: uvmms import-urdf locks them.
  Angles are written exactly (${pi}, ${2 * pi / 3}); the vendor file rounds them (3.14159,
  2.09439), which leaves its elbow and shoulder axes 2.7e-6 rad off parallel (the importer
  then takes them as parallel and says so, docs/urdf.md).
-->
<robot name="alpha5_class" xmlns:xacro="http://ros.org/wiki/xacro">
  <xacro:arg name="prefix" default="alpha_"/>
  <xacro:property name="p" value="$(arg prefix)"/>
  <xacro:property name="r" value="0.020"/>

  <xacro:macro name="housing" params="name mass length xyz rpy">
    <link name="${p}${name}">
      <inertial>
        <origin xyz="${xyz}" rpy="${rpy}"/>
        <mass value="${mass}"/>
        <inertia ixx="${mass * (3 * r * r + length * length) / 12}" ixy="0" ixz="0"
                 iyy="${mass * (3 * r * r + length * length) / 12}" iyz="0" izz="${mass * r * r / 2}"/>
      </inertial>
      <collision>
        <origin xyz="${xyz}" rpy="${rpy}"/>
        <geometry><cylinder radius="${r}" length="${length}"/></geometry>
      </collision>
    </link>
  </xacro:macro>

  <xacro:macro name="finger" params="name xyz y">
    <link name="${p}${name}">
      <inertial>
        <origin xyz="0 ${y} 0.045"/>
        <mass value="0.020"/>
        <inertia ixx="${0.020 * (0.03 * 0.03 + 0.09 * 0.09) / 12}" ixy="0" ixz="0"
                 iyy="${0.020 * (0.012 * 0.012 + 0.09 * 0.09) / 12}" iyz="0" izz="${0.020 * (0.012 * 0.012 + 0.03 * 0.03) / 12}"/>
      </inertial>
      <collision>
        <origin xyz="0 ${y} 0.045"/>
        <geometry><box size="0.012 0.03 0.09"/></geometry>
      </collision>
    </link>
  </xacro:macro>

  <!-- the base module (M3 inline, 0.150 m behind the mount) belongs to the vehicle body -->
  <link name="${p}base_link"/>
  <xacro:housing name="m2_1_1_link" mass="0.194" length="0.066" xyz="0 0 0" rpy="0 0 0"/>
  <joint name="${p}axis_e" type="revolute">
    <parent link="${p}base_link"/><child link="${p}m2_1_1_link"/>
    <origin xyz="0 0 0.014" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit effort="9.0" lower="0.0" upper="6.3" velocity="0.5"/>
  </joint>
  <xacro:housing name="m2_joint_link" mass="0.429" length="0.145" xyz="-0.02 0 -0.0725" rpy="0 0 0"/>
  <joint name="${p}axis_d" type="revolute">
    <parent link="${p}m2_1_1_link"/><child link="${p}m2_joint_link"/>
    <origin xyz="-0.02 0 0.033" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit effort="9.0" lower="0.0" upper="3.8" velocity="0.5"/>
  </joint>
  <xacro:housing name="m2_1_2_link" mass="0.115" length="0.033" xyz="0.02 0 0.0165" rpy="0 0 0"/>
  <joint name="${p}axis_c" type="revolute">
    <parent link="${p}m2_joint_link"/><child link="${p}m2_1_2_link"/>
    <origin xyz="-0.04 0 -0.1453" rpy="0 0 ${pi}"/><axis xyz="0 1 0"/>
    <limit effort="9.0" lower="0.0" upper="3.5" velocity="0.5"/>
  </joint>
  <xacro:housing name="m1_link" mass="0.293" length="0.10975" xyz="0 0 0.054875" rpy="0 0 0"/>
  <joint name="${p}axis_b" type="revolute">
    <parent link="${p}m2_1_2_link"/><child link="${p}m1_link"/>
    <origin xyz="0.02 0 0.033" rpy="0 0 ${2 * pi / 3}"/><axis xyz="0 0 -1"/>
    <limit effort="9.0" lower="0.0" upper="6.2" velocity="0.5"/>
  </joint>
  <link name="${p}jaws_base_link"/>
  <joint name="${p}jaws_joint" type="fixed">
    <parent link="${p}m1_link"/><child link="${p}jaws_base_link"/>
    <origin xyz="0 0 0.09975" rpy="0 0 0"/>
  </joint>
  <xacro:finger name="finger_130" xyz="0 0.0155 0.0069" y="-0.008"/>
  <joint name="${p}finger_130_joint" type="revolute">
    <parent link="${p}jaws_base_link"/><child link="${p}finger_130"/>
    <origin xyz="0 0.0155 0.0069" rpy="0 0 0"/><axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.5" effort="10" velocity="10"/>
  </joint>
  <xacro:finger name="finger_139" xyz="0 -0.0155 0.0069" y="0.008"/>
  <joint name="${p}finger_139_joint" type="revolute">
    <parent link="${p}jaws_base_link"/><child link="${p}finger_139"/>
    <origin xyz="0 -0.0155 0.0069" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.5" effort="10" velocity="10"/>
  </joint>
  <!-- the jaw tip: the end effector -->
  <link name="${p}jaw_tip"/>
  <joint name="${p}jaw_tip_joint" type="fixed">
    <parent link="${p}jaws_base_link"/><child link="${p}jaw_tip"/>
    <origin xyz="0 0 0.09" rpy="0 0 0"/>
  </joint>
</robot>
