# Examples 3.4-3.5 with `law: qp`: the prioritized levels (3.57) as one QP each, the joint limits as hard bounds: the same sweep with the relative pose (the grasp) as the first level
# and the absolute pose second — the grasp is kept and the sweep gets what the null space allows. Wrists held,
# a timed motion (4 s), pseudo-inverse as in the thesis.
name: broom_qp
phases:
  - name: sweep
    levels:
      - primitives:
          - {variable: relative, kind: dual_position, hold: true, gain: 5.0}
      - primitives:
          - {variable: absolute, kind: dual_position, motion: [0.9807852804032304, 0, 0.19509032201612825, 0, 0, 0, 0, 0], gain: 5.0}
    hold_joints: [arm_left:5, arm_left:6, arm_right:5, arm_right:6]
    inverse: pinv
    duration_s: 4
    law: qp
