# Under physics (config/worlds/mobile_pouring.yaml simulates it). Chapter-4 robot: 2-DOF torso (waist yaw, waist pitch), chest 0.55 m above the torso base.
instance: torso
robot_name: chapter4
robot: ../../robots/torso_2dof.yaml
kind: torso
mount_frame: base
rate_hz: 1000
driver: mujoco
