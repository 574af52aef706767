<?xml version="1.0"?>
<!-- A differential-drive base carrying a 6-joint arm with the UR5's published DH dimensions
     (d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823 m;
     alpha = pi/2, 0, 0, pi/2, -pi/2, 0), written by the nullspace project from those numbers.
     Each joint frame is the standard-DH frame i-1 (its z axis is joint i's axis); the fixed part
     of each DH transform, Tz(d) Tx(a) Rx(alpha), is the next joint's origin.
     The base (footprint 0.3 m, arm mounted 0.15 m ahead of the axle on a 0.4 m column) is ours. -->
<robot name="mobile_ur5">
  <link name="base_link">
    <collision><origin xyz="0 0 0.2"/><geometry><box size="0.6 0.5 0.4"/></geometry></collision>
  </link>
  <link name="ur5_base"/>
  <joint name="arm_mount" type="fixed">
    <parent link="base_link"/>
    <child link="ur5_base"/>
    <origin xyz="0.15 0 0.4" rpy="0 0 0"/>
  </joint>
  <link name="shoulder_link"/>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="ur5_base"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" velocity="3.141592654" effort="100"/>
  </joint>
  <link name="upper_arm_link">
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.089159" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" velocity="3.141592654" effort="100"/>
  </joint>
  <link name="forearm_link">
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" velocity="3.141592654" effort="100"/>
  </joint>
  <link name="wrist_1_link">
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" velocity="3.141592654" effort="100"/>
  </joint>
  <link name="wrist_2_link"/>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0 0.10915" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" velocity="3.141592654" effort="100"/>
  </joint>
  <link name="wrist_3_link"/>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="-1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" velocity="3.141592654" effort="100"/>
  </joint>
  <link name="tool0"/>
  <joint name="tool0_mount" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.0823" rpy="0 0 0"/>
  </joint>
</robot>
