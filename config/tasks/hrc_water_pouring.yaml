# Thesis §5.5.1, water pouring: x_task = x_R* x_H with p_task = 0.01 î − 0.05 ĵ, r_task = r_{x,π} r_{z,−π/4} (table 6).
# The robot law (5.2) on the Hoap-3 right arm, θ̇_R = J_R⁺ K vec(x_H x_task* − x_R); the person is tracked only.
# Per spot: wait until the glass is there (within 1 cm), then reach it: ‖vec(x_H x_task* − x_R)‖ < 5e-3 for 0.3 s.
name: hrc_water_pouring
poses:
  - {name: x_task, value: [5.65713056144e-17, 0.923879532511, 0.382683432365, -2.34326020266e-17, 0.00494768814657, 8.68671578738e-19, -1.29711963023e-18, 0.0250104054746]}
phases:
  - name: glass at spot 1
    inverse: pinv
    levels:
      - primitives:
          - {variable: arm_right, of: {variable: human, pose: x_task, conjugate: true}, gain: 4}
    until: {measure: {variable: human, kind: position, target: [1, 0, 0, 0, 0, 0.120186516287, -0.0220100866336, -0.0116124778952]}, below: 0.01}
    timeout_s: 30
  - name: pour at spot 1
    inverse: pinv
    levels:
      - primitives:
          - {variable: arm_right, of: {variable: human, pose: x_task, conjugate: true}, gain: 4}
    tolerance: 5.0e-3
    dwell_s: 0.3
    timeout_s: 10
  - name: glass at spot 2
    inverse: pinv
    levels:
      - primitives:
          - {variable: arm_right, of: {variable: human, pose: x_task, conjugate: true}, gain: 4}
    until: {measure: {variable: human, kind: position, target: [1, 0, 0, 0, 0, 0.0680425947007, 0.00572336605739, 0.0610618811089]}, below: 0.01}
    timeout_s: 30
  - name: pour at spot 2
    inverse: pinv
    levels:
      - primitives:
          - {variable: arm_right, of: {variable: human, pose: x_task, conjugate: true}, gain: 4}
    tolerance: 5.0e-3
    dwell_s: 0.3
    timeout_s: 10
  - name: glass at spot 3
    inverse: pinv
    levels:
      - primitives:
          - {variable: arm_right, of: {variable: human, pose: x_task, conjugate: true}, gain: 4}
    until: {measure: {variable: human, kind: position, target: [1, 0, 0, 0, 0, 0.128097412566, -0.0354848617045, -0.00880661989749]}, below: 0.01}
    timeout_s: 30
  - name: pour at spot 3
    inverse: pinv
    levels:
      - primitives:
          - {variable: arm_right, of: {variable: human, pose: x_task, conjugate: true}, gain: 4}
    tolerance: 5.0e-3
    dwell_s: 0.3
    timeout_s: 10
  - name: glass at spot 4
    inverse: pinv
    levels:
      - primitives:
          - {variable: arm_right, of: {variable: human, pose: x_task, conjugate: true}, gain: 4}
    until: {measure: {variable: human, kind: position, target: [1, 0, 0, 0, 0, 0.0968544818798, -0.0163855389595, 0.0461918944996]}, below: 0.01}
    timeout_s: 30
  - name: pour at spot 4
    inverse: pinv
    levels:
      - primitives:
          - {variable: arm_right, of: {variable: human, pose: x_task, conjugate: true}, gain: 4}
    tolerance: 5.0e-3
    dwell_s: 0.3
    timeout_s: 10
