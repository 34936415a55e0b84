# The KRC side of KUKA FRI 1.0 for the kuka_setpoint LWR 4 (duet_fri_emulator): measurements every 2 ms to the
# arm component's fri driver on 127.0.0.1:49938, the joint servo starting at the scenario's q0.
instance: krc
robot_name: kuka
robot: ../robots/kuka_lwr4.yaml
remote: 127.0.0.1:49938
bind: 127.0.0.1
sample_time_s: 0.002
servo_time_constant_s: 0.004
initial_q: [0.2, 0.5, -0.3, -1.2, 0.4, 0.8, 0.1]
# A KRC sends on its 2 ms clock whatever else the machine does; the emulator runs SCHED_FIFO to stand in for that
# (docs/realtime.md; a warning where not permitted).
realtime: {policy: fifo, priority: 50, lock_memory: true}
