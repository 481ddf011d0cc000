<!-- The same Cosmos robot (cosmos_body.xml) in the paper's 16 coordinates, eq. (1):
     slides x, y, z, then hinges yaw (z), pitch (y), roll (x) on the torso, then the 10
     leg joints. nq = nv = 16, so mj_fullM, qfrc_bias and mj_jacSite come out in exactly
     the optimiser's coordinates. No terrain: contact is the optimiser's constraint. -->
<mujoco model="cosmos_opt">
  <include file="cosmos_common.xml"/>
  <!-- Contacts off: the body geoms of cosmos_body.xml collide with the soles in the
       simulator; here contact is the optimiser's constraint, not MuJoCo's. -->
  <option timestep="0.0005" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <worldbody>
    <body name="torso" pos="0 0 0">
      <joint name="base_x" type="slide" axis="1 0 0" limited="false"/>
      <joint name="base_y" type="slide" axis="0 1 0" limited="false"/>
      <joint name="base_z" type="slide" axis="0 0 1" limited="false"/>
      <joint name="base_yaw" type="hinge" axis="0 0 1" limited="false"/>
      <joint name="base_pitch" type="hinge" axis="0 1 0" limited="false"/>
      <joint name="base_roll" type="hinge" axis="1 0 0" limited="false"/>
      <include file="cosmos_body.xml"/>
    </body>
  </worldbody>
</mujoco>
