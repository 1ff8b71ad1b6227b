# Acceleration limits for tangle's time-optimal timing, in MoveIt's joint_limits.yaml format
# (velocities stay the URDF's): the values of MoveIt's panda_moveit_config (a quarter of
# Franka's datasheet maxima), for each of the two arms; the fingers ours [rad/s^2, m/s^2].
joint_limits:
  r_joint1: {has_acceleration_limits: true, max_acceleration: 3.75}
  r_joint2: {has_acceleration_limits: true, max_acceleration: 1.875}
  r_joint3: {has_acceleration_limits: true, max_acceleration: 2.5}
  r_joint4: {has_acceleration_limits: true, max_acceleration: 3.125}
  r_joint5: {has_acceleration_limits: true, max_acceleration: 3.75}
  r_joint6: {has_acceleration_limits: true, max_acceleration: 5.0}
  r_joint7: {has_acceleration_limits: true, max_acceleration: 5.0}
  r_finger_l_joint: {has_acceleration_limits: true, max_acceleration: 0.25}
  l_joint1: {has_acceleration_limits: true, max_acceleration: 3.75}
  l_joint2: {has_acceleration_limits: true, max_acceleration: 1.875}
  l_joint3: {has_acceleration_limits: true, max_acceleration: 2.5}
  l_joint4: {has_acceleration_limits: true, max_acceleration: 3.125}
  l_joint5: {has_acceleration_limits: true, max_acceleration: 3.75}
  l_joint6: {has_acceleration_limits: true, max_acceleration: 5.0}
  l_joint7: {has_acceleration_limits: true, max_acceleration: 5.0}
  l_finger_l_joint: {has_acceleration_limits: true, max_acceleration: 0.25}
