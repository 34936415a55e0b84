# hrc_keep_distance: the KUKA holds its tool where it is while a person's hand passes through that spot; the
# constraint of the task keeps the tool 0.10 m from the hand (docs/constraints.md).
robot_name: kuka
subsystems:
  - {instance: arm}
rate_hz: 500
frame_stale_s: 0.2
task: ../tasks/hrc_keep_distance.yaml
