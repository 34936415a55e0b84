# The operator of the teleoperation experiment (thesis §5.5.2, table 6: x_task = 1): she stands where she likes;
# a tracker in its own frame M (1.8 m in front of the robot, turned 2.1 rad and tilted 0.2 rad — the same placement as
# config/calibration/ball_in_hoop_measures.yaml) sees her hand, a pose every 100 ms with 0.5 mm of noise. She watches the robot (sim.react): she moves on from a spot only
# once the planner shows it has followed her there — every error below 2 mm for 1 s, longer than the phases' 0.3 s
# dwell at the same bound — so a planner that joins late still sees the start. Her hand
# moves 3 cm along the robot's x, then along y and z, and back diagonally; the planner maps the motion with
# algorithm C.1 (the virtual torso's rotation r_Tv^M only: where the tracker stands is never needed).
instance: human
robot_name: hoap3
frame_id: tracker
rate_hz: 10
driver: sim
sim:
  hand_speed: 0.05
  react: {planner: planner, error_below: 0.002, for_s: 1.0, timeout_s: 30}
  hand_spots:
    - {pose: [0.365689441454, -0.0108092959171, -0.107599150612, 0.924433239514, -0.977519344487, 0.507861698457, -0.352050945838, 0.351650864379], hold_s: 1}
    - {pose: [0.365689441454, -0.0108092959171, -0.107599150612, 0.924433239514, -0.976207991031, 0.517062136575, -0.340315499771, 0.352605639842], hold_s: 0.5}
    - {pose: [0.365689441454, -0.0108092959171, -0.107599150612, 0.924433239514, -0.990143540817, 0.499289688551, -0.344390617623, 0.357436163407], hold_s: 0.5}
    - {pose: [0.365689441454, -0.0108092959171, -0.107599150612, 0.924433239514, -0.989333593, 0.513095273696, -0.367851215388, 0.354546499786], hold_s: 0.5}
tracker: {noise_std: 0.0005, seed: 5}
