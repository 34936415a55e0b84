# The person of hrc_keep_distance: her hand passes along the robot's y axis through where the KUKA's tool is
# (1 cm above it), at 0.2 m/s, and comes back; then the same through where its elbow is — seen by a tracker at 50 Hz
# in the robot's frame.
instance: human
robot_name: kuka
frame_id: world
rate_hz: 50
driver: sim
sim:
  hand_speed: 0.2
  hand_spots:
    - {pose: [1, 0, 0, 0, 0, -0.287183, -0.25, 0.314284], hold_s: 2}     # (-0.574, -0.50, 0.629): beside the tool
    - {pose: [1, 0, 0, 0, 0, -0.287183, 0.2, 0.314284], hold_s: 1}       # (-0.574, 0.40, 0.629): past it
    - {pose: [1, 0, 0, 0, 0, -0.287183, -0.25, 0.314284], hold_s: 0}     # and back
    - {pose: [1, 0, 0, 0, 0, -0.093974, -0.25, 0.335517], hold_s: 1}     # (-0.188, -0.50, 0.671): beside the elbow
    - {pose: [1, 0, 0, 0, 0, -0.093974, 0.2, 0.335517], hold_s: 1}       # (-0.188, 0.40, 0.671): past it, 1 cm above
    - {pose: [1, 0, 0, 0, 0, -0.093974, -0.25, 0.335517], hold_s: 10}    # and back
tracker: {noise_std: 0.0002, seed: 11}   # an optical tracker (NatNet class): 0.2 mm
