# The planner of the kuka_setpoint scenario: one subsystem, the arm, mounted at the world origin.
robot_name: kuka
subsystems:
  - {instance: arm}
rate_hz: 500
task: ../tasks/kuka_setpoint.yaml
