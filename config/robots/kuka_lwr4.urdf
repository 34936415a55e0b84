<?xml version="1.0"?>
<!-- KUKA LWR 4 built so that link frames coincide with the standard D-H frames of thesis table 8:
     joint i+1's origin is p_z(d_i) r_x(alpha_i) of D-H row i; every joint turns about its z axis. -->
<robot name="kuka_lwr4">
  <link name="lwr4_base"/>
  <link name="lwr4_link1"/> <link name="lwr4_link2"/> <link name="lwr4_link3"/> <link name="lwr4_link4"/>
  <link name="lwr4_link5"/> <link name="lwr4_link6"/> <link name="lwr4_link7"/> <link name="lwr4_tool"/>
  <joint name="a1" type="revolute"><parent link="lwr4_base"/><child link="lwr4_link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-2.967" upper="2.967" effort="176" velocity="1.92"/></joint>
  <joint name="a2" type="revolute"><parent link="lwr4_link1"/><child link="lwr4_link2"/>
    <origin xyz="0 0 0.31" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-2.094" upper="2.094" effort="176" velocity="1.92"/></joint>
  <joint name="e1" type="revolute"><parent link="lwr4_link2"/><child link="lwr4_link3"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-2.967" upper="2.967" effort="100" velocity="2.23"/></joint>
  <joint name="a3" type="revolute"><parent link="lwr4_link3"/><child link="lwr4_link4"/>
    <origin xyz="0 0 0.4" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-2.094" upper="2.094" effort="100" velocity="2.23"/></joint>
  <joint name="a4" type="revolute"><parent link="lwr4_link4"/><child link="lwr4_link5"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-2.967" upper="2.967" effort="100" velocity="3.56"/></joint>
  <joint name="a5" type="revolute"><parent link="lwr4_link5"/><child link="lwr4_link6"/>
    <origin xyz="0 0 0.39" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-2.094" upper="2.094" effort="38" velocity="3.21"/></joint>
  <joint name="a6" type="revolute"><parent link="lwr4_link6"/><child link="lwr4_link7"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-2.967" upper="2.967" effort="38" velocity="3.21"/></joint>
  <joint name="tool" type="fixed"><parent link="lwr4_link7"/><child link="lwr4_tool"/>
    <origin xyz="0 0 0" rpy="0 0 0"/></joint>
</robot>
