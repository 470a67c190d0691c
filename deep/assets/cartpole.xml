<!-- maxinfo's cart-pole for the cartpole tasks, from dm_control's physical parameters
     (docs/theory.md §5.8): RK4 at 0.01 s, a 1 kg cart (box half-sizes .2 .15 .1) on a limited
     slider (+-1.8 m, solreflimit .08 1, damping 5e-4), one 0.1 kg capsule pole (length 1,
     r .045) on hinge_1 (damping 2e-6), qpos = (x, theta), theta = 0 upright. Motor gear 10. -->
<mujoco model="cartpole">
  <compiler angle="radian"/>
  <option timestep="0.01" integrator="RK4">
    <flag contact="disable" energy="enable"/>
  </option>
  <default>
    <default class="pole">
      <joint type="hinge" axis="0 1 0" damping="2e-6" limited="false"/>
      <geom type="capsule" fromto="0 0 0 0 0 1" size="0.045" mass="0.1"/>
    </default>
  </default>
  <worldbody>
    <light name="light" pos="0 0 6"/>
    <!-- cameras as dm_control's (the first one is the video default) -->
    <camera name="fixed" pos="0 -4 1" zaxis="0 -1 0"/>
    <camera name="lookatcart" mode="targetbody" target="cart" pos="0 -2 2"/>
    <geom name="floor" type="plane" pos="0 0 -0.05" size="4 4 0.2"/>
    <geom name="rail1" type="capsule" pos="0 0.07 1" zaxis="1 0 0" size="0.02 2"/>
    <geom name="rail2" type="capsule" pos="0 -0.07 1" zaxis="1 0 0" size="0.02 2"/>
    <body name="cart" pos="0 0 1">
      <joint name="slider" type="slide" axis="1 0 0" limited="true" range="-1.8 1.8"
             solreflimit="0.08 1" damping="5e-4"/>
      <geom name="cart" type="box" size="0.2 0.15 0.1" mass="1"/>
      <body name="pole_1" childclass="pole">
        <joint name="hinge_1"/>
        <geom name="pole_1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="slide" joint="slider" gear="10" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
