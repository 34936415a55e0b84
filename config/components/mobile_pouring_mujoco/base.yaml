# Under physics (config/worlds/mobile_pouring.yaml simulates it). Chapter-4 robot (config/robots/chapter4_robot.yaml): differential-drive base, r = 0.1 m, b = 0.2 m (4.12).
instance: base
robot_name: chapter4
kind: differential
wheel_radius: 0.1
half_track: 0.2
rate_hz: 1000
driver: mujoco
