# The LWR 4 of kuka_setpoint under physics (config/worlds/kuka_setpoint.yaml simulates it), q0 of example 3.2.
instance: arm
robot_name: kuka
robot: ../../robots/kuka_lwr4.yaml
rate_hz: 1000
initial_q: [0.2, 0.5, -0.3, -1.2, 0.4, 0.8, 0.1]
driver: mujoco
