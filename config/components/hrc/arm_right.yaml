# Hoap-3 right arm (table 9) for the chapter-5 experiments: its frame is the robot's common frame (the chest).
instance: arm_right
robot_name: hoap3
robot: ../../robots/hoap3_right_arm.yaml
mount_frame: chest
rate_hz: 500
initial_q: [0.5, 0.1, 0.0, -1.2]
driver: sim
