# Chapter-4 robot: left Hoap-3 arm (table 9). Hand 0.23 m ahead of the chest, 0.09 m to the left.
instance: arm_left
robot_name: chapter4
robot: ../../robots/hoap3_left_arm.yaml
mount_frame: torso
rate_hz: 1000
initial_q: [0.5, -0.1, 0.0, -1.2]
driver: sim
# The elbow frame (the link of its elbow joint), for the constraints of mobile_pouring_constrained.
frames: [{name: elbow, joint: elbow}]
