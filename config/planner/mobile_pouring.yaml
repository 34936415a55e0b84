# Planner of the chapter-4 robot (sections 4.3–4.4): base → torso → two Hoap-3 arms, 12 DOF composed from the
# published states. The torso stands 0.35 m above the base's origin; both arms hang at the chest (identity mount:
# the ±0.111 m shoulder offsets of table 9 then lie along the chest's y axis, left and right).
robot_name: chapter4
subsystems:
  - {instance: base}
  - {instance: torso, parent: base, mount: [1, 0, 0, 0, 0, 0, 0, 0.175]}
  - {instance: arm_left, parent: torso}
  - {instance: arm_right, parent: torso}
left_arm: arm_left
right_arm: arm_right
rate_hz: 500
# Six processes share this 2-core machine (and, in CI, other tests): allow 25 periods (50 ms) before calling a
# state stale.
stale_after_periods: 25
frame_stale_s: 0.5
task: ../tasks/mobile_pouring.yaml
