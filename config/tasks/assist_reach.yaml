# The ASSIST-like robot carries an object held in both hands 0.3 m forward: the relative pose of the hands is
# held first (level 1), the absolute position moves by x_a0 ⊗ (translation 0.3 m along x) (level 2), with the
# whole body — differential base (wheel rates), torso and both arms: 17 DOF composed from their published states.
name: assist_reach
phases:
  - name: carry forward
    levels:
      - primitives:
          - {variable: relative, kind: dual_position, hold: true, gain: 4.0}
      - primitives:
          - {variable: absolute, kind: position, motion: [1, 0, 0, 0, 0, 0.15, 0, 0], gain: 2.0}
    inverse: dls
    damping: 0.01
    tolerance: 3.0e-3
    dwell_s: 0.2
    timeout_s: 60
