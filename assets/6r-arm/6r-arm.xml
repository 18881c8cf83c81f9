<mujoco model="6r-arm">
  <compiler angle="radian" autolimits="true" />
  <option timestep="0.001" integrator="implicitfast" solver="Newton" iterations="100" ls_iterations="50" tolerance="1e-10" />
  <statistic center="0.216 0 0.546" extent="1.17435" meansize="0.0176152" />
  <default>
    <geom contype="0" conaffinity="0" density="1000" />
    <equality solref="0.002 1" solimp="0.999 0.9999 0.001 0.5 2" />
    <site size="0.0105691" rgba="0.9 0.2 0.2 1" />
    <default class="link">
      <geom type="capsule" size="0.0176152" rgba="0.35 0.55 0.8 1" />
    </default>
    <default class="joint">
      <geom type="sphere" size="0.0246613" rgba="0.9 0.6 0.2 1" />
    </default>
    <default class="slide">
      <geom type="capsule" size="0.0281843" rgba="0.5 0.5 0.55 1" />
    </default>
    <default class="closing">
      <geom type="sphere" size="0.0140921" rgba="0.9 0.6 0.2 0.5" />
    </default>
    <default class="base">
      <geom type="sphere" size="0.0352304" rgba="0.3 0.3 0.3 1" />
    </default>
    <default class="cable">
      <tendon width="0.00528456" rgba="0.95 0.85 0.1 1" />
    </default>
  </default>
  <worldbody>
    <light name="key" pos="0.216 -0.587173 2.89469" dir="0 0.242536 -0.970143" directional="true" />
    <camera name="overview" pos="0.766453 -1.22323 1.3411" xyaxes="0.911922 0.410365 0 -0.209246 0.464991 0.860233" />
    <geom name="base0" class="base" pos="0 0 0" />
    <body name="link1" pos="0 0 0">
      <joint name="waist" type="hinge" axis="0 0 1" damping="0.1277" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0 0 0.66" />
      <body name="link2" pos="0 0 0.66">
        <joint name="shoulder" type="hinge" axis="0 1 0" damping="0.4438" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0 0 0.43200000000000005" />
        <body name="link3" pos="0 0 0.43200000000000005">
          <joint name="elbow" type="hinge" axis="0 1 0" damping="0.1273" />
          <geom class="joint" />
          <geom class="link" fromto="0 0 0 0.432 0 0" />
          <body name="link4" pos="0.432 0 0">
            <joint name="wrist_roll" type="hinge" axis="1 0 0" damping="9.17e-05" />
            <geom class="joint" />
            <body name="link5" pos="0 0 0">
              <joint name="wrist_pitch" type="hinge" axis="0 1 0" damping="6.114e-05" />
              <geom class="joint" />
              <body name="link6" pos="0 0 0">
                <joint name="flange" type="hinge" axis="0 0 -1" damping="3.057e-05" />
                <geom class="joint" />
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="waist" joint="waist" kp="10.09" kv="1.605" ctrlrange="-0.25 0.25" forcerange="-10.09 10.09" />
    <position name="shoulder" joint="shoulder" kp="69.58" kv="7.859" ctrlrange="-0.25 0.25" forcerange="-69.58 69.58" />
    <position name="elbow" joint="elbow" kp="69.58" kv="4.21" ctrlrange="-0.25 0.25" forcerange="-69.58 69.58" />
    <position name="wrist_roll" joint="wrist_roll" kp="0.007241" kv="0.001152" ctrlrange="-0.25 0.25" forcerange="-0.007241 0.007241" />
    <position name="wrist_pitch" joint="wrist_pitch" kp="0.004827" kv="0.0007682" ctrlrange="-0.25 0.25" forcerange="-0.004827 0.004827" />
    <position name="flange" joint="flange" kp="0.002414" kv="0.0003841" ctrlrange="-0.25 0.25" forcerange="-0.002414 0.002414" />
  </actuator>
  <keyframe>
    <key name="assembled" qpos="0 0 0 0 0 0" ctrl="0 0 0 0 0 0" />
  </keyframe>
</mujoco>
