# ASSIST-like robot: 1-DOF torso.
instance: torso
robot_name: assist
robot: ../../robots/torso_1dof.yaml
kind: torso
mount_frame: base
rate_hz: 1000
driver: sim
