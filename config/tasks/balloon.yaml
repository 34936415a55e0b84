# Example 3.8: grab a balloon with both arms. Closing the arms is a matter of the distance between the hands, not
# of where one hand is w.r.t. the other, so the relative *distance* is controlled (table 2; ‖p_r‖ from 18.7 cm to
# 12 cm), and the hands' orientation is left free. Then the balloon is lifted 4 cm (absolute position, second
# level) while the distance is kept (first level, prioritized 3.57).
name: balloon
phases:
  - name: close the arms
    levels:
      - primitives:
          - {variable: relative, kind: distance, target: [1, 0, 0, 0, 0, 0, 0.06, 0], gain: 3.0}
    inverse: dls
    damping: 0.01
    tolerance: 1.0e-4     # on ‖p_r‖² (m²): 0.12² ± 1e-4 ≈ ±0.4 mm
    dwell_s: 0.3
    timeout_s: 30
  - name: lift the balloon
    levels:
      - primitives:
          - {variable: relative, kind: distance, hold: true, gain: 3.0}
      - primitives:
          - {variable: absolute, kind: position, motion: [1, 0, 0, 0, 0, 0, 0, 0.02], gain: 2.0}
    inverse: dls
    damping: 0.01
    tolerance: 2.0e-3
    dwell_s: 0.3
    timeout_s: 30
