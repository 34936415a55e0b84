# 1-DOF torso of the ASSIST-like robot: a waist yaw about the base z axis, chest 0.80 m above the floor.
# Standard D-H: r_z(q) p_z(0.8).
name: torso_1dof
dh:
  convention: standard
  theta: [0]
  d: [0.8]
  a: [0]
  alpha: [0]
limits:
  lower: [-1.57]
  upper: [1.57]
  velocity: [0.8]
joint_names: [waist_yaw]
