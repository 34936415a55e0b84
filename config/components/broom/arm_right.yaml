# Broom task (examples 3.4-3.5): right KUKA LWR 4, upright 0.15 m right of the torso.
instance: arm_right
robot_name: broom
robot: ../../robots/kuka_lwr4.yaml
mount_frame: torso
rate_hz: 1000
initial_q: [-0.35, 0.21, -0.43, -1.74, 0.04, 1.16, -0.20]
driver: sim
# SCHED_FIFO for the 1 kHz loop and the DDS threads it starts (docs/realtime.md); a warning where not permitted.
realtime: {policy: fifo, priority: 50, lock_memory: true, prefault_stack_kb: 256}
