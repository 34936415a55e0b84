# Planner of the two Hoap-3 arms, pouring water (example 3.9): both arm frames at the chest frame, which is the world here.
robot_name: hoap3
subsystems:
  - {instance: arm_left}
  - {instance: arm_right}
left_arm: arm_left
right_arm: arm_right
rate_hz: 500
stale_after_periods: 25
task: ../tasks/pouring_two_arm.yaml
