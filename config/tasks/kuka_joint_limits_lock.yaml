# kuka_joint_limits with the prioritized law: a joint that would reach its limit within the planner's
# limit_horizon_s (0.1 s) is locked for the cycle — the comparison for the vector-field form.
name: kuka_joint_limits_lock
phases:
  - name: settle
    levels:
      - primitives:
          - {variable: arm, kind: dual_position, hold: true}
    duration_s: 1.5   # a recorder that joins with the components sees the start
  - name: toward the limit
    levels:
      - primitives:
          - {variable: arm, kind: dual_position, gain: 2,
             target: [-0.24885193979589906, -0.26712578312183954, -0.9305304798787443, 0.028801980279060058,
                      -0.03207632925044844, 0.16973837338793338, -0.03706716651044383, 0.09954561780422977]}
    duration_s: 4
