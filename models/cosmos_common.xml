<!-- Shared by cosmos.xml (simulator) and cosmos_opt.xml (optimiser): compiler
     settings, defaults and actuators. Every number is explained in docs/robot.md. -->
<mujoco>
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="cosmos">
      <!-- armature: rotor inertia reflected through the gear (docs/robot.md) -->
      <joint type="hinge" armature="0.02" damping="0" limited="true"/>
      <!-- Body geoms collide with the floor and the soles (a fallen robot lies on the
           ground) but not with each other (conaffinity 0). -->
      <geom contype="1" conaffinity="0" group="1" rgba="0.55 0.58 0.62 1" density="0"/>
      <default class="sole">
        <geom type="box" contype="1" conaffinity="1" group="0" friction="0.7 0.005 0.0001"
              condim="3" rgba="0.15 0.15 0.15 1"/>
      </default>
      <site group="3" size="0.01"/>
    </default>
  </default>
  <actuator>
    <!-- Direct torque actuators, +-200 N m (paper Table I). -->
    <motor name="l_hip_roll"  joint="l_hip_roll"  gear="1" ctrlrange="-200 200"/>
    <motor name="l_hip_yaw"   joint="l_hip_yaw"   gear="1" ctrlrange="-200 200"/>
    <motor name="l_hip_pitch" joint="l_hip_pitch" gear="1" ctrlrange="-200 200"/>
    <motor name="l_knee"      joint="l_knee"      gear="1" ctrlrange="-200 200"/>
    <motor name="l_ankle"     joint="l_ankle"     gear="1" ctrlrange="-200 200"/>
    <motor name="r_hip_roll"  joint="r_hip_roll"  gear="1" ctrlrange="-200 200"/>
    <motor name="r_hip_yaw"   joint="r_hip_yaw"   gear="1" ctrlrange="-200 200"/>
    <motor name="r_hip_pitch" joint="r_hip_pitch" gear="1" ctrlrange="-200 200"/>
    <motor name="r_knee"      joint="r_knee"      gear="1" ctrlrange="-200 200"/>
    <motor name="r_ankle"     joint="r_ankle"     gear="1" ctrlrange="-200 200"/>
  </actuator>
  <custom>
    <!-- Table I: joint velocity limit (rad/s), 3*pi, and the actuator torque limit. -->
    <numeric name="cosmos_qvel_max" data="9.42477796076938"/>
    <numeric name="cosmos_torque_max" data="200"/>
    <!-- Nominal standing joint angles, the same for both legs: hip pitch, knee, ankle. -->
    <numeric name="cosmos_stand_sagittal" data="-0.35 0.70 -0.35"/>
  </custom>
</mujoco>
