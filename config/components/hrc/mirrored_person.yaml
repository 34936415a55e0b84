# The person of the mirrored-handling experiment (thesis §5.5.3, fig. 48): face to face with the Hoap-3, 15 cm apart.
# She reacts to the robot (sim.react): she stays at each spot until the planner shows the robot has met it — every
# error below 4 mm for 1 s, longer than the phases' 0.3 s dwell at the same bound — so a planner that joins late
# finds her where she started.
# She draws her hand 4 cm along x towards the object between them — the robot mirrors it (5.7) — grasps it, then
# carries it 2 cm to the side (−y) and 2 cm up, the robot keeping the grasp's relative position. The script is in the
# tracker's frame M (mapped into the robot's with the calibration's x_T^M); a pose every 100 ms, 0.5 mm noise.
instance: human
robot_name: hoap3
frame_id: world   # published in the robot's frame; the script below is in the tracker's frame M
rate_hz: 10
driver: sim
sim:
  hand_speed: 0.04
  react: {planner: planner, error_below: 0.004, for_s: 1.0, timeout_s: 30}
  hand_spots:
    - {pose: [-0.287279439521, -0.82692524072, 0.368648244106, -0.312671779997, 0.931574119313, -0.486937531224, -0.27456248805, 0.108170507866], hold_s: 1}
    - {pose: [-0.287279439521, -0.82692524072, 0.368648244106, -0.312671779997, 0.946287931391, -0.48444014516, -0.266445819387, 0.0976165281995], hold_s: 0.5}
    - {pose: [-0.287279439521, -0.82692524072, 0.368648244106, -0.312671779997, 0.954951317478, -0.492104456797, -0.271435511136, 0.104043583892], hold_s: 0.5}
tracker: {noise_std: 0.0005, seed: 3, calibration: ../../calibration/ball_in_hoop.yaml}
