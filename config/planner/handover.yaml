# Planner of the ASSIST-like robot handing an object over to a person (example 4.2): base → torso → two arms,
# same fixed mounts as the body file. The planner never loads a model: only these mounts and the published states.
robot_name: assist
subsystems:
  - {instance: base}
  - {instance: torso, parent: base}
  - {instance: arm_left, parent: torso, mount: [0.7071067811865476, -0.7071067811865475, 0, 0, 0, 0, 0.08838834764831845, 0.08838834764831843]}
  - {instance: arm_right, parent: torso, mount: [0.7071067811865476, 0.7071067811865475, 0, 0, 0, 0, -0.08838834764831845, 0.08838834764831843]}
left_arm: arm_left
right_arm: arm_right
rate_hz: 500
# Five 1 kHz processes share this 2-core machine: allow 10 periods (20 ms) before calling a state stale.
stale_after_periods: 25
task: ../tasks/handover.yaml
