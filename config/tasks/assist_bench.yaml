# Benchmark task (duet bench components --planner config/planner/assist_bench.yaml): hold the hands' relative
# pose (level 1) while carrying the absolute position towards a point 10 m ahead (level 2) — never reached within
# the 14 s timeout, so the planner runs its full 17-DOF cycle all along.
name: assist_bench
phases:
  - name: carry far
    levels:
      - primitives:
          - {variable: relative, kind: dual_position, hold: true, gain: 4.0}
      - primitives:
          - {variable: absolute, kind: position, motion: [1, 0, 0, 0, 0, 5.0, 0, 0], gain: 1.0}
    inverse: dls
    timeout_s: 14
