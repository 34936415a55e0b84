# A target only reachable with joint a3 (index 3) at -2.4 rad, beyond its lower limit (-2.094): the pose of
# q = [0.2, 0.5, -0.3, -2.4, 0.4, 0.8, 0.1] from kuka_arm.yaml's start (a3 = -1.2). With law: qp and joint limits
# in vector-field form the joint slows as it nears the limit, q̇ >= eta (q_min - q), and never crosses it.
# config/tasks/kuka_joint_limits_lock.yaml is the prioritized law's lock-at-horizon on the same target.
name: kuka_joint_limits
constraints:
  - {name: limits, kind: joint_limits, eta: 5}
phases:
  - name: settle
    law: qp
    levels:
      - primitives:
          - {variable: arm, kind: dual_position, hold: true}
    duration_s: 1.5   # a recorder that joins with the components sees the start
  - name: toward the limit
    law: qp
    levels:
      - primitives:
          - {variable: arm, kind: dual_position, gain: 2,
             target: [-0.24885193979589906, -0.26712578312183954, -0.9305304798787443, 0.028801980279060058,
                      -0.03207632925044844, 0.16973837338793338, -0.03706716651044383, 0.09954561780422977]}
    duration_s: 4
