# The secure deployment runs at 250 Hz: every sample is encrypted and authenticated (AES-GCM-GMAC) per reader, and on
# a 2-core machine shared with other work 1 kHz per component left the planner with gaps above its stale limit.
# ASSIST-like robot: right KUKA LWR 4.
instance: arm_right
robot_name: assist
robot: ../../robots/kuka_lwr4.yaml
mount_frame: torso
rate_hz: 250
initial_q: [-0.35, 0.21, -0.43, -1.74, 0.04, 1.16, -0.20]
driver: sim
