# Thesis §5.5.2, teleoperation: x_task = 1, the robot's hand reproduces the operator's through algorithm C.1
# (posture mimicking, r_inv = 1): the hand's motion since the phase began, in the torso's axes, moves the robot hand's
# reference from where it was. The Hoap-3 arm has 4 DOF: the reference's translation is tracked (kind position).
# Per move: wait until the operator's hand is there (in the tracker's frame), then the robot within 2 mm for 0.3 s.
name: hrc_teleoperation
phases:
  - name: operator ready
    levels:
      - primitives:
          - {variable: arm_right, kind: position, of: {variable: human, cooperation: {posture: mimicking, r_tv_m: [0.495085265174, 0.0496742177356, 0.0865978242899, 0.863089722525]}}, gain: 4}
    until: {measure: {variable: human, kind: position, target: [1, 0, 0, 0, 0, 0.462763627001, 0.239363768461, 1.09069729273]}, below: 0.005}
    timeout_s: 30
  - name: operator moves 1
    levels:
      - primitives:
          - {variable: arm_right, kind: position, of: {variable: human, cooperation: {posture: mimicking, r_tv_m: [0.495085265174, 0.0496742177356, 0.0865978242899, 0.863089722525]}}, gain: 4}
    until: {measure: {variable: human, kind: position, target: [1, 0, 0, 0, 0, 0.455190935432, 0.252311908961, 1.09069729273]}, below: 0.005}
    timeout_s: 30
  - name: robot follows 1
    levels:
      - primitives:
          - {variable: arm_right, kind: position, of: {variable: human, cooperation: {posture: mimicking, r_tv_m: [0.495085265174, 0.0496742177356, 0.0865978242899, 0.863089722525]}}, gain: 4}
    tolerance: 2.0e-3
    dwell_s: 0.3
    timeout_s: 10
  - name: operator moves 2
    levels:
      - primitives:
          - {variable: arm_right, kind: position, of: {variable: human, cooperation: {posture: mimicking, r_tv_m: [0.495085265174, 0.0496742177356, 0.0865978242899, 0.863089722525]}}, gain: 4}
    until: {measure: {variable: human, kind: position, target: [1, 0, 0, 0, 0, 0.451788519524, 0.232945000928, 1.10347799847]}, below: 0.005}
    timeout_s: 30
  - name: robot follows 2
    levels:
      - primitives:
          - {variable: arm_right, kind: position, of: {variable: human, cooperation: {posture: mimicking, r_tv_m: [0.495085265174, 0.0496742177356, 0.0865978242899, 0.863089722525]}}, gain: 4}
    tolerance: 2.0e-3
    dwell_s: 0.3
    timeout_s: 10
  - name: operator moves 3
    levels:
      - primitives:
          - {variable: arm_right, kind: position, of: {variable: human, cooperation: {posture: mimicking, r_tv_m: [0.495085265174, 0.0496742177356, 0.0865978242899, 0.863089722525]}}, gain: 4}
    until: {measure: {variable: human, kind: position, target: [1, 0, 0, 0, 0, 0.478844512954, 0.237183964302, 1.10341159809]}, below: 0.005}
    timeout_s: 30
  - name: robot follows 3
    levels:
      - primitives:
          - {variable: arm_right, kind: position, of: {variable: human, cooperation: {posture: mimicking, r_tv_m: [0.495085265174, 0.0496742177356, 0.0865978242899, 0.863089722525]}}, gain: 4}
    tolerance: 2.0e-3
    dwell_s: 0.3
    timeout_s: 10
