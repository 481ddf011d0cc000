<!-- The Cosmos biped's rigid bodies below (and including the contents of) the torso.
     Included inside the torso body by cosmos.xml and cosmos_opt.xml, so both models are
     exactly the same robot. Joint order (docs/CONVENTIONS.md): left leg then right leg,
     each hip roll, hip yaw, hip pitch, knee, ankle pitch. Numbers: docs/robot.md. -->
<mujoco>
  <!-- Torso: 18 kg including the battery, the hip-roll motors and the electronics. -->
  <inertial pos="0 0 0.19" mass="18" diaginertia="0.375 0.289 0.184"/>
  <geom class="cosmos" type="box" pos="0 0 0.22" size="0.09 0.15 0.2" rgba="0.25 0.45 0.75 1"/>
  <site class="cosmos" name="imu" pos="0 0 0.15"/>

  <body name="l_hip_roll_link" pos="0 0.075 0" childclass="cosmos">
    <joint name="l_hip_roll" axis="1 0 0" range="-0.5 0.5"/>
    <inertial pos="0 0 0" mass="0.8" diaginertia="0.0012 0.0012 0.0010"/>
    <geom type="cylinder" size="0.045 0.04" quat="0.7071068 0 0.7071068 0"/>
    <body name="l_hip_yaw_link" pos="0 0 0">
      <joint name="l_hip_yaw" axis="0 0 1" range="-0.6 0.6"/>
      <!-- carries the hip-pitch and knee motors, close to the hip -->
      <inertial pos="0 0 -0.02" mass="1.8" diaginertia="0.0030 0.0030 0.0024"/>
      <geom type="cylinder" size="0.05 0.05" quat="0.7071068 0.7071068 0 0"/>
      <body name="l_thigh" pos="0 0 0">
        <joint name="l_hip_pitch" axis="0 1 0" range="-2.0 1.0"/>
        <inertial pos="0 0 -0.08" mass="1.5" diaginertia="0.0120 0.0120 0.0015"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.28" size="0.035"/>
        <body name="l_shank" pos="0 0 -0.28">
          <!-- light: driven from the hip through a four-bar linkage -->
          <joint name="l_knee" axis="0 1 0" range="0 2.4"/>
          <inertial pos="0 0 -0.12" mass="0.5" diaginertia="0.0040 0.0040 0.0003"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.28" size="0.025"/>
          <body name="l_foot" pos="0 0 -0.28">
            <joint name="l_ankle" axis="0 1 0" range="-1.2 1.0"/>
            <inertial pos="0.0075 0 -0.025" mass="0.4" diaginertia="0.0002 0.0004 0.0005"/>
            <geom class="sole" name="l_sole" pos="0.0075 0 -0.03" size="0.0425 0.03 0.01"/>
            <site name="l_ankle_ft" pos="0 0 0"/>
            <site name="l_sole" pos="0.0075 0 -0.04"/>
          </body>
        </body>
      </body>
    </body>
  </body>

  <body name="r_hip_roll_link" pos="0 -0.075 0" childclass="cosmos">
    <joint name="r_hip_roll" axis="1 0 0" range="-0.5 0.5"/>
    <inertial pos="0 0 0" mass="0.8" diaginertia="0.0012 0.0012 0.0010"/>
    <geom type="cylinder" size="0.045 0.04" quat="0.7071068 0 0.7071068 0"/>
    <body name="r_hip_yaw_link" pos="0 0 0">
      <joint name="r_hip_yaw" axis="0 0 1" range="-0.6 0.6"/>
      <inertial pos="0 0 -0.02" mass="1.8" diaginertia="0.0030 0.0030 0.0024"/>
      <geom type="cylinder" size="0.05 0.05" quat="0.7071068 0.7071068 0 0"/>
      <body name="r_thigh" pos="0 0 0">
        <joint name="r_hip_pitch" axis="0 1 0" range="-2.0 1.0"/>
        <inertial pos="0 0 -0.08" mass="1.5" diaginertia="0.0120 0.0120 0.0015"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.28" size="0.035"/>
        <body name="r_shank" pos="0 0 -0.28">
          <joint name="r_knee" axis="0 1 0" range="0 2.4"/>
          <inertial pos="0 0 -0.12" mass="0.5" diaginertia="0.0040 0.0040 0.0003"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.28" size="0.025"/>
          <body name="r_foot" pos="0 0 -0.28">
            <joint name="r_ankle" axis="0 1 0" range="-1.2 1.0"/>
            <inertial pos="0.0075 0 -0.025" mass="0.4" diaginertia="0.0002 0.0004 0.0005"/>
            <geom class="sole" name="r_sole" pos="0.0075 0 -0.03" size="0.0425 0.03 0.01"/>
            <site name="r_ankle_ft" pos="0 0 0"/>
            <site name="r_sole" pos="0.0075 0 -0.04"/>
          </body>
        </body>
      </body>
    </body>
  </body>
</mujoco>
