# Examples 3.4-3.5, augmented law (3.56): sweep with a broom held in both hands — the absolute pose turns by
# x_a0 ⊗ (cos(π/16) + j sin(π/16)) while the relative pose (the grasp) is held, both in ONE level. Each arm's two
# wrist joints are held (10 DOF for 16 task rows), so the tasks compete: the augmented law trades the grasp for
# the sweep. A timed motion (4 s), pseudo-inverse as in the thesis.
name: broom_augmented
phases:
  - name: sweep
    levels:
      - primitives:
          - {variable: relative, kind: dual_position, hold: true, gain: 5.0}
          - {variable: absolute, kind: dual_position, motion: [0.9807852804032304, 0, 0.19509032201612825, 0, 0, 0, 0, 0], gain: 5.0}
    hold_joints: [arm_left:5, arm_left:6, arm_right:5, arm_right:6]
    inverse: pinv
    duration_s: 4
