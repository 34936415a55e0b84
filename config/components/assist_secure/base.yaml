# The secure deployment runs at 250 Hz: every sample is encrypted and authenticated (AES-GCM-GMAC) per reader, and on
# a 2-core machine shared with other work 1 kHz per component left the planner with gaps above its stale limit.
# ASSIST-like robot: differential-drive base (matches config/robots/assist_robot.yaml).
instance: base
robot_name: assist
kind: differential
wheel_radius: 0.1
half_track: 0.25
rate_hz: 250
driver: sim
