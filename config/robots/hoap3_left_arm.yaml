# Hoap-3 left arm, modified D-H (thesis table 9). The end-effector row (alpha = -pi/2, d = 0.171) is the
# effector frame r_x(-pi/2) p_z(0.171). Limits are assumed (the thesis gives none): check them against the real robot.
name: hoap3_left_arm
dh:
  convention: modified
  theta: [0, pi/2, pi/2, 0]
  d:     [0.111, 0, 0.111, 0]
  a:     [0, 0, 0, 0]
  alpha: [-pi/2, pi/2, pi/2, pi/2]
effector: [0.7071067811865476, -0.7071067811865475, 0, 0, 0.0, 0.0, 0.06045762979144981, 0.06045762979144982]
limits:
  lower:    [-1.57, -1.65, -1.57, -2.0]
  upper:    [ 1.57,  0.17,  1.57,  0.0]
  velocity: [1.5, 1.5, 1.5, 1.5]
joint_names: [shoulder_pitch, shoulder_roll, shoulder_yaw, elbow]
