# The secure deployment runs at 250 Hz: every sample is encrypted and authenticated (AES-GCM-GMAC) per reader, and on
# a 2-core machine shared with other work 1 kHz per component left the planner with gaps above its stale limit.
# ASSIST-like robot: left KUKA LWR 4.
instance: arm_left
robot_name: assist
robot: ../../robots/kuka_lwr4.yaml
mount_frame: torso
rate_hz: 250
initial_q: [0.46, 1.08, 0.0, -1.01, 0.26, 0.78, 0.27]
driver: sim
