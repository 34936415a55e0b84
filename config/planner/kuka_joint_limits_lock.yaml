# One KUKA LWR 4 driven toward a joint limit (config/tasks/kuka_joint_limits_lock.yaml; docs/constraints.md).
robot_name: kuka
subsystems:
  - {instance: arm}
rate_hz: 500
task: ../tasks/kuka_joint_limits_lock.yaml
# SCHED_FIFO, a step below the arm (docs/realtime.md); a warning where not permitted.
realtime: {policy: fifo, priority: 49, lock_memory: true}
