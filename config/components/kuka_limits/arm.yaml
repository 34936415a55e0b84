# The LWR 4 of the joint-limit scenarios (kuka_joint_limits, kuka_joint_limits_lock): kuka_arm.yaml's arm under
# SCHED_FIFO (docs/realtime.md), as the broom and crossing arms. A velocity step near the limit is what these
# scenarios compare; a 1 kHz loop at normal priority was starved for 16 ms on a busy machine (a clean-clone run: no
# state for 16 ms, the planner held — zero, as a stale state must give — and the arm stopped from 0.69 rad/s in one
# tick). A warning where not permitted.
instance: arm
robot_name: kuka
robot: ../../robots/kuka_lwr4.yaml
rate_hz: 1000
initial_q: [0.2, 0.5, -0.3, -1.2, 0.4, 0.8, 0.1]
driver: sim
realtime: {policy: fifo, priority: 50, lock_memory: true, prefault_stack_kb: 256}
