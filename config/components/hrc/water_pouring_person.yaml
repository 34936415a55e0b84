# The person of the water-pouring experiment (thesis §5.5.1, table 6), facing the Hoap-3: she puts the glass at
# four spots; she watches the robot (sim.react) and moves the glass on only once the planner shows it has poured — every
# error below 4 mm for 1 s, tighter and longer than the pour's 5 mm for 0.3 s — so a planner that joins the domain
# late still finds the glass where the task expects it. Every spot is a hand pose x_H = x_R(q) x_task for an arm configuration q the
# Hoap-3 right arm can take (q listed per spot), so the robot can meet each one exactly. The spots are written as the
# tracker sees them, in its own frame M; the component maps them into the robot's frame with the calibration's x_T^M
# (`duet calibrate`; the same tracker placement as the ball in the hoop). The tracker: a pose every
# 100 ms (10 Hz) with 0.5 mm of noise, as the thesis's optical tracker.
instance: human
robot_name: hoap3
frame_id: world   # published in the robot's frame; the script below is in the tracker's frame M
rate_hz: 10
driver: sim
sim:
  hand_speed: 0.1
  react: {planner: planner, error_below: 0.004, for_s: 1.0, timeout_s: 30}
  hand_spots:
    - {pose: [-0.605561708389, -0.757634730706, -0.078558365668, -0.230463045507, 0.776349698558, -0.452493602714, -0.192981366001, -0.486596364995], hold_s: 1}   # q = [0.8, 0.25, 0.2, -1.0]
    - {pose: [-0.158047494089, -0.978344935378, -0.0750890284323, -0.110561362334, 0.915129907248, -0.0728165089719, -0.528532202981, -0.304874646202], hold_s: 0.5}   # q = [0.3, 0.35, -0.2, -1.4]
    - {pose: [-0.587974062097, -0.76467696261, 0.007179255025, -0.263636309056, 0.815129002508, -0.492930972304, -0.176299923163, -0.392993873037], hold_s: 0.5}   # q = [0.65, 0.05, 0.15, -0.85]
    - {pose: [-0.33075347455, -0.935068887518, -0.0146336907892, -0.126626102216, 0.895988781584, -0.266190098975, -0.455514771056, -0.322046244234], hold_s: 0.5}   # q = [0.45, 0.2, 0.0, -1.3]
tracker: {noise_std: 0.0005, seed: 7, calibration: ../../calibration/ball_in_hoop.yaml}
