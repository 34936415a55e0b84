# ASSIST-like robot: differential-drive base (matches config/robots/assist_robot.yaml).
instance: base
robot_name: assist
kind: differential
wheel_radius: 0.1
half_track: 0.25
rate_hz: 1000
driver: sim
