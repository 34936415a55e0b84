# Chapter 5: the person's hand and the Hoap-3 right arm as the cooperative pair, x_1 = x_H (the person first),
# x_2 = x_R, so the relative dual position is x_R* x_H = x_task (5.1). The hand arrives at the tracker's 10 Hz:
# stale after 0.35 s; the planner runs on its own 100 Hz timer (not on the states' arrival).
robot_name: hoap3
subsystems:
  - {instance: human, state_topic: hand_state, stale_after_s: 0.35}
  - {instance: arm_right}
left_arm: human
right_arm: arm_right
rate_hz: 100
trigger: timer
stale_after_periods: 5
task: ../tasks/hrc_mirrored_handling.yaml
