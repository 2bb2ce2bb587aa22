<?xml version="1.0"?>
<!-- Test robot with every URDF joint type, mimic joints (one whose master is off the
     base→tool chain, one prismatic following a revolute), fixed joints, tilted axes,
     every geometry kind and both named and inline materials. Written for vgrasp's
     tests (tests/robot); FK is compared with KDL. Lengths in metres, as URDF has it. -->
<robot name="every_joint_type">
  <material name="blue"><color rgba="0 0 1 1"/></material>

  <link name="base">
    <inertial>
      <origin xyz="0.01 0 0.02" rpy="0 0 0.3"/>
      <mass value="2.5"/>
      <inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.02" iyz="0" izz="0.03"/>
    </inertial>
    <visual name="body">
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.2 0.1 0.05"/></geometry>
      <material name="blue"/>
    </visual>
    <collision>
      <geometry><cylinder radius="0.05" length="0.1"/></geometry>
    </collision>
  </link>
  <link name="l1">
    <visual>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="red"><color rgba="1 0 0 1"/></material>
    </visual>
  </link>
  <link name="l2">
    <visual><geometry><mesh filename="package://every_joint_type/meshes/l2.stl" scale="0.001 0.001 0.001"/></geometry></visual>
  </link>
  <link name="l3">
    <visual><geometry><mesh filename="meshes/l3.stl"/></geometry></visual>
  </link>
  <link name="l4"/>
  <link name="l5"/>
  <link name="l6"/>
  <link name="tool"/>
  <link name="side"/>
  <link name="side_follower"/>
  <link name="drifter"/>
  <link name="slider"/>
  <link name="camera_optical_frame"/>

  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="1.5"/>
  </joint>
  <joint name="j2" type="continuous">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.05 0 0.2" rpy="0 1.2 0"/>
    <axis xyz="0.6 0 0.8"/>
  </joint>
  <joint name="j3" type="prismatic">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0 0.1 0" rpy="-0.4 0 0.7"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.05" upper="0.15" effort="100" velocity="0.2"/>
  </joint>
  <joint name="j4" type="fixed">
    <parent link="l3"/><child link="l4"/>
    <origin xyz="0.03 0.02 0.01" rpy="0.3 -0.2 0.1"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="l4"/><child link="l5"/>
    <origin xyz="0.12 0 0" rpy="0 0 -0.5"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="5" velocity="2"/>
    <mimic joint="j1" multiplier="-0.5" offset="0.1"/>
  </joint>
  <joint name="j6" type="revolute">
    <parent link="l5"/><child link="l6"/>
    <origin xyz="0 0.08 0.02" rpy="0.7 0 0"/>
    <axis xyz="0 0.6 -0.8"/>
    <limit lower="-3" upper="3" effort="5" velocity="2"/>
    <mimic joint="side_joint" multiplier="2" offset="-0.2"/>
  </joint>
  <joint name="j7" type="prismatic">
    <parent link="l6"/><child link="tool"/>
    <origin xyz="0 0 0.05" rpy="0 -0.3 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2" upper="0.2" effort="50" velocity="0.1"/>
    <mimic joint="j1" multiplier="0.05" offset="0.01"/>
  </joint>
  <joint name="camera_joint" type="fixed">
    <parent link="tool"/><child link="camera_optical_frame"/>
    <origin xyz="0 0.02 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
  <joint name="side_joint" type="revolute">
    <parent link="base"/><child link="side"/>
    <origin xyz="0 -0.2 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="5" velocity="1"/>
  </joint>
  <joint name="side_follower_joint" type="revolute">
    <parent link="side"/><child link="side_follower"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="5" velocity="1"/>
    <mimic joint="j2"/>
  </joint>
  <joint name="drifter_joint" type="floating">
    <parent link="base"/><child link="drifter"/>
  </joint>
  <joint name="slider_joint" type="planar">
    <parent link="base"/><child link="slider"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
