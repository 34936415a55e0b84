# Example 3.2: one KUKA LWR 4 to a dual-position set-point (the pose of q = [-0.6 0.9 0.4 -0.6 -0.5 1.1 -0.7]).
# The planner runs the continuous law (3.53) with ẋ_d = 0: q̇ = J† K vec(x_d − x), K = gain (1/s).
name: kuka_setpoint
phases:
  - name: reach the set-point
    levels:
      - primitives:
          - variable: arm
            kind: dual_position
            target: [0.19562818148158748, 0.17029148803731647, -0.9393207781324916, -0.22451480904567012,
                     0.27020912710035555, 0.18527156914315918, 0.012838337084766241, 0.32225658023146025]
            gain: 3.0
    inverse: dls
    damping: 0.01
    tolerance: 2.0e-3
    dwell_s: 0.2
    timeout_s: 40
