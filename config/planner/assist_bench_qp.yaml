# Planner of the ASSIST-like robot with `law: qp` (the assist_bench task as one QP per level): duet_bench_qp.
robot_name: assist
subsystems:
  - {instance: base}
  - {instance: torso, parent: base}
  - {instance: arm_left, parent: torso, mount: [0.7071067811865476, -0.7071067811865475, 0, 0, 0, 0, 0.08838834764831845, 0.08838834764831843]}
  - {instance: arm_right, parent: torso, mount: [0.7071067811865476, 0.7071067811865475, 0, 0, 0, 0, -0.08838834764831845, 0.08838834764831843]}
left_arm: arm_left
right_arm: arm_right
rate_hz: 1000
# Five 1 kHz processes share this 2-core machine: allow 10 periods (20 ms) before calling a state stale.
stale_after_periods: 10
task: ../tasks/assist_bench_qp.yaml
