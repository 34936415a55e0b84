# Hoap-3 right arm (table 9) on its own: both arm frames at the chest (identity), shoulders at ±0.111 m along y.
instance: arm_right
robot_name: hoap3
robot: ../../robots/hoap3_right_arm.yaml
mount_frame: chest
rate_hz: 1000
initial_q: [0.5, 0.1, 0.0, -1.2]
driver: sim
