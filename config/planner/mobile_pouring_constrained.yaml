# mobile_pouring's planner with the constrained task (config/tasks/mobile_pouring_constrained.yaml).
robot_name: chapter4
subsystems:
  - {instance: base}
  - {instance: torso, parent: base, mount: [1, 0, 0, 0, 0, 0, 0, 0.175]}
  - {instance: arm_left, parent: torso}
  - {instance: arm_right, parent: torso}
left_arm: arm_left
right_arm: arm_right
rate_hz: 500
stale_after_periods: 25
frame_stale_s: 0.5
task: ../tasks/mobile_pouring_constrained.yaml
