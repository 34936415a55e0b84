# The task of pouring water with the mobile manipulator (table 4).
# Reaching: the absolute position goes to a spot defined relative to the person — 0.5 m in front of them at the
# height of the robot's hands (the tracked hand frame ⊗ offset; the hand is 0.3 m ahead of the person) — with every
# DOF, while the relative position brings the hands 8 cm closer (x_r = x_2* x_1: hand 1 sits along +y of hand 2's frame) (its Jacobian has non-zero columns only for
# the arms, the 0 blocks of table 4). The reference follows the person: when they walk, the robot follows without
# any change to the task. Filling the glass: the relative dual position tilts the bottle hand by 30° about the
# relative frame's y axis keeping the hands' distance (ex. 3.9), with the arms only.
name: mobile_pouring
phases:
  - name: reaching
    levels:
      - primitives:
          - {variable: absolute, kind: position, gain: 1.0, feedforward: true,
             from: {instance: human, part: hand, offset: [1, 0, 0, 0, 0, 0.1, 0, -0.02]}}
          - {variable: relative, kind: position, motion: [1, 0, 0, 0, 0, 0, 0.04, 0], gain: 2.0}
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
    inverse: dls
    damping: 0.01
    tolerance: 2.0e-3
    dwell_s: 0.3
    timeout_s: 30
