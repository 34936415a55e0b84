# Chapter-4 robot: right Hoap-3 arm (table 9), the mirror of the left one.
instance: arm_right
robot_name: chapter4
robot: ../../robots/hoap3_right_arm.yaml
mount_frame: torso
rate_hz: 1000
initial_q: [0.5, 0.1, 0.0, -1.2]
driver: sim
# The elbow frame (the link of its elbow joint), for the constraints of mobile_pouring_constrained.
frames: [{name: elbow, joint: elbow}]
