<mujoco model="bipedevo_model_A">
  <compiler angle="radian"/>

  <option timestep="0.001" integrator="implicitfast">
    <flag autoreset="disable"/>
  </option>

  <size nkey="1"/>

  <default>
    <geom solref="0.002"/>
  </default>

  <worldbody>
    <geom name="floor" size="0 0 0.05" type="plane" contype="0" rgba="0.85 0.85 0.8 1"/>
    <light pos="0 -1 2" dir="0 0.447214 -0.894427"/>
    <body name="left_thigh" pos="0 0 0.292">
      <joint name="root_x" type="slide" axis="1 0 0"/>
      <joint name="root_z" type="slide"/>
      <joint name="root_pitch" axis="0 1 0"/>
      <geom name="left_thigh" size="0.01 0.0478196" pos="0 0 -0.0478196" type="capsule" conaffinity="0" rgba="0.3 0.5 0.8 1" mass="0.0300307"/>
      <body name="left_shank" pos="0 0 -0.0956392">
        <joint name="left_knee" solreflimit="0.002" solimplimit="0.95 0.99" range="0 1.5708" armature="1e-05" damping="0.02" axis="0 1 0" limited="true"/>
        <geom name="left_shank" size="0.01 0.0921804" pos="0 0 -0.0921804" type="capsule" conaffinity="0" rgba="0.3 0.5 0.8 1" mass="0.0578893"/>
        <geom name="left_foot" size="0.012" pos="0 0 -0.184361" conaffinity="0" rgba="0.2 0.2 0.2 1" mass="0"/>
        <site name="left_foot" size="0.012" pos="0 0 -0.184361"/>
      </body>
      <body name="right_thigh">
        <joint name="hip" solreflimit="0.002" solimplimit="0.95 0.99" range="-1.5708 1.5708" armature="1e-05" damping="0.02" axis="0 -1 0" limited="true"/>
        <geom name="right_thigh" size="0.01 0.0478196" pos="0 0 -0.0478196" type="capsule" conaffinity="0" rgba="0.8 0.45 0.3 1" mass="0.0300307"/>
        <body name="right_shank" pos="0 0 -0.0956392">
          <joint name="right_knee" solreflimit="0.002" solimplimit="0.95 0.99" range="0 1.5708" armature="1e-05" damping="0.02" axis="0 1 0" limited="true"/>
          <geom name="right_shank" size="0.01 0.0921804" pos="0 0 -0.0921804" type="capsule" conaffinity="0" rgba="0.8 0.45 0.3 1" mass="0.0578893"/>
          <geom name="right_foot" size="0.012" pos="0 0 -0.184361" conaffinity="0" rgba="0.2 0.2 0.2 1" mass="0"/>
          <site name="right_foot" size="0.012" pos="0 0 -0.184361"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <general name="left_knee" joint="left_knee" ctrlrange="-1 1" ctrllimited="true"/>
    <general name="hip" joint="hip" ctrlrange="-1 1" ctrllimited="true"/>
    <general name="right_knee" joint="right_knee" ctrlrange="-1 1" ctrllimited="true"/>
  </actuator>

  <sensor>
    <contact geom1="left_foot" geom2="floor" data="found force" reduce="netforce" name="left_foot"/>
    <contact geom1="right_foot" geom2="floor" data="found force" reduce="netforce" name="right_foot"/>
    <contact subtree1="left_thigh" geom2="floor" name="any_contact"/>
  </sensor>

  <keyframe>
    <key name="initial" qpos="0 -0.000503893 -0.387302 0.0997331 -0.386466 0.0747998" qvel="0.484127 0 -0.15873 0.15873 -0.666667 -1.49206"/>
  </keyframe>
</mujoco>
