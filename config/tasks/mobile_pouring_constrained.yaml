# mobile_pouring (table 4) with law: qp and constraints (docs/constraints.md): both hands and elbows above a table
# top and the base off a wall ahead (it stops where the wall allows, 2.4 mm short of where the unconstrained run ends).
name: mobile_pouring_constrained
constraints:
  # A table top at z = 0.78 m: both hands at least 2 cm above it ...
  - {name: left_hand_above_table, robot: {subsystem: arm_left}, other: {point: [0, 0, 0.78]}, shape: plane, d_safe: 0.02, eta: 5}
  - {name: right_hand_above_table, robot: {subsystem: arm_right}, other: {point: [0, 0, 0.78]}, shape: plane, d_safe: 0.02, eta: 5}
  # ... and both elbows (frames the arms publish: config/components/mobile_pouring/arm_*.yaml; unconstrained the
  # left one sinks to 0.795 m).
  - {name: left_elbow_above_table, robot: {subsystem: arm_left, frame: elbow}, other: {point: [0, 0, 0.78]}, shape: plane, d_safe: 0.02, eta: 5}
  - {name: right_elbow_above_table, robot: {subsystem: arm_right, frame: elbow}, other: {point: [0, 0, 0.78]}, shape: plane, d_safe: 0.02, eta: 5}
  # A wall ahead, at x = 2.37 m: the base's origin at least 0.3 m from it (unconstrained the base ends at x = 2.072 m).
  - {name: base_off_wall, robot: {subsystem: base}, other: {point: [2.37, 0, 0], axis: [-1, 0, 0]}, shape: plane, d_safe: 0.3, eta: 5}
phases:
  - name: reaching
    levels:
      - primitives:
          - {variable: absolute, kind: position, gain: 1.0, feedforward: true,
             from: {instance: human, part: hand, offset: [1, 0, 0, 0, 0, 0.1, 0, -0.02]}}
          - {variable: relative, kind: position, motion: [1, 0, 0, 0, 0, 0, 0.04, 0], gain: 2.0}
    law: qp
    inverse: dls
    damping: 0.05
    tolerance: 0.01
    dwell_s: 1.0
    timeout_s: 90
  - name: filling the glass
    levels:
      - primitives:
          - {variable: relative, kind: dual_position, motion: [0.9659258262890683, 0, 0.25881904510252074, 0, 0, 0, 0, 0], gain: 2.0}
    move: [arm_left, arm_right]
    law: qp
    inverse: dls
    damping: 0.01
    tolerance: 2.0e-3
    dwell_s: 0.3
    timeout_s: 30
