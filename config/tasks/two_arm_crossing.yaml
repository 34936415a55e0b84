# Two arms swap sides in front of the torso: each hand goes to where the other's side is, 0.16 m past the middle,
# nearly at the same height, so the straight ways of the hands pass their forearms through each other
# (config/tasks/two_arm_crossing_unconstrained.yaml: 5 mm apart). A hard constraint keeps the forearms — each the
# segment from its elbow frame (published by the arm) to its tip — at least 0.05 m apart; the hands' positions are
# one level, so the arms use their redundancy (elbows up and down) to pass each other.
name: two_arm_crossing
constraints:
  - {name: forearms_apart, shape: segment, robot: {subsystem: arm_left, frame: elbow}, other: {subsystem: arm_right, frame: elbow}, d_safe: 0.05, eta: 10}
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
