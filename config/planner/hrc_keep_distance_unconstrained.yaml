# hrc_keep_distance without the distance constraint (the comparison run).
robot_name: kuka
subsystems:
  - {instance: arm}
rate_hz: 500
frame_stale_s: 0.2
task: ../tasks/hrc_keep_distance_unconstrained.yaml
