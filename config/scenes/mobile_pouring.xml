<!-- Sections 4.3-4.4 under physics: the chapter-4 robot (differential base, 2-DOF torso, two Hoap-3 arms; generated
     as duet_robot.xml from config/worlds/mobile_pouring.yaml) with a bottle in the left hand and a glass in the right,
     each welded to its hand. The person is the tracker's (human_perception), not a body of this world. -->
<mujoco model="mobile_pouring">
  <compiler angle="radian"/>
  <option timestep="0.001" gravity="0 0 -9.81" integrator="implicit"/>
  <include file="duet_robot.xml"/>
  <worldbody>
    <light pos="0 0 4" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="10 10 0.1" rgba="0.8 0.8 0.8 1" contype="2" conaffinity="1"/>
    <body name="bottle">
      <freejoint name="bottle"/>
      <geom name="bottle" type="cylinder" size="0.025 0.06" mass="0.15" rgba="0.3 0.5 0.9 0.8" contype="2" conaffinity="1"/>
    </body>
    <body name="glass">
      <freejoint name="glass"/>
      <geom name="glass" type="cylinder" size="0.03 0.04" mass="0.05" rgba="0.9 0.9 0.9 0.6" contype="2" conaffinity="1"/>
    </body>
  </worldbody>
</mujoco>
