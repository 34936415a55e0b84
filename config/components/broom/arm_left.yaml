# Broom task (examples 3.4-3.5): left KUKA LWR 4, upright 0.15 m left of the torso, in the two-handed grasp of
# `duet demo broom` (libs/scenarios/src/broom.cpp, default_broom_configuration).
instance: arm_left
robot_name: broom
robot: ../../robots/kuka_lwr4.yaml
mount_frame: torso
rate_hz: 1000
initial_q: [0.46, 1.08, 0.0, -1.01, 0.26, 0.78, 0.27]
driver: sim
# SCHED_FIFO for the 1 kHz loop and the DDS threads it starts (docs/realtime.md); a warning where not permitted.
realtime: {policy: fifo, priority: 50, lock_memory: true, prefault_stack_kb: 256}
