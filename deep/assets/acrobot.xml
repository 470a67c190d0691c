<!-- maxinfo's acrobot for the acrobot tasks, from dm_control's physical parameters (docs/theory.md
     §5.8; Coulom's model): RK4 at 0.01 s, constraints off, joint damping .05; two 1 kg capsules
     of length 1 (radii .05 and .049), the upper arm hinged at z 2 (shoulder, unactuated), the
     lower at the upper's end (elbow, motor gear 2, ctrl in [-1, 1]); qpos = 0 is straight up,
     with the tip site at z 4 on the target site (r .2). The upper arm's decoration cylinder is
     massless. -->
<mujoco model="acrobot">
  <compiler angle="radian"/>
  <option timestep="0.01" integrator="RK4">
    <flag constraint="disable" energy="enable"/>
  </option>
  <default>
    <joint damping="0.05"/>
    <geom type="capsule" mass="1"/>
  </default>
  <worldbody>
    <light name="light" pos="0 0 6"/>
    <geom name="floor" type="plane" size="3 3 0.2"/>
    <site name="target" type="sphere" pos="0 0 4" size="0.2" rgba="0.6 0.3 0.3 0.6" group="3"/>
    <!-- cameras as dm_control's (the first one is the video default) -->
    <camera name="fixed" pos="0 -6 2" zaxis="0 -1 0"/>
    <camera name="lookat" mode="targetbodycom" target="upper_arm" pos="0 -2 3"/>
    <body name="upper_arm" pos="0 0 2">
      <joint name="shoulder" type="hinge" axis="0 1 0"/>
      <geom name="upper_arm_decoration" type="cylinder" fromto="0 -0.06 0 0 0.06 0" size="0.051"
            mass="0"/>
      <geom name="upper_arm" fromto="0 0 0 0 0 1" size="0.05"/>
      <body name="lower_arm" pos="0 0 1">
        <joint name="elbow" type="hinge" axis="0 1 0"/>
        <geom name="lower_arm" fromto="0 0 0 0 0 1" size="0.049"/>
        <site name="tip" pos="0 0 1" size="0.01"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="elbow" joint="elbow" gear="2" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
