# two_arm_crossing_unconstrained (the task without its constraint): two upright KUKA LWR 4 on a fixed torso, with the broom robot's mounts
# (config/robots/broom_two_lwr4.yaml). The arms publish their elbow frames (config/components/crossing/); the task
# keeps the forearms apart while the hands swap sides (docs/constraints.md).
robot_name: crossing
subsystems:
  - {instance: arm_left, mount: [1, 0, 0, 0, 0, 0, 0.15, 0]}
  - {instance: arm_right, mount: [1, 0, 0, 0, 0, 0, -0.15, 0]}
left_arm: arm_left
right_arm: arm_right
rate_hz: 500
stale_after_periods: 10
task: ../tasks/two_arm_crossing_unconstrained.yaml
# SCHED_FIFO, a step below the arms (docs/realtime.md); a warning where not permitted.
realtime: {policy: fifo, priority: 49, lock_memory: true}
