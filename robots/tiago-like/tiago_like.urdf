<?xml version="1.0"?>
<!-- A TIAGo-like mobile manipulator, written by us (not PAL Robotics' description): a
     differential-drive base, a prismatic torso and a 7-joint arm. Every dimension and limit is
     ours. The torso and arm links have mesh collision shapes only (meshes/, made by
     meshes/make_meshes.py), as a real robot's URDF does; one link has a primitive. -->
<robot name="tiago-like">
  <link name="base_footprint"/>
  <!-- The platform's collision shape is the manifest's footprint. -->
  <link name="base_link"/>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/><child link="base_link"/>
  </joint>

  <link name="torso_fixed_link">
    <collision>
      <geometry><mesh filename="package://tiago-like/meshes/torso_fixed.stl"/></geometry>
    </collision>
  </link>
  <joint name="torso_fixed_joint" type="fixed">
    <parent link="base_link"/><child link="torso_fixed_link"/>
    <origin xyz="-0.062 0 0"/>
  </joint>

  <link name="torso_lift_link">
    <collision>
      <geometry><mesh filename="package://tiago-like/meshes/torso_lift.stl"/></geometry>
    </collision>
  </link>
  <joint name="torso_lift_joint" type="prismatic">
    <parent link="torso_fixed_link"/><child link="torso_lift_link"/>
    <origin xyz="0 0 0.85"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0.35" velocity="0.07" effort="2000"/>
  </joint>

  <link name="arm_1_link">
    <collision>
      <geometry><mesh filename="meshes/shoulder.dae"/></geometry>
    </collision>
  </link>
  <joint name="arm_1_joint" type="revolute">
    <parent link="torso_lift_link"/><child link="arm_1_link"/>
    <origin xyz="0.18 0 0.16"/><axis xyz="0 0 1"/>
    <limit lower="-2.7" upper="2.7" velocity="1.9" effort="40"/>
  </joint>

  <link name="arm_2_link"/>
  <joint name="arm_2_joint" type="revolute">
    <parent link="arm_1_link"/><child link="arm_2_link"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-1.9" upper="1.9" velocity="1.9" effort="40"/>
  </joint>

  <link name="arm_3_link">
    <collision>
      <origin xyz="0 0 0.02"/>
      <geometry><mesh filename="meshes/upper_arm.obj" scale="0.05 0.05 0.26"/></geometry>
    </collision>
  </link>
  <joint name="arm_3_joint" type="revolute">
    <parent link="arm_2_link"/><child link="arm_3_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.7" upper="2.7" velocity="2.2" effort="20"/>
  </joint>

  <link name="arm_4_link">
    <collision>
      <geometry><mesh filename="meshes/elbow.stl"/></geometry>
    </collision>
  </link>
  <joint name="arm_4_joint" type="revolute">
    <parent link="arm_3_link"/><child link="arm_4_link"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="2.4" velocity="2.2" effort="20"/>
  </joint>

  <link name="arm_5_link">
    <collision>
      <origin xyz="0 0 0.06"/>
      <geometry><mesh filename="meshes/forearm.dae"/></geometry>
    </collision>
  </link>
  <joint name="arm_5_joint" type="revolute">
    <parent link="arm_4_link"/><child link="arm_5_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" velocity="2.0" effort="5"/>
  </joint>

  <link name="arm_6_link">
    <collision>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>
  <joint name="arm_6_joint" type="revolute">
    <parent link="arm_5_link"/><child link="arm_6_link"/>
    <origin xyz="0 0 0.34"/><axis xyz="0 1 0"/>
    <limit lower="-1.4" upper="1.4" velocity="2.0" effort="5"/>
  </joint>

  <link name="arm_7_link">
    <collision>
      <origin xyz="0 0 0.02"/>
      <geometry><mesh filename="meshes/gripper.stl"/></geometry>
    </collision>
  </link>
  <joint name="arm_7_joint" type="revolute">
    <parent link="arm_6_link"/><child link="arm_7_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" velocity="2.0" effort="5"/>
  </joint>

  <link name="tool_link"/>
  <joint name="tool_joint" type="fixed">
    <parent link="arm_7_link"/><child link="tool_link"/>
    <origin xyz="0 0 0.17"/>
  </joint>
</robot>
