<!-- maxinfo's ball in cup for ball_in_cup-catch, from dm_control's physical parameters
     (docs/theory.md §5.8): MuJoCo's default timestep (0.002 s, Euler), 10 physics steps per
     control step. A cup of five capsules (r .008) on slide joints cup_x, cup_z (damping 3,
     stiffness 20, motors x and z of gear 5, ctrl in [-1, 1]) at z .6; a ball (sphere r .025) on
     slide joints ball_x, ball_z at z .2, tied to the cup's bottom site by a spatial tendon of
     length at most .3. The target site is the box inside the cup (half-sizes .05 .006 .05). -->
<mujoco model="ball in cup">
  <default>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="5"/>
    <default class="cup">
      <joint type="slide" damping="3" stiffness="20"/>
      <geom type="capsule" size="0.008"/>
    </default>
  </default>
  <worldbody>
    <light name="light" directional="true" diffuse="0.6 0.6 0.6" pos="0 0 2"
           specular="0.3 0.3 0.3"/>
    <geom name="ground" type="plane" pos="0 0 0" size="0.6 0.2 10"/>
    <!-- cameras as dm_control's (the first one is the video default) -->
    <camera name="cam0" pos="0 -1 0.8" xyaxes="1 0 0 0 1 2"/>
    <camera name="cam1" pos="0 -1 0.4" xyaxes="1 0 0 0 0 1"/>
    <body name="cup" pos="0 0 0.6" childclass="cup">
      <joint name="cup_x" axis="1 0 0"/>
      <joint name="cup_z" axis="0 0 1"/>
      <geom name="cup_part_0" fromto="-0.05 0 0 -0.05 0 -0.075"/>
      <geom name="cup_part_1" fromto="-0.05 0 -0.075 -0.025 0 -0.1"/>
      <geom name="cup_part_2" fromto="-0.025 0 -0.1 0.025 0 -0.1"/>
      <geom name="cup_part_3" fromto="0.025 0 -0.1 0.05 0 -0.075"/>
      <geom name="cup_part_4" fromto="0.05 0 -0.075 0.05 0 0"/>
      <site name="cup" pos="0 0 -0.108" size="0.005"/>
      <site name="target" type="box" pos="0 0 -0.05" size="0.05 0.006 0.05" group="4"/>
    </body>
    <body name="ball" pos="0 0 0.2">
      <joint name="ball_x" type="slide" axis="1 0 0"/>
      <joint name="ball_z" type="slide" axis="0 0 1"/>
      <geom name="ball" type="sphere" size="0.025" rgba="0.7 0.5 0.3 1"/>
      <site name="ball" size="0.005"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="x" joint="cup_x"/>
    <motor name="z" joint="cup_z"/>
  </actuator>
  <tendon>
    <spatial name="string" limited="true" range="0 0.3" width="0.003">
      <site site="ball"/>
      <site site="cup"/>
    </spatial>
  </tendon>
</mujoco>
