# Planner of the broom task, law: qp (one QP per level, docs/tasks-and-planner.md): two LWR 4 on a fixed torso with the mounts of config/robots/broom_two_lwr4.yaml.
robot_name: broom
subsystems:
  - {instance: arm_left, mount: [1, 0, 0, 0, 0, 0, 0.15, 0]}
  - {instance: arm_right, mount: [1, 0, 0, 0, 0, 0, -0.15, 0]}
left_arm: arm_left
right_arm: arm_right
rate_hz: 500
stale_after_periods: 25
task: ../tasks/broom_qp.yaml
# SCHED_FIFO, a step below the arms (docs/realtime.md); a warning where not permitted.
realtime: {policy: fifo, priority: 49, lock_memory: true}
