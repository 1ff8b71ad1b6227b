# Acceleration limits for tangle's time-optimal timing, in MoveIt's joint_limits.yaml format
# (velocities stay the URDF's). PR2's own configurations publish none (pr2_moveit_config sets
# has_acceleration_limits: false): these are our conservative choice, about the URDF's velocity
# reached in 0.7 s at the shoulder and elbow, 0.6 s at the wrist, 0.4 s at the fingers
# [rad/s^2; m/s^2 for the torso and the fingers].
joint_limits:
  torso_lift_joint: {has_acceleration_limits: true, max_acceleration: 0.05}
  r_shoulder_pan_joint: {has_acceleration_limits: true, max_acceleration: 3.0}
  r_shoulder_lift_joint: {has_acceleration_limits: true, max_acceleration: 3.0}
  r_upper_arm_roll_joint: {has_acceleration_limits: true, max_acceleration: 3.0}
  r_elbow_flex_joint: {has_acceleration_limits: true, max_acceleration: 3.0}
  r_forearm_roll_joint: {has_acceleration_limits: true, max_acceleration: 5.0}
  r_wrist_flex_joint: {has_acceleration_limits: true, max_acceleration: 5.0}
  r_wrist_roll_joint: {has_acceleration_limits: true, max_acceleration: 5.0}
  r_gripper_l_finger_joint: {has_acceleration_limits: true, max_acceleration: 0.5}
