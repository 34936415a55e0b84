# The person of the mirrored-handling experiment (thesis §5.5.3, fig. 48): face to face with the Hoap-3, 15 cm apart.
# She draws her hand 4 cm along x towards the object between them — the robot mirrors it (5.7) — grasps it, then
# carries it 2 cm to the side (−y) and 2 cm up, the robot keeping the grasp's relative position. A pose every 100 ms, 0.5 mm noise.
instance: human
robot_name: hoap3
frame_id: world
rate_hz: 10
driver: sim
sim:
  hand_speed: 0.04
  hand_spots:
    - {pose: [-0.421244345924, -0.0498749140716, 0.905569038597, 0.00322650078862, 0.048261884712, -0.141944470624, 0.0142042093277, 0.120156672423], hold_s: 2}
    - {pose: [-0.421244345924, -0.0498749140716, 0.905569038597, 0.00322650078862, 0.0472643864305, -0.133519583706, 0.0142687393435, 0.102045291651], hold_s: 3}
    - {pose: [-0.421244345924, -0.0498749140716, 0.905569038597, 0.00322650078862, 0.0562878118086, -0.142607539099, 0.017982433662, 0.0973340990511], hold_s: 4}
tracker: {noise_std: 0.0005, seed: 3}
