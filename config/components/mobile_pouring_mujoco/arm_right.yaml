# Under physics (config/worlds/mobile_pouring.yaml simulates it). Chapter-4 robot: right Hoap-3 arm (table 9), the mirror of the left one.
instance: arm_right
robot_name: chapter4
robot: ../../robots/hoap3_right_arm.yaml
mount_frame: torso
rate_hz: 1000
initial_q: [0.5, 0.1, 0.0, -1.2]
driver: mujoco
