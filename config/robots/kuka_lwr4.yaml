# KUKA LWR 4, standard D-H (thesis table 8, after Giordano 2007). Limits from KUKA's LWR 4+ data sheet.
name: kuka_lwr4
dh:
  convention: standard
  theta: [0, 0, 0, 0, 0, 0, 0]
  d:     [0.31, 0, 0.4, 0, 0.39, 0, 0]
  a:     [0, 0, 0, 0, 0, 0, 0]
  alpha: [pi/2, -pi/2, -pi/2, pi/2, pi/2, -pi/2, 0]
limits:
  lower:    [-2.967, -2.094, -2.967, -2.094, -2.967, -2.094, -2.967]
  upper:    [ 2.967,  2.094,  2.967,  2.094,  2.967,  2.094,  2.967]
  velocity: [1.92, 1.92, 2.23, 2.23, 3.56, 3.21, 3.21]
joint_names: [a1, a2, e1, a3, a4, a5, a6]
