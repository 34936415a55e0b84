# An ASSIST-like robot (introduction): differential-drive base + 1-DOF torso + two KUKA LWR 4 (17 DOF with
# wheel-rate inputs). Arms mounted at the chest 0.25 m left/right, their z axes pointing sideways outwards.
name: assist_robot
base: {kind: differential, wheel_radius: 0.1, half_track: 0.25}
torso: {file: torso_1dof.yaml}
left_arm:
  file: kuka_lwr4.yaml
  mount: [0.7071067811865476, -0.7071067811865475, 0, 0, 0, 0, 0.08838834764831845, 0.08838834764831843]
right_arm:
  file: kuka_lwr4.yaml
  mount: [0.7071067811865476, 0.7071067811865475, 0, 0, 0, 0, -0.08838834764831845, 0.08838834764831843]
