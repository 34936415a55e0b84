# The mobile_pouring base on its real driver: a Kobuki (TurtleBot 2) on a serial device — the Kobuki's own
# constants (wheel radius 0.035 m, wheelbase 0.23 m). On the robot: device /dev/ttyUSB0 (or /dev/kobuki with the
# Kobuki udev rule); here: the pseudo-terminal of duet_kobuki_emulator (config/emulators/kobuki.yaml).
instance: base
robot_name: chapter4
kind: differential
wheel_radius: 0.035
half_track: 0.115
input_limits: [20, 20]
rate_hz: 500
driver: kobuki
kobuki: {device: /tmp/duet-kobuki0}
