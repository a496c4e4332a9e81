<!-- The shared tabletop: floor, table (top surface at z = 0, TABLE_TOP_Z), lights and the front
     camera. Every scene includes it; the robot is attached by sim2d3d.robot at the origin. -->
<mujoco model="tabletop">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"/>
  <statistic center="0.4 0 0.2" extent="1.2"/>
  <visual>
    <headlight diffuse="0.5 0.5 0.5" ambient="0.35 0.35 0.35" specular="0 0 0"/>
    <global offwidth="1280" offheight="960"/>
    <quality shadowsize="2048"/>
  </visual>

  <default>
    <default class="scene">
      <geom group="0"/>
      <default class="scene_visual">
        <geom group="1" contype="0" conaffinity="0"/>
      </default>
    </default>
  </default>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.75 0.8 0.85" rgb2="0.45 0.5 0.55" width="256" height="256"/>
    <texture name="floor_tex" type="2d" builtin="checker" rgb1="0.32 0.33 0.35" rgb2="0.28 0.29 0.31"
             width="256" height="256"/>
    <material name="floor" texture="floor_tex" texrepeat="6 6" reflectance="0"/>
    <texture name="wood_tex" type="2d" builtin="flat" rgb1="0.62 0.5 0.38" width="64" height="64"
             mark="random" random="0.08" markrgb="0.55 0.44 0.33"/>
    <material name="table" texture="wood_tex" texrepeat="4 4" rgba="1 1 1 1"/>
    <material name="table_leg" rgba="0.35 0.3 0.25 1"/>
  </asset>

  <worldbody>
    <light name="key" pos="0.9 0.6 1.8" dir="-0.4 -0.3 -1" diffuse="0.6 0.6 0.6" castshadow="false"/>
    <light name="fill" pos="0.2 -1.0 1.5" dir="0.1 0.6 -1" diffuse="0.25 0.25 0.25" castshadow="false"/>
    <geom name="floor" class="scene" type="plane" size="3 3 0.05" pos="0 0 -0.75" material="floor"/>
    <!-- Table top surface at z = 0 (TABLE_TOP_Z). -->
    <body name="table" pos="0.35 0 0">
      <geom name="table_top" class="scene" type="box" size="0.55 0.6 0.02" pos="0 0 -0.02"
            material="table" friction="0.4 0.005 0.0001"/>
      <geom class="scene_visual" type="box" size="0.025 0.025 0.365" pos="0.5 0.55 -0.405" material="table_leg"/>
      <geom class="scene_visual" type="box" size="0.025 0.025 0.365" pos="0.5 -0.55 -0.405" material="table_leg"/>
      <geom class="scene_visual" type="box" size="0.025 0.025 0.365" pos="-0.5 0.55 -0.405" material="table_leg"/>
      <geom class="scene_visual" type="box" size="0.025 0.025 0.365" pos="-0.5 -0.55 -0.405" material="table_leg"/>
    </body>
    <!-- Third-person front camera, facing the robot across the table (Bridge/DROID-like view). -->
    <camera name="front" mode="fixed" fovy="52" pos="1.45 0.45 1.0" xyaxes="-0.3786 0.9255 0.0000 -0.5078 -0.2077 0.8360"/>
  </worldbody>
</mujoco>
