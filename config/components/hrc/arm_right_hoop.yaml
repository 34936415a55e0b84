# Hoap-3 right arm holding the hoop (thesis §5.5.4), starting near the cooperation zone (the centre of its workspace).
instance: arm_right
robot_name: hoap3
robot: ../../robots/hoap3_right_arm.yaml
mount_frame: chest
rate_hz: 500
initial_q: [0.4, 0.3, -0.1, -1.3]
driver: sim
