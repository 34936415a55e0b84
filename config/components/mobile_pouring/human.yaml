# The person of section 4.4: stands 2.2 m ahead of the robot, facing it, while the robot approaches; then, still
# facing it, steps back 0.85 m and stops (figure 40 c–f). They walk away from the robot, not sideways: a
# differential base cannot follow a sideways step with a locally convergent law (section 4.3), and the thesis
# designs its task with the same limitation in mind. The tracker runs at 10 Hz with 1 mm noise on the hand.
instance: human
robot_name: chapter4
driver: sim
rate_hz: 10
sim: {start: [2.2, 0.3, pi], goal: [3.0, 0.0], walk_speed: 0.2, walk_after_s: 6, noise_std: 0.001}
