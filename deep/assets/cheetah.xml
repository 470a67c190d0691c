<!-- maxinfo's planar cheetah for cheetah-run, from dm_control's cheetah (docs/theory.md §5.8):
     Euler at 0.01 s, total mass 14 kg (settotalmass), 9 DoF in qpos order rootx (slide x), rootz
     (slide z), rooty (hinge y), then the hinges bthigh, bshin, bfoot, fthigh, fshin, ffoot (class
     cheetah: axis y, limited, armature .1, damping .01, stiffness 8, overridden per joint);
     capsules of radius .046 whose geoms collide with each other and the ground (contype and
     conaffinity 1, friction .4 .1 .1; the ground keeps MuJoCo's default friction 1 .005 .0001,
     so contacts with it take friction 1), motors of gear 120 / 90 / 60 / 90 / 60 / 30 with
     ctrlrange [-1, 1], and a subtreelinvel sensor on the torso (the run reward reads its x).
     Angles in degrees, as dm_control's file: joint ranges bthigh [-30, 60], bshin [-50, 50],
     bfoot [-230, 50], fthigh [-57, .4], fshin [-70, 50], ffoot [-28, 28] with stiffness/damping
     240/6, 180/4.5, 120/3, 180/4.5, 120/3, 60/1.5. -->
<mujoco model="cheetah">
  <compiler settotalmass="14"/>
  <default>
    <default class="cheetah">
      <joint limited="true" damping="0.01" armature="0.1" stiffness="8" type="hinge"
             axis="0 1 0"/>
      <geom contype="1" conaffinity="1" condim="3" friction="0.4 0.1 0.1"/>
    </default>
    <default class="free">
      <joint limited="false" damping="0" armature="0" stiffness="0"/>
    </default>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>
  <statistic center="0 0 0.7" extent="2"/>
  <option timestep="0.01"/>
  <worldbody>
    <geom name="ground" type="plane" conaffinity="1" pos="98 0 0" size="100 0.8 0.5"/>
    <body name="torso" pos="0 0 0.7" childclass="cheetah">
      <light name="light" pos="0 0 2" mode="trackcom"/>
      <!-- tracking cameras as dm_control's (the first one is the video default) -->
      <camera name="side" pos="0 -3 0" quat="0.707 0.707 0 0" mode="trackcom"/>
      <camera name="back" pos="-1.8 -1.3 0.8" xyaxes="0.45 -0.9 0 0.3 0.15 0.94" mode="trackcom"/>
      <joint name="rootx" type="slide" axis="1 0 0" class="free"/>
      <joint name="rootz" type="slide" axis="0 0 1" class="free"/>
      <joint name="rooty" type="hinge" axis="0 1 0" class="free"/>
      <geom name="torso" type="capsule" fromto="-0.5 0 0 0.5 0 0" size="0.046"/>
      <geom name="head" type="capsule" pos="0.6 0 0.1" euler="0 50 0" size="0.046 0.15"/>
      <body name="bthigh" pos="-0.5 0 0">
        <joint name="bthigh" range="-30 60" stiffness="240" damping="6"/>
        <geom name="bthigh" type="capsule" pos="0.1 0 -0.13" euler="0 -218 0" size="0.046 0.145"/>
        <body name="bshin" pos="0.16 0 -0.25">
          <joint name="bshin" range="-50 50" stiffness="180" damping="4.5"/>
          <geom name="bshin" type="capsule" pos="-0.14 0 -0.07" euler="0 -116 0"
                size="0.046 0.15"/>
          <body name="bfoot" pos="-0.28 0 -0.14">
            <joint name="bfoot" range="-230 50" stiffness="120" damping="3"/>
            <geom name="bfoot" type="capsule" pos="0.03 0 -0.097" euler="0 -15 0"
                  size="0.046 0.094"/>
          </body>
        </body>
      </body>
      <body name="fthigh" pos="0.5 0 0">
        <joint name="fthigh" range="-57 0.40" stiffness="180" damping="4.5"/>
        <geom name="fthigh" type="capsule" pos="-0.07 0 -0.12" euler="0 30 0" size="0.046 0.133"/>
        <body name="fshin" pos="-0.14 0 -0.24">
          <joint name="fshin" range="-70 50" stiffness="120" damping="3"/>
          <geom name="fshin" type="capsule" pos="0.065 0 -0.09" euler="0 -34 0"
                size="0.046 0.106"/>
          <body name="ffoot" pos="0.13 0 -0.18">
            <joint name="ffoot" range="-28 28" stiffness="60" damping="1.5"/>
            <geom name="ffoot" type="capsule" pos="0.045 0 -0.07" euler="0 -34 0"
                  size="0.046 0.07"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <sensor>
    <subtreelinvel name="torso_subtreelinvel" body="torso"/>
  </sensor>
  <actuator>
    <motor name="bthigh" joint="bthigh" gear="120"/>
    <motor name="bshin" joint="bshin" gear="90"/>
    <motor name="bfoot" joint="bfoot" gear="60"/>
    <motor name="fthigh" joint="fthigh" gear="90"/>
    <motor name="fshin" joint="fshin" gear="60"/>
    <motor name="ffoot" joint="ffoot" gear="30"/>
  </actuator>
</mujoco>
