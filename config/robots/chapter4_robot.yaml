# The chapter-4 mobile manipulator (sections 4.3-4.4, table 4): differential-drive base + 2-DOF torso +
# two Hoap-3 arms. Base: wheel radius 0.1 m, track 0.4 m (b = 0.2 m) -- Duet's choice. Both Hoap-3 arm
# frames sit at the chest with z pointing left (r_x(-pi/2)): the +/-0.111 m shoulder offsets of table 9
# then place the shoulders left and right of the chest.
name: chapter4_robot
base: {kind: differential, wheel_radius: 0.1, half_track: 0.2}
torso: {file: torso_2dof.yaml}
left_arm:
  file: hoap3_left_arm.yaml
  mount: [0.7071067811865476, -0.7071067811865475, 0, 0, 0.0, 0.0, 0.0, 0.0]
right_arm:
  file: hoap3_right_arm.yaml
  mount: [0.7071067811865476, -0.7071067811865475, 0, 0, 0.0, 0.0, 0.0, 0.0]
