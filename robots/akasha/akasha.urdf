<?xml version="1.0"?>
<!-- AKASHA: unicycle platform with a 3-joint arm (yaw, shoulder pitch, elbow pitch).
     The paper gives no dimensions; these are nullspace's assumed values (see README.md here).
     base_link sits at the middle of the wheel axle, on the floor; x forward, z up. -->
<robot name="akasha">
  <material name="grey"><color rgba="0.6 0.6 0.6 1"/></material>

  <link name="base_link">
    <visual>
      <origin xyz="0.05 0 0.1"/>
      <geometry><cylinder radius="0.2" length="0.2"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1"/>
      <geometry><cylinder radius="0.2" length="0.2"/></geometry>
    </collision>
    <inertial>
      <mass value="20"/>
      <inertia ixx="0.3" ixy="0" ixz="0" iyy="0.3" iyz="0" izz="0.4"/>
    </inertial>
  </link>

  <!-- Arm base: a = 0.20 m ahead of the axle, h = 0.20 m above the floor. -->
  <link name="arm_base"/>
  <joint name="arm_mount" type="fixed">
    <parent link="base_link"/>
    <child link="arm_base"/>
    <origin xyz="0.2 0 0.2" rpy="0 0 0"/>
  </joint>

  <!-- q1: yaw of the whole arm about the vertical. -->
  <link name="turret">
    <collision>
      <origin xyz="0 0 0.05"/>
      <geometry><cylinder radius="0.03" length="0.1"/></geometry>
    </collision>
  </link>
  <joint name="q1" type="revolute">
    <parent link="arm_base"/>
    <child link="turret"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="1.5" effort="10"/>
  </joint>

  <!-- q2: shoulder pitch from the horizontal, up positive (rotation about -y), l1 = 0.10 m up. -->
  <link name="upper_arm">
    <collision>
      <origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.025" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="q2" type="revolute">
    <parent link="turret"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.35" upper="2.8" velocity="1.5" effort="10"/>
  </joint>

  <!-- q3: elbow pitch relative to the upper arm, l2 = 0.20 m along it. -->
  <link name="forearm">
    <collision>
      <origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="q3" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.6" upper="2.6" velocity="1.5" effort="10"/>
  </joint>

  <!-- Tool point: l3 = 0.20 m along the forearm. -->
  <link name="tool"/>
  <joint name="tool_mount" type="fixed">
    <parent link="forearm"/>
    <child link="tool"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
  </joint>

  <transmission name="q1_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="q1"><hardwareInterface>hardware_interface/VelocityJointInterface</hardwareInterface></joint>
    <actuator name="q1_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <gazebo reference="base_link"><material>Gazebo/Grey</material></gazebo>
</robot>
