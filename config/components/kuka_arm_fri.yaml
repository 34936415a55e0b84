# The kuka_setpoint LWR 4 on its real driver: KUKA FRI 1.0, the remote side, listening on UDP 49938 for the KRC
# (on the robot: the KRC's FRI program of the README; here: duet_fri_emulator, config/emulators/krc_lwr4.yaml).
# The KRC's sample time is 2 ms, so the component runs at 500 Hz; a silence of 3 cycles (6 ms) is a fault.
instance: arm
robot_name: kuka
robot: ../robots/kuka_lwr4.yaml
rate_hz: 500
driver: fri
fri: {port: 49938, bind: 127.0.0.1}
# FRI's remote side must answer within the KRC's cycle: SCHED_FIFO for the 500 Hz loop and its threads
# (docs/realtime.md); a warning where not permitted.
realtime: {policy: fifo, priority: 50, lock_memory: true, prefault_stack_kb: 256}
