<mujoco model="6r-arm">
  <compiler angle="radian" />
  <option timestep="0.001" tolerance="1e-10" integrator="implicitfast" />
  <size nkey="1" />
  <statistic meansize="0.0176152" extent="1.17435" center="0.216 0 0.546" />
  <default>
    <geom contype="0" conaffinity="0" />
    <site size="0.0105691 0.005 0.005" rgba="0.9 0.2 0.2 1" />
    <equality solref="0.002" solimp="0.999 0.9999" />
    <default class="link">
      <geom size="0.0176152 0 0" type="capsule" rgba="0.35 0.55 0.8 1" />
    </default>
    <default class="joint">
      <geom size="0.0246613 0 0" rgba="0.9 0.6 0.2 1" />
    </default>
    <default class="slide">
      <geom size="0.0281843 0 0" type="capsule" rgba="0.5 0.5 0.55 1" />
    </default>
    <default class="closing">
      <geom size="0.0140921 0 0" rgba="0.9 0.6 0.2 0.5" />
    </default>
    <default class="base">
      <geom size="0.0352304 0 0" rgba="0.3 0.3 0.3 1" />
    </default>
    <default class="cable">
      <tendon width="0.00528456" rgba="0.95 0.85 0.1 1" />
    </default>
  </default>
  <worldbody>
    <geom name="base0" class="base" />
    <camera name="overview" pos="0.766453 -1.22323 1.3411" xyaxes="0.911922 0.410365 0 -0.209246 0.464991 0.860233" />
    <light name="key" pos="0.216 -0.587173 2.89469" dir="0 0.242536 -0.970143" type="directional" />
    <body name="link1">
      <joint name="waist" damping="0.1277" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0 0 0.66" />
      <body name="link2" pos="0 0 0.66">
        <joint name="shoulder" damping="0.4438" axis="0 1 0" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0 0 0.43200000000000005" />
        <body name="link3" pos="0 0 0.43200000000000005">
          <joint name="elbow" damping="0.1273" axis="0 1 0" />
          <geom class="joint" />
          <geom class="link" fromto="0 0 0 0.432 0 0" />
          <body name="link4" pos="0.432 0 0">
            <joint name="wrist_roll" damping="9.17e-05" axis="1 0 0" />
            <geom class="joint" />
            <body name="link5">
              <joint name="wrist_pitch" damping="6.114e-05" axis="0 1 0" />
              <geom class="joint" />
              <body name="link6">
                <joint name="flange" damping="3.057e-05" axis="0 0 -1" />
                <geom class="joint" />
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="waist" joint="waist" ctrlrange="-0.25 0.25" forcerange="-10.09 10.09" kp="10.09" kv="1.605" />
    <position name="shoulder" joint="shoulder" ctrlrange="-0.25 0.25" forcerange="-69.58 69.58" kp="69.58" kv="7.859" />
    <position name="elbow" joint="elbow" ctrlrange="-0.25 0.25" forcerange="-69.58 69.58" kp="69.58" kv="4.21" />
    <position name="wrist_roll" joint="wrist_roll" ctrlrange="-0.25 0.25" forcerange="-0.007241 0.007241" kp="0.007241" kv="0.001152" />
    <position name="wrist_pitch" joint="wrist_pitch" ctrlrange="-0.25 0.25" forcerange="-0.004827 0.004827" kp="0.004827" kv="0.0007682" />
    <position name="flange" joint="flange" ctrlrange="-0.25 0.25" forcerange="-0.002414 0.002414" kp="0.002414" kv="0.0003841" />
  </actuator>
  <keyframe>
    <key name="assembled" />
  </keyframe>
</mujoco>
