# two_arm_crossing: the left of two upright KUKA LWR 4 on a fixed torso (the broom robot's mounts,
# config/robots/broom_two_lwr4.yaml), publishing its elbow frame (the link of joint a3) for the forearm constraint.
instance: arm_left
robot_name: crossing
robot: ../../robots/kuka_lwr4.yaml
mount_frame: torso
rate_hz: 1000
initial_q: [0, 0.7, 0, -1.4, 0, 0.6, 0]
driver: sim
frames: [{name: elbow, joint: a3}]
# SCHED_FIFO for the 1 kHz loop and its DDS threads (docs/realtime.md), as the broom arms: the forearm distance is
# a safety margin, kept on a busy machine too; a warning where not permitted.
realtime: {policy: fifo, priority: 50, lock_memory: true, prefault_stack_kb: 256}
