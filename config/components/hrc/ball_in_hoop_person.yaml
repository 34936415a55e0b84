# The person of the ball-in-the-hoop experiment (thesis §5.5.4): seated facing the Hoap-3, the forearm on a surface
# parallel to the floor (a 1-DOF elbow, table 5), holding the ball; the biceps moved by FES (flexion only, passive
# extension, PI with anti-windup). The elbow's pose comes from the calibration (algorithm C.2, `duet calibrate`).
# The tracker: a pose every 100 ms with 0.5 mm of noise.
instance: human
robot_name: hoap3
frame_id: world
rate_hz: 10
driver: fes_arm
fes_arm:
  calibration: ../../calibration/ball_in_hoop.yaml
  initial_angle: 0.2
  kp: 4
  ki: 2
  flexion_gain: 2
  relaxation_rate: 0.3
tracker: {noise_std: 0.0005, seed: 11}
