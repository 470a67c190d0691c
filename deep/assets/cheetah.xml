<!-- maxinfo's planar half-cheetah for cheetah-run, from dm_control's physical parameters
     (docs/theory.md §5.8): Euler at 0.01 s, total mass 14 kg (settotalmass), 9 DoF in qpos order
     rootx (slide x), rootz (slide z), rooty (hinge y), then the hinges bthigh, bshin, bfoot,
     fthigh, fshin, ffoot (class cheetah: axis y, limited, armature .1, damping .01, stiffness 8,
     overridden per joint), capsules of radius .046 with friction .4 .1 .1, motors of gear
     120 / 90 / 60 / 90 / 60 / 30 with ctrlrange [-1, 1], and dm_control's subtreelinvel sensor
     on the torso (the run reward reads its x).
     The notes do not give dm_control's link dimensions or joint ranges, so these are the classic
     half-cheetah ones (torso capsule -.5..+.5 m at height .7 with a head capsule; thigh/shin/foot
     capsule placements, joint ranges in radians and per-joint stiffness/damping as in the
     well-known half-cheetah model): bthigh [-.52, 1.05] 240/6, bshin [-.785, .785] 180/4.5,
     bfoot [-.4, .785] 120/3, fthigh [-1, .7] 180/4.5, fshin [-1.2, .87] 120/3, ffoot [-.5, .5]
     60/1.5 (stiffness/damping). Also as there: body geoms collide with the ground only
     (contype 1, conaffinity 0). MuJoCo's default joint-limit solver parameters. -->
<mujoco model="cheetah">
  <compiler angle="radian" settotalmass="14"/>
  <option timestep="0.01"/>
  <default>
    <default class="cheetah">
      <joint type="hinge" axis="0 1 0" limited="true" armature="0.1" damping="0.01"
             stiffness="8"/>
      <geom type="capsule" contype="1" conaffinity="0" condim="3" friction="0.4 0.1 0.1"/>
    </default>
    <default class="root">
      <joint limited="false" armature="0" damping="0" stiffness="0"/>
    </default>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>
  <worldbody>
    <light name="light" pos="0 0 4" dir="0 0 -1" mode="trackcom"/>
    <geom name="ground" type="plane" size="200 1 0.1" contype="1" conaffinity="1" condim="3"
          friction="0.4 0.1 0.1"/>
    <body name="torso" pos="0 0 0.7" childclass="cheetah">
      <!-- tracking cameras as dm_control's (the first one is the video default) -->
      <camera name="side" pos="0 -3 0" quat="0.707 0.707 0 0" mode="trackcom"/>
      <camera name="back" pos="-1.8 -1.3 0.8" xyaxes="0.45 -0.9 0 0.3 0.15 0.94" mode="trackcom"/>
      <joint name="rootx" class="root" type="slide" axis="1 0 0"/>
      <joint name="rootz" class="root" type="slide" axis="0 0 1"/>
      <joint name="rooty" class="root" type="hinge" axis="0 1 0"/>
      <geom name="torso" fromto="-0.5 0 0 0.5 0 0" size="0.046"/>
      <geom name="head" pos="0.6 0 0.1" axisangle="0 1 0 0.87" size="0.046 0.15"/>
      <body name="bthigh" pos="-0.5 0 0">
        <joint name="bthigh" range="-0.52 1.05" stiffness="240" damping="6"/>
        <geom name="bthigh" pos="0.1 0 -0.13" axisangle="0 1 0 -3.8" size="0.046 0.145"/>
        <body name="bshin" pos="0.16 0 -0.25">
          <joint name="bshin" range="-0.785 0.785" stiffness="180" damping="4.5"/>
          <geom name="bshin" pos="-0.14 0 -0.07" axisangle="0 1 0 -2.03" size="0.046 0.15"/>
          <body name="bfoot" pos="-0.28 0 -0.14">
            <joint name="bfoot" range="-0.4 0.785" stiffness="120" damping="3"/>
            <geom name="bfoot" pos="0.03 0 -0.097" axisangle="0 1 0 -0.27" size="0.046 0.094"/>
          </body>
        </body>
      </body>
      <body name="fthigh" pos="0.5 0 0">
        <joint name="fthigh" range="-1 0.7" stiffness="180" damping="4.5"/>
        <geom name="fthigh" pos="-0.07 0 -0.12" axisangle="0 1 0 0.52" size="0.046 0.133"/>
        <body name="fshin" pos="-0.14 0 -0.24">
          <joint name="fshin" range="-1.2 0.87" stiffness="120" damping="3"/>
          <geom name="fshin" pos="0.065 0 -0.09" axisangle="0 1 0 -0.6" size="0.046 0.106"/>
          <body name="ffoot" pos="0.13 0 -0.18">
            <joint name="ffoot" range="-0.5 0.5" stiffness="60" damping="1.5"/>
            <geom name="ffoot" pos="0.045 0 -0.07" axisangle="0 1 0 -0.6" size="0.046 0.07"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="bthigh" joint="bthigh" gear="120"/>
    <motor name="bshin" joint="bshin" gear="90"/>
    <motor name="bfoot" joint="bfoot" gear="60"/>
    <motor name="fthigh" joint="fthigh" gear="90"/>
    <motor name="fshin" joint="fshin" gear="60"/>
    <motor name="ffoot" joint="ffoot" gear="30"/>
  </actuator>
  <sensor>
    <subtreelinvel name="torso_subtreelinvel" body="torso"/>
  </sensor>
</mujoco>
