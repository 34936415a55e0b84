<!-- Examples 3.4-3.5 under physics: a 1 m, 0.5 kg broom held by the two LWR 4 of the broom scenario. Duet generates
     the robot (duet_robot.xml: bodies, joint servos, the grasp welds) from config/worlds/broom.yaml and places the
     broom between the hands at the start. -->
<mujoco model="broom">
  <compiler angle="radian"/>
  <option timestep="0.001" gravity="0 0 -9.81" integrator="implicit"/>
  <include file="duet_robot.xml"/>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="3 3 0.1" pos="0 0 -1.0" rgba="0.8 0.8 0.8 1" contype="2" conaffinity="1"/>
    <!-- The stick along the broom frame's x axis (the line through both hands), centred between them. -->
    <body name="broom">
      <freejoint name="broom"/>
      <geom name="stick" type="capsule" fromto="-0.5 0 0 0.5 0 0" size="0.015" mass="0.5" rgba="0.6 0.4 0.2 1"
            contype="2" conaffinity="1"/>
    </body>
  </worldbody>
</mujoco>
