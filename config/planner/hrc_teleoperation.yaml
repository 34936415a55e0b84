# Chapter 5, teleoperation: the operator's hand (in the tracker's frame M, not the robot's) and the Hoap-3 right arm.
# No cooperative pair: the two poses are in different frames until algorithm C.1 maps one onto the other.
robot_name: hoap3
subsystems:
  - {instance: human, state_topic: hand_state, stale_after_s: 0.35}
  - {instance: arm_right}
rate_hz: 100
trigger: timer
stale_after_periods: 5
task: ../tasks/hrc_teleoperation.yaml
