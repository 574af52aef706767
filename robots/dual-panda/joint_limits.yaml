# The two Panda-parameter arms' joint limits in ros2_control's joint_limits.yaml layout, from
# Franka Emika's published robot specifications (as robots/omni-panda/joint_limits.yaml, once
# per arm). robot.toml points at it with `joint_limits_file`; the QP holds the acceleration and
# jerk limits by default.
joint_limits:
  left_joint1:
    has_position_limits: true
    min_position: -2.8973
    max_position: 2.8973
    has_velocity_limits: true
    max_velocity: 2.175
    has_acceleration_limits: true
    max_acceleration: 15.0
    has_jerk_limits: true
    max_jerk: 7500.0
  left_joint2:
    has_position_limits: true
    min_position: -1.7628
    max_position: 1.7628
    has_velocity_limits: true
    max_velocity: 2.175
    has_acceleration_limits: true
    max_acceleration: 7.5
    has_jerk_limits: true
    max_jerk: 3750.0
  left_joint3:
    has_position_limits: true
    min_position: -2.8973
    max_position: 2.8973
    has_velocity_limits: true
    max_velocity: 2.175
    has_acceleration_limits: true
    max_acceleration: 10.0
    has_jerk_limits: true
    max_jerk: 5000.0
  left_joint4:
    has_position_limits: true
    min_position: -3.0718
    max_position: -0.0698
    has_velocity_limits: true
    max_velocity: 2.175
    has_acceleration_limits: true
    max_acceleration: 12.5
    has_jerk_limits: true
    max_jerk: 6250.0
  left_joint5:
    has_position_limits: true
    min_position: -2.8973
    max_position: 2.8973
    has_velocity_limits: true
    max_velocity: 2.61
    has_acceleration_limits: true
    max_acceleration: 15.0
    has_jerk_limits: true
    max_jerk: 7500.0
  left_joint6:
    has_position_limits: true
    min_position: -0.0175
    max_position: 3.7525
    has_velocity_limits: true
    max_velocity: 2.61
    has_acceleration_limits: true
    max_acceleration: 20.0
    has_jerk_limits: true
    max_jerk: 10000.0
  left_joint7:
    has_position_limits: true
    min_position: -2.8973
    max_position: 2.8973
    has_velocity_limits: true
    max_velocity: 2.61
    has_acceleration_limits: true
    max_acceleration: 20.0
    has_jerk_limits: true
    max_jerk: 10000.0
  right_joint1:
    has_position_limits: true
    min_position: -2.8973
    max_position: 2.8973
    has_velocity_limits: true
    max_velocity: 2.175
    has_acceleration_limits: true
    max_acceleration: 15.0
    has_jerk_limits: true
    max_jerk: 7500.0
  right_joint2:
    has_position_limits: true
    min_position: -1.7628
    max_position: 1.7628
    has_velocity_limits: true
    max_velocity: 2.175
    has_acceleration_limits: true
    max_acceleration: 7.5
    has_jerk_limits: true
    max_jerk: 3750.0
  right_joint3:
    has_position_limits: true
    min_position: -2.8973
    max_position: 2.8973
    has_velocity_limits: true
    max_velocity: 2.175
    has_acceleration_limits: true
    max_acceleration: 10.0
    has_jerk_limits: true
    max_jerk: 5000.0
  right_joint4:
    has_position_limits: true
    min_position: -3.0718
    max_position: -0.0698
    has_velocity_limits: true
    max_velocity: 2.175
    has_acceleration_limits: true
    max_acceleration: 12.5
    has_jerk_limits: true
    max_jerk: 6250.0
  right_joint5:
    has_position_limits: true
    min_position: -2.8973
    max_position: 2.8973
    has_velocity_limits: true
    max_velocity: 2.61
    has_acceleration_limits: true
    max_acceleration: 15.0
    has_jerk_limits: true
    max_jerk: 7500.0
  right_joint6:
    has_position_limits: true
    min_position: -0.0175
    max_position: 3.7525
    has_velocity_limits: true
    max_velocity: 2.61
    has_acceleration_limits: true
    max_acceleration: 20.0
    has_jerk_limits: true
    max_jerk: 10000.0
  right_joint7:
    has_position_limits: true
    min_position: -2.8973
    max_position: 2.8973
    has_velocity_limits: true
    max_velocity: 2.61
    has_acceleration_limits: true
    max_acceleration: 20.0
    has_jerk_limits: true
    max_jerk: 10000.0
