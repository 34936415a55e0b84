# Example 3.9: pouring water with two arms. First the relative position brings the hands 8 cm closer: x_r = x_2* x_1
# starts at p_r ≈ (−0.02, −0.19, 0.01) m in hand 2's frame, and the reference x_r0 ⊗ p_y(+0.08) is 11 cm away.
# The absolute position is not controlled (any place in the arms' workspace will do). Then the relative dual
# position keeps the distance and tilts the bottle hand by 20° (x_r0 ⊗ r_y(20°)). 30° did not converge from this grasp (5.7 mm left after 30 s):
# the 8 arm joints run into their limits.
name: pouring_two_arm
phases:
  - name: bring the hands closer
    levels:
      - primitives:
          - {variable: relative, kind: position, motion: [1, 0, 0, 0, 0, 0, 0.04, 0], gain: 3.0}
    inverse: dls
    damping: 0.01
    tolerance: 1.0e-3
    dwell_s: 0.3
    timeout_s: 30
  - name: pour
    levels:
      - primitives:
          - {variable: relative, kind: dual_position, motion: [0.984807753012208, 0, 0.17364817766693033, 0, 0, 0, 0, 0], gain: 2.0}
    inverse: dls
    damping: 0.01
    tolerance: 2.0e-3
    dwell_s: 0.3
    timeout_s: 30
