<!-- InvertedDoublePendulum (gym v2/v4 constants, environments.md section 6). The tiny x gravity
     breaks the symmetry of the upright equilibrium. No contacts; the slider limit (margin 0.01)
     is the only constraint, so qfrc_constraint is non-zero only at the rail ends. -->
<mujoco model="inverted_double_pendulum">
  <compiler angle="degree" inertiafromgeom="true" autolimits="false"/>
  <default>
    <joint damping="0.05" limited="false"/>
    <geom contype="0" conaffinity="0" friction="1 0.1 0.1"/>
  </default>
  <option gravity="1e-5 0 -9.81" integrator="RK4" timestep="0.01"/>
  <worldbody>
    <geom name="floor" pos="0 0 -3.0" size="40 40 40" type="plane"/>
    <geom name="rail" pos="0 0 0" quat="0.707 0 0.707 0" size="0.02 1" type="capsule"/>
    <body name="cart" pos="0 0 0">
      <joint name="slider" type="slide" axis="1 0 0" pos="0 0 0" limited="true" margin="0.01"
             range="-1 1"/>
      <geom name="cart" pos="0 0 0" quat="0.707 0 0.707 0" size="0.1 0.1" type="capsule"/>
      <body name="pole" pos="0 0 0">
        <joint name="hinge" type="hinge" axis="0 1 0" pos="0 0 0"/>
        <geom name="cpole" fromto="0 0 0 0 0 0.6" size="0.045 0.3" type="capsule"/>
        <body name="pole2" pos="0 0 0.6">
          <joint name="hinge2" type="hinge" axis="0 1 0" pos="0 0 0"/>
          <geom name="cpole2" fromto="0 0 0 0 0 0.6" size="0.045 0.3" type="capsule"/>
          <site name="tip" pos="0 0 0.6" size="0.01 0.01"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="slide" joint="slider" gear="500" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
