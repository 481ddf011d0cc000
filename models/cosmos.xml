<!-- Cosmos biped, bipedal configuration (Xie et al., Robotica 2023, sec. 2, App. A.1,
     Table I): the simulator's model and the single source of truth of the robot.
     Floating base (free joint) + 10 hinges. docs/robot.md records every number. -->
<mujoco model="cosmos">
  <include file="cosmos_common.xml"/>
  <!-- Elliptic friction cones with impratio 10 make friction stiff: with the default
       pyramidal cone a foot held on the 5 deg slope creeps ~11 mm in 3 s, with these 0.4 mm. -->
  <option timestep="0.0005" gravity="0 0 -9.81" integrator="Euler" cone="elliptic"
          impratio="10"/>
  <visual>
    <global offwidth="1280" offheight="720"/>
    <quality shadowsize="2048"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.82 0.80" rgb2="0.70 0.70 0.68"
             width="512" height="512"/>
    <material name="grid" texture="grid" texrepeat="20 20" reflectance="0"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.6 0.7 0.85" rgb2="0.95 0.95 1"
             width="256" height="256"/>
  </asset>
  <worldbody>
    <light name="sun" pos="0 -2 4" dir="0 0.4 -1" directional="true" castshadow="true"/>
    <!-- Terrain. sim_bridge tilts this plane about the y axis for slope walking. -->
    <geom name="floor" type="plane" size="0 0 0.05" material="grid" contype="1" conaffinity="1"
          friction="0.7 0.005 0.0001" condim="3"/>
    <body name="torso" pos="0 0 0.56605">
      <freejoint name="root"/>
      <camera name="track" mode="trackcom" pos="0 -2.0 0.3" xyaxes="1 0 0 0 0.2 1"/>
      <include file="cosmos_body.xml"/>
    </body>
  </worldbody>
  <keyframe>
    <!-- Standing, knees bent, soles on the ground (z of the sole sites = 0). -->
    <key name="stand" qpos="0 0 0.56605 1 0 0 0  0 0 -0.35 0.70 -0.35  0 0 -0.35 0.70 -0.35"/>
  </keyframe>
  <sensor>
    <!-- What a real Cosmos can read. -->
    <framequat name="imu_quat" objtype="site" objname="imu"/>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_accel" site="imu"/>
    <jointpos name="q_l_hip_roll" joint="l_hip_roll"/>
    <jointpos name="q_l_hip_yaw" joint="l_hip_yaw"/>
    <jointpos name="q_l_hip_pitch" joint="l_hip_pitch"/>
    <jointpos name="q_l_knee" joint="l_knee"/>
    <jointpos name="q_l_ankle" joint="l_ankle"/>
    <jointpos name="q_r_hip_roll" joint="r_hip_roll"/>
    <jointpos name="q_r_hip_yaw" joint="r_hip_yaw"/>
    <jointpos name="q_r_hip_pitch" joint="r_hip_pitch"/>
    <jointpos name="q_r_knee" joint="r_knee"/>
    <jointpos name="q_r_ankle" joint="r_ankle"/>
    <jointvel name="qd_l_hip_roll" joint="l_hip_roll"/>
    <jointvel name="qd_l_hip_yaw" joint="l_hip_yaw"/>
    <jointvel name="qd_l_hip_pitch" joint="l_hip_pitch"/>
    <jointvel name="qd_l_knee" joint="l_knee"/>
    <jointvel name="qd_l_ankle" joint="l_ankle"/>
    <jointvel name="qd_r_hip_roll" joint="r_hip_roll"/>
    <jointvel name="qd_r_hip_yaw" joint="r_hip_yaw"/>
    <jointvel name="qd_r_hip_pitch" joint="r_hip_pitch"/>
    <jointvel name="qd_r_knee" joint="r_knee"/>
    <jointvel name="qd_r_ankle" joint="r_ankle"/>
    <actuatorfrc name="tau_l_hip_roll" actuator="l_hip_roll"/>
    <actuatorfrc name="tau_l_hip_yaw" actuator="l_hip_yaw"/>
    <actuatorfrc name="tau_l_hip_pitch" actuator="l_hip_pitch"/>
    <actuatorfrc name="tau_l_knee" actuator="l_knee"/>
    <actuatorfrc name="tau_l_ankle" actuator="l_ankle"/>
    <actuatorfrc name="tau_r_hip_roll" actuator="r_hip_roll"/>
    <actuatorfrc name="tau_r_hip_yaw" actuator="r_hip_yaw"/>
    <actuatorfrc name="tau_r_hip_pitch" actuator="r_hip_pitch"/>
    <actuatorfrc name="tau_r_knee" actuator="r_knee"/>
    <actuatorfrc name="tau_r_ankle" actuator="r_ankle"/>
    <force name="l_ankle_force" site="l_ankle_ft"/>
    <torque name="l_ankle_torque" site="l_ankle_ft"/>
    <force name="r_ankle_force" site="r_ankle_ft"/>
    <torque name="r_ankle_torque" site="r_ankle_ft"/>
    <!-- Ground truth, for analysis and tests only (a controller never reads these). -->
    <framepos name="gt_torso_pos" objtype="body" objname="torso"/>
    <framelinvel name="gt_torso_linvel" objtype="body" objname="torso"/>
    <frameangvel name="gt_torso_angvel" objtype="body" objname="torso"/>
    <subtreecom name="gt_com_pos" body="torso"/>
    <subtreelinvel name="gt_com_vel" body="torso"/>
  </sensor>
</mujoco>
