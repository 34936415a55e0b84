# The same KUKA LWR 4 as kuka_lwr4.yaml, cut out of a URDF (tests prove the two agree).
name: kuka_lwr4_urdf
urdf:
  file: kuka_lwr4.urdf
  base_link: lwr4_base
  tip_link: lwr4_tool
