# The one LWR 4 of the kuka_setpoint scenario (example 3.2), initial configuration q0.
instance: arm
robot_name: kuka
robot: ../robots/kuka_lwr4.yaml
rate_hz: 1000
initial_q: [0.2, 0.5, -0.3, -1.2, 0.4, 0.8, 0.1]
driver: sim
