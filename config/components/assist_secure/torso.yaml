# The secure deployment runs at 250 Hz: every sample is encrypted and authenticated (AES-GCM-GMAC) per reader, and on
# a 2-core machine shared with other work 1 kHz per component left the planner with gaps above its stale limit.
# ASSIST-like robot: 1-DOF torso.
instance: torso
robot_name: assist
robot: ../../robots/torso_1dof.yaml
kind: torso
mount_frame: base
rate_hz: 250
driver: sim
