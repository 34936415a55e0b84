# The chapter-4 mobile manipulator (sections 4.3-4.4, table 4): differential-drive base + 2-DOF torso +
# two Hoap-3 arms. Base: wheel radius 0.1 m, track 0.4 m (b = 0.2 m) -- Duet's choice; the torso stands
# 0.35 m above the base's origin. Both Hoap-3 arm frames coincide with the chest frame (x forward, z up): the first
# modified-D-H row r_x(-pi/2) p_z(+/-0.111) of table 9 then places the shoulders left (+y) and right (-y) of it.
# (An earlier version mounted the arms with r_x(-pi/2), which put the shoulders above and below the chest.)
name: chapter4_robot
base: {kind: differential, wheel_radius: 0.1, half_track: 0.2}
torso: {file: torso_2dof.yaml, mount: [1, 0, 0, 0, 0, 0, 0, 0.175]}
left_arm:
  file: hoap3_left_arm.yaml
  mount: [1, 0, 0, 0, 0, 0, 0, 0]
right_arm:
  file: hoap3_right_arm.yaml
  mount: [1, 0, 0, 0, 0, 0, 0, 0]
