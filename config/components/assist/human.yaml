# A person walking towards the ASSIST-like robot and stopping 1.2 m in front of it (the tracker at 10 Hz).
instance: human
robot_name: assist
driver: sim
rate_hz: 10
sim: {start: [3.0, 0.5, pi], goal: [1.2, 0.0], walk_speed: 0.4, noise_std: 0.002}
