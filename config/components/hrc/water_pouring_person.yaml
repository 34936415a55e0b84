# The person of the water-pouring experiment (thesis §5.5.1, table 6), facing the Hoap-3: she puts the glass at
# four spots, holding each for 4 s. Every spot is a hand pose x_H = x_R(q) x_task for an arm configuration q the
# Hoap-3 right arm can take (q listed per spot), so the robot can meet each one exactly. The tracker: a pose every
# 100 ms (10 Hz) with 0.5 mm of noise, as the thesis's optical tracker.
instance: human
robot_name: hoap3
frame_id: world
rate_hz: 10
driver: sim
sim:
  hand_speed: 0.1
  hand_spots:
    - {pose: [-0.5431528611, -0.392858307108, 0.656005915119, 0.346848034943, 0.0656827834883, -0.0652959512961, -0.0251695570653, 0.0765035708206], hold_s: 4}   # q = [0.8, 0.25, 0.2, -1.0]
    - {pose: [-0.228772426891, -0.531747471415, 0.815418507193, 0.000679312369639, 0.0314730589828, -0.0653533695085, -0.0338250713987, 0.0445573016935], hold_s: 4}   # q = [0.3, 0.35, -0.2, -1.4]
    - {pose: [-0.556002105352, -0.320346473227, 0.701360517955, 0.310375933005, 0.0686565981971, -0.0760594626434, -0.0172075264996, 0.0833715165302], hold_s: 4}   # q = [0.65, 0.05, 0.15, -0.85]
    - {pose: [-0.320756920381, -0.448173551194, 0.822155900685, 0.142531193103, 0.0502952987999, -0.0713791343771, -0.0292509952385, 0.0574695487753], hold_s: 4}   # q = [0.45, 0.2, 0.0, -1.3]
tracker: {noise_std: 0.0005, seed: 7}
