# two_arm_crossing without its constraint (config/tasks/two_arm_crossing.yaml): the same targets; the forearms pass
# through each other.
name: two_arm_crossing_unconstrained
phases:
  - name: swap sides
    law: qp
    levels:
      - primitives:
          - {variable: arm_left, kind: position, target: [1, 0, 0, 0, 0, -0.275, -0.08, 0.212], gain: 2}
          - {variable: arm_right, kind: position, target: [1, 0, 0, 0, 0, -0.275, 0.08, 0.207], gain: 2}
    tolerance: 5.0e-3
    dwell_s: 0.2
    timeout_s: 20
