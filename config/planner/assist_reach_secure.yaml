# Planner of the ASSIST-like robot (config/robots/assist_robot.yaml): the chain base → torso → two arms with the
# same fixed mounts as the body file. The planner never loads a model: only these mounts and the published states.
robot_name: assist
subsystems:
  - {instance: base}
  - {instance: torso, parent: base}
  - {instance: arm_left, parent: torso, mount: [0.7071067811865476, -0.7071067811865475, 0, 0, 0, 0, 0.08838834764831845, 0.08838834764831843]}
  - {instance: arm_right, parent: torso, mount: [0.7071067811865476, 0.7071067811865475, 0, 0, 0, 0, -0.08838834764831845, 0.08838834764831843]}
left_arm: arm_left
right_arm: arm_right
rate_hz: 250
# 250 Hz states (config/components/assist_secure): 10 periods = 40 ms before a state is stale.
stale_after_periods: 10
task: ../tasks/assist_reach.yaml
