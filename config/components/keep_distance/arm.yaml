# The LWR 4 of hrc_keep_distance (config/components/kuka_arm.yaml's, initial configuration q0), publishing its elbow
# frame (the link of joint a3) so that a constraint can keep the person's hand off the elbow too.
instance: arm
robot_name: kuka
robot: ../../robots/kuka_lwr4.yaml
rate_hz: 1000
initial_q: [0.2, 0.5, -0.3, -1.2, 0.4, 0.8, 0.1]
driver: sim
frames: [{name: elbow, joint: a3}]
