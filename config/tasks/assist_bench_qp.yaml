# assist_bench with `law: qp` (duet_bench_qp): the same two levels, each one QP with the joints' bounds.
name: assist_bench_qp
phases:
  - name: carry far
    levels:
      - primitives:
          - {variable: relative, kind: dual_position, hold: true, gain: 4.0}
      - primitives:
          - {variable: absolute, kind: position, motion: [1, 0, 0, 0, 0, 5.0, 0, 0], gain: 1.0}
    inverse: dls
    timeout_s: 14
    law: qp
