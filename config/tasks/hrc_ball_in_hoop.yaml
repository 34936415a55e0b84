# Thesis algorithm 5.1, the ball in the hoop. x_task (the ball relative to the hoop) from the calibration (C.6).
#   reaching: the person's law (5.5) with p_Hd from (5.6), always, on the FES-driven elbow only; the robot's law (5.2)
#             on the arm only, while ‖p_Hd − p_Hm‖ < d_coll = 5 cm (5.8); ends when ‖vec(x_R* x_H − x_task)‖ < δ_stop
#             and then opens the hand (FES);
#   dropping the ball: the robot holds the hoop still for 1 s while the ball falls.
name: hrc_ball_in_hoop
poses:
  - {name: x_task, file: ../calibration/ball_in_hoop.yaml}
phases:
  - name: reaching
    inverse: pinv
    levels:
      - move: [human]
        primitives:
          - {variable: human, kind: position, of: {variable: arm_right, pose: x_task}, gain: 3}
      - move: [arm_right]
        when: {measure: {variable: human, kind: position, of: {variable: arm_right, pose: x_task}}, below: 0.05}
        primitives:
          - {variable: arm_right, of: {variable: human, pose: x_task, conjugate: true}, gain: 2}
    until: {measure: {variable: relative, pose: x_task}, below: 0.01}
    on_done: [{fes: human, hand_open: true}]
    timeout_s: 30
  - name: dropping the ball
    levels:
      - primitives:
          - {variable: arm_right, hold: true}
    duration_s: 1
