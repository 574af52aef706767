<?xml version="1.0"?>
<!-- An omnidirectional base carrying a 7-joint arm with the Franka Panda's published kinematic
     parameters (modified DH: a = 0, 0, 0, 0.0825, -0.0825, 0, 0.088; d = 0.333, 0, 0.316, 0,
     0.384, 0, 0; alpha = 0, -pi/2, pi/2, pi/2, -pi/2, pi/2, pi/2; flange 0.107 m) and its
     published joint position and velocity limits, written by the nullspace project from those
     numbers. Joint i's origin is Rx(alpha_i) Tx(a_i) Tz(d_i) in the previous joint's frame.
     The base (footprint 0.35 m, arm on a 0.35 m deck) is ours. -->
<robot name="omni_panda">
  <link name="base_link">
    <collision><origin xyz="0 0 0.175"/><geometry><cylinder radius="0.35" length="0.35"/></geometry></collision>
  </link>
  <link name="panda_link0"/>
  <joint name="arm_mount" type="fixed">
    <parent link="base_link"/>
    <child link="panda_link0"/>
    <origin xyz="0 0 0.35" rpy="0 0 0"/>
  </joint>
  <link name="panda_link1"/>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 -0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="100"/>
  </joint>
  <link name="panda_link2">
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.07"/></geometry></collision>
  </link>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.175" effort="100"/>
  </joint>
  <link name="panda_link3"/>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 1.93494e-17" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="100"/>
  </joint>
  <link name="panda_link4">
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.07"/></geometry></collision>
  </link>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 -0 0" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.175" effort="100"/>
  </joint>
  <link name="panda_link5"/>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 2.35132e-17" rpy="-1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="100"/>
  </joint>
  <link name="panda_link6">
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.07"/></geometry></collision>
  </link>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 -0 0" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.61" effort="100"/>
  </joint>
  <link name="panda_link7"/>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 -0 0" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="100"/>
  </joint>
  <link name="panda_flange"/>
  <joint name="flange_mount" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_flange"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
</robot>
