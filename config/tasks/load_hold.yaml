# The load bench's task (`duet bench load`, issue #17): hold the grasp and the carried pose for an hour — a planner
# that commands every subsystem every cycle for as long as the measurement lasts.
name: load_hold
phases:
  - name: hold
    levels:
      - primitives:
          - {variable: relative, kind: dual_position, hold: true, gain: 4.0}
      - primitives:
          - {variable: absolute, kind: dual_position, hold: true, gain: 1.0}
    inverse: dls
    duration_s: 3600
