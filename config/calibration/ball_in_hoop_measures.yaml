# Algorithm C.2's five tracker measures for the ball-in-the-hoop experiment (frame M: a tracker 1.8 m in front of
# the robot, 1.2 m up, turned and tilted — the calibration does not need to know where). Synthetic: made from the
# geometry of config/components/hrc/ball_in_hoop_person.yaml so the outcome can be checked.
#   duet calibrate ball_in_hoop config/calibration/ball_in_hoop_measures.yaml -o config/calibration/ball_in_hoop.yaml
robot: ../robots/hoap3_right_arm.yaml
q: [0.3, 0.35, -0.2, -1.4]
x_R0_M: [-0.932608188665, 0.103706843329, 0.162627537262, 0.305023181423, -0.273081354036, -0.965102805537, -0.0933779289821, -0.457028604251]
x_elbow_M: [-0.863089722525, 0.0865978242899, -0.0496742177356, 0.495085265174, -0.428380728473, -0.645273960268, -0.243578736616, -0.658373999732]
x_wrist_M: [-0.908203922475, 0.0812060489966, -0.0580714102269, 0.406446705143, -0.370663639455, -0.77989306602, -0.127136115237, -0.690592657514]
x_H0_M: [-0.908203922475, 0.0812060489966, -0.0580714102269, 0.406446705143, -0.37269379068, -0.802598164082, -0.116974947608, -0.689140872259]
x_Htask_M: [-0.987753561008, 0.0604178265928, -0.0794757655463, 0.119900757448, -0.147244541973, -0.837353737234, 0.0449157562936, -0.761300558945]
