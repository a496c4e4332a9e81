<!--
  Franka Emika Panda + Franka Hand, authored for sim2d3d from primitive geoms.

  Kinematics, joint ranges, masses, actuator gains/forceranges, the gripper tendon/equality and the
  home keyframe follow the published facts in shared/reference/panda_kinematics.md (as given by
  MuJoCo Menagerie's franka_emika_panda, Apache-2.0, derived from franka_ros). Geometry, inertia
  tensors and centres of mass are our own approximations (solid primitives scaled to the published
  link masses). Conventions: visual geoms group 2 (no contact), collision geoms group 3; site `tcp`
  sits between the fingertip pads, its z axis is the approach direction.
-->
<mujoco model="panda">
  <compiler angle="radian" autolimits="true"/>

  <option integrator="implicitfast"/>

  <default>
    <default class="panda">
      <material specular="0.3" shininess="0.3"/>
      <joint armature="0.1" damping="1" axis="0 0 1" range="-2.8973 2.8973"/>
      <general dyntype="none" biastype="affine" ctrlrange="-2.8973 2.8973" forcerange="-87 87"/>
      <site group="4" rgba="1 0 0 1" size="0.004"/>
      <default class="finger">
        <joint axis="0 1 0" type="slide" range="0 0.04"/>
      </default>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0" material="white"/>
        <default class="visual_dark">
          <geom material="dark"/>
        </default>
      </default>
      <default class="collision">
        <geom group="3" rgba="0.6 0.3 0.3 0.5"/>
        <!-- Finger pads: high sliding friction, torsional friction (condim 4) so a pinched object
             does not spin about the pad normal; stiffer than default contact (solref 0.01) to
             limit interpenetration under the weak (~1-2 N per finger) menagerie-style gripper. -->
        <default class="pad">
          <geom type="box" size="0.0085 0.004 0.0085" pos="0 0.0055 0.0445" condim="4"
            friction="1.5 0.01 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" rgba="0.9 0.2 0.2 0.6"/>
        </default>
      </default>
    </default>
  </default>

  <asset>
    <material class="panda" name="white" rgba="0.95 0.95 0.95 1"/>
    <material class="panda" name="light" rgba="0.85 0.86 0.87 1"/>
    <material class="panda" name="dark" rgba="0.25 0.25 0.25 1"/>
    <material class="panda" name="light_blue" rgba="0.04 0.54 0.78 1"/>
  </asset>

  <worldbody>
    <body name="link0" childclass="panda">
      <inertial pos="-0.0422 0.0000 0.0641" mass="0.629769" fullinertia="0.001984 0.003124 0.003292 0 -0.0002139 0"/>
      <!-- base: round front housing + rear connector block, dark joint-1 ring on top -->
      <geom class="visual" type="cylinder" size="0.08 0.07" pos="-0.005 0 0.07"/>
      <geom class="visual" type="box" size="0.055 0.075 0.055" pos="-0.1 0 0.055"/>
      <geom class="visual_dark" type="box" size="0.002 0.05 0.032" pos="-0.156 0 0.055"/>
      <geom class="visual_dark" type="cylinder" size="0.085 0.003" pos="-0.005 0 0.003"/>
      <geom class="visual_dark" type="cylinder" size="0.063 0.006" pos="0 0 0.144"/>
      <geom class="collision" type="cylinder" size="0.08 0.07" pos="-0.005 0 0.07"/>
      <geom class="collision" type="box" size="0.055 0.075 0.055" pos="-0.1 0 0.055"/>
      <body name="link1" pos="0 0 0.333">
        <inertial pos="0.0000 -0.0178 -0.0643" mass="4.970684" fullinertia="0.03447 0.03101 0.01199 0 0 0.005684"/>
        <joint name="joint1"/>
        <!-- column + joint-2 housing (the -y half; link2 carries the +y half) -->
        <geom class="visual" type="cylinder" fromto="0 0 -0.186 0 0 0"  size="0.06"/>
        <geom class="visual" type="cylinder" fromto="0 -0.11 0 0 0 0" size="0.06"/>
        <geom class="visual_dark" type="cylinder" fromto="0 -0.118 0 0 -0.11 0" size="0.05"/>
        <geom class="collision" type="capsule" fromto="0 0 -0.17 0 0 -0.02" size="0.06"/>
        <geom class="collision" type="cylinder" fromto="0 -0.11 0 0 0 0" size="0.06"/>
        <body name="link2" quat="1 -1 0 0">
          <inertial pos="0.0000 -0.0806 0.0209" mass="0.646926" fullinertia="0.005376 0.001495 0.004888 0 0 -0.00109"/>
          <joint name="joint2" range="-1.7628 1.7628"/>
          <geom class="visual" type="cylinder" fromto="0 0 0 0 0 0.11" size="0.06"/>
          <geom class="visual_dark" type="cylinder" fromto="0 0 0.11 0 0 0.118" size="0.05"/>
          <geom class="visual" type="cylinder" fromto="0 0 0 0 -0.2 0" size="0.055"/>
          <geom class="collision" type="cylinder" fromto="0 0 0 0 0 0.11" size="0.06"/>
          <geom class="collision" type="capsule" fromto="0 -0.06 0 0 -0.2 0" size="0.055"/>
          <body name="link3" pos="0 -0.316 0" quat="1 1 0 0">
            <inertial pos="0.0302 0.0183 -0.0317" mass="3.228604" fullinertia="0.0125 0.01564 0.01168 -0.00309 -0.00309 -0.001873"/>
            <joint name="joint3"/>
            <!-- upper arm top + elbow housing (joint 4, +y half) -->
            <geom class="visual_dark" type="cylinder" fromto="0 0 -0.121 0 0 -0.113" size="0.0555"/>
            <geom class="visual" type="cylinder" fromto="0 0 -0.113 0 0 0" size="0.055"/>
            <geom class="visual" type="sphere" size="0.055"/>
            <geom class="visual" type="cylinder" fromto="0.0825 0 0 0.0825 0.1 0" size="0.055"/>
            <geom class="visual_dark" type="cylinder" fromto="0.0825 0.1 0 0.0825 0.108 0" size="0.045"/>
            <geom class="collision" type="capsule" fromto="0 0 -0.1 0 0 0" size="0.055"/>
            <geom class="collision" type="cylinder" fromto="0.0825 0 0 0.0825 0.1 0" size="0.055"/>
            <body name="link4" pos="0.0825 0 0" quat="1 1 0 0">
              <inertial pos="-0.0259 0.0345 0.0186" mass="3.587895" fullinertia="0.01375 0.01073 0.01543 0.005173 -0.001729 0.002305"/>
              <joint name="joint4" range="-3.0718 -0.0698"/>
              <!-- elbow housing (-y half) + start of the forearm -->
              <geom class="visual" type="cylinder" fromto="0 0 0 0 0 0.1" size="0.055"/>
              <geom class="visual_dark" type="cylinder" fromto="0 0 0.1 0 0 0.108" size="0.045"/>
              <geom class="visual" type="capsule" fromto="0 0 0 -0.0825 0.08 0" size="0.052"/>
              <geom class="visual" type="cylinder" fromto="-0.0825 0.06 0 -0.0825 0.125 0" size="0.052"/>
              <geom class="collision" type="cylinder" fromto="0 0 0 0 0 0.1" size="0.055"/>
              <geom class="collision" type="capsule" fromto="0 0 0 -0.0825 0.11 0" size="0.05"/>
              <body name="link5" pos="-0.0825 0.384 0" quat="1 -1 0 0">
                <inertial pos="0.0000 0.0166 -0.0864" mass="1.225946" fullinertia="0.008807 0.0077 0.002534 0 0 -0.001644"/>
                <joint name="joint5"/>
                <!-- forearm + wrist (joint 6, +y half) -->
                <geom class="visual_dark" type="cylinder" fromto="0 0 -0.263 0 0 -0.255" size="0.0525"/>
                <geom class="visual" type="cylinder" fromto="0 0 -0.255 0 0 -0.05" size="0.05"/>
                <geom class="visual" type="capsule" fromto="0 0 -0.05 0 0.07 0" size="0.05"/>
                <geom class="visual" type="cylinder" fromto="0 0.045 0 0 0.11 0" size="0.05"/>
                <geom class="visual_dark" type="cylinder" fromto="0 0.11 0 0 0.118 0" size="0.042"/>
                <geom class="collision" type="capsule" fromto="0 0 -0.21 0 0 -0.05" size="0.05"/>
                <geom class="collision" type="capsule" fromto="0 0 -0.05 0 0.08 0" size="0.05"/>
                <body name="link6" quat="1 1 0 0">
                  <inertial pos="0.0531 0.0107 0.0000" mass="1.666555" fullinertia="0.002311 0.004446 0.004898 0.0005427 0 0"/>
                  <joint name="joint6" range="-0.0175 3.7525"/>
                  <!-- wrist head: joint-6 housing, arm towards joint 7, status light ring -->
                  <geom class="visual" type="cylinder" fromto="0 0 -0.044 0 0 0.045" size="0.05"/>
                  <geom class="visual_dark" type="cylinder" fromto="0 0 0.045 0 0 0.053" size="0.042"/>
                  <geom class="visual" type="capsule" fromto="0 0.02 0 0.088 0.02 0" size="0.052"/>
                  <geom class="visual" type="cylinder" fromto="0.088 0 0 0.088 -0.05 0" size="0.045"/>
                  <geom type="cylinder" class="visual" material="light_blue" fromto="0.088 0.072 0 0.088 0.076 0" size="0.025"/>
                  <geom class="collision" type="capsule" fromto="0 0.02 0 0.088 0.02 0" size="0.05"/>
                  <geom class="collision" type="cylinder" fromto="0.088 0 0 0.088 -0.05 0" size="0.045"/>
                  <body name="link7" pos="0.088 0 0" quat="1 1 0 0">
                    <inertial pos="0.0000 0.0000 0.0785" mass="0.735522" fullinertia="0.0005715 0.0005715 0.0007447 0 0 0"/>
                    <joint name="joint7"/>
                    <!-- dark flange -->
                    <geom class="visual_dark" type="cylinder" fromto="0 0 0.05 0 0 0.1" size="0.045"/>
                    <geom class="visual_dark" type="box" size="0.022 0.022 0.02" pos="0.045 0.045 0.08"/>
                    <geom class="visual" material="light" type="cylinder" fromto="0 0 0.1 0 0 0.107" size="0.035"/>
                    <geom class="collision" type="cylinder" fromto="0 0 0.05 0 0 0.107" size="0.045"/>
                    <body name="hand" pos="0 0 0.107" quat="0.9238795 0 0 -0.3826834">
                      <inertial pos="0.0000 0.0000 0.0290" mass="0.73" fullinertia="0.002887 0.0004236 0.002902 0 0 0"/>
                      <!-- hand housing (long along y = finger travel), dark finger rail -->
                      <geom class="visual" type="box" size="0.03 0.09 0.027" pos="0 0 0.029"/>
                      <geom class="visual" type="cylinder" fromto="-0.03 0.09 0.029 0.03 0.09 0.029" size="0.027"/>
                      <geom class="visual" type="cylinder" fromto="-0.03 -0.09 0.029 0.03 -0.09 0.029" size="0.027"/>
                      <geom class="visual_dark" type="cylinder" fromto="0 0 -0.004 0 0 0.002" size="0.034"/>
                      <geom class="visual_dark" type="box" size="0.022 0.07 0.0035" pos="0 0 0.0555"/>
                      <geom class="collision" type="box" size="0.03 0.105 0.029" pos="0 0 0.029"/>
                      <site name="tcp" pos="0 0 0.1034"/>
                      <body name="left_finger" pos="0 0 0.0584">
                        <inertial pos="0.0000 0.0151 0.0292" mass="0.015" fullinertia="4.163e-06 4.264e-06 9.525e-07 0 0 3.204e-07"/>
                        <joint name="finger_joint1" class="finger"/>
                        <geom class="visual" material="light" type="box" size="0.0105 0.0085 0.013" pos="0 0.0165 0.013"/>
                        <geom class="visual" material="light" type="box" size="0.0095 0.0055 0.014" pos="0 0.015 0.04"/>
                        <geom class="visual_dark" type="box" size="0.0085 0.004 0.0085" pos="0 0.0055 0.0445"/>
                        <geom class="collision" type="box" size="0.0105 0.007 0.027" pos="0 0.0165 0.027"/>
                        <geom class="pad" name="left_pad"/>
                      </body>
                      <body name="right_finger" pos="0 0 0.0584" quat="0 0 0 1">
                        <inertial pos="0.0000 0.0151 0.0292" mass="0.015" fullinertia="4.163e-06 4.264e-06 9.525e-07 0 0 3.204e-07"/>
                        <joint name="finger_joint2" class="finger"/>
                        <geom class="visual" material="light" type="box" size="0.0105 0.0085 0.013" pos="0 0.0165 0.013"/>
                        <geom class="visual" material="light" type="box" size="0.0095 0.0055 0.014" pos="0 0.015 0.04"/>
                        <geom class="visual_dark" type="box" size="0.0085 0.004 0.0085" pos="0 0.0055 0.0445"/>
                        <geom class="collision" type="box" size="0.0105 0.007 0.027" pos="0 0.0165 0.027"/>
                        <geom class="pad" name="right_pad"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="link0" body2="link1"/>
  </contact>

  <tendon>
    <fixed name="split">
      <joint joint="finger_joint1" coef="0.5"/>
      <joint joint="finger_joint2" coef="0.5"/>
    </fixed>
  </tendon>

  <equality>
    <joint joint1="finger_joint1" joint2="finger_joint2" solimp="0.95 0.99 0.001" solref="0.005 1"/>
  </equality>

  <actuator>
    <general class="panda" name="actuator1" joint="joint1" gainprm="4500" biasprm="0 -4500 -450"/>
    <general class="panda" name="actuator2" joint="joint2" gainprm="4500" biasprm="0 -4500 -450"
      ctrlrange="-1.7628 1.7628"/>
    <general class="panda" name="actuator3" joint="joint3" gainprm="3500" biasprm="0 -3500 -350"/>
    <general class="panda" name="actuator4" joint="joint4" gainprm="3500" biasprm="0 -3500 -350"
      ctrlrange="-3.0718 -0.0698"/>
    <general class="panda" name="actuator5" joint="joint5" gainprm="2000" biasprm="0 -2000 -200"
      forcerange="-12 12"/>
    <general class="panda" name="actuator6" joint="joint6" gainprm="2000" biasprm="0 -2000 -200"
      forcerange="-12 12" ctrlrange="-0.0175 3.7525"/>
    <general class="panda" name="actuator7" joint="joint7" gainprm="2000" biasprm="0 -2000 -200"
      forcerange="-12 12"/>
    <!-- gripper: ctrl 0..255 maps to a tendon (mean finger opening) target 0..0.04 m -->
    <general class="panda" name="actuator8" tendon="split" forcerange="-100 100" ctrlrange="0 255"
      gainprm="0.01568627451 0 0" biasprm="0 -100 -10"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 0 0 -1.57079 0 1.57079 -0.7853 0.04 0.04"
      ctrl="0 0 0 -1.57079 0 1.57079 -0.7853 255"/>
  </keyframe>
</mujoco>
