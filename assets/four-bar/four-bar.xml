<mujoco model="four-bar">
  <compiler angle="radian" />
  <option timestep="0.001" tolerance="1e-10" integrator="implicitfast" />
  <size nkey="1" />
  <statistic meansize="0.00730694" extent="0.487129" center="0.2 0.13901 0" />
  <default>
    <geom contype="0" conaffinity="0" />
    <site size="0.00438416 0.005 0.005" rgba="0.9 0.2 0.2 1" />
    <equality solref="0.002" solimp="0.999 0.9999" />
    <default class="link">
      <geom size="0.00730694 0 0" type="capsule" rgba="0.35 0.55 0.8 1" />
    </default>
    <default class="joint">
      <geom size="0.0102297 0 0" rgba="0.9 0.6 0.2 1" />
    </default>
    <default class="slide">
      <geom size="0.0116911 0 0" type="capsule" rgba="0.5 0.5 0.55 1" />
    </default>
    <default class="closing">
      <geom size="0.00584555 0 0" rgba="0.9 0.6 0.2 0.5" />
    </default>
    <default class="base">
      <geom size="0.0146139 0 0" rgba="0.3 0.3 0.3 1" />
    </default>
    <default class="cable">
      <tendon width="0.00219208" rgba="0.95 0.85 0.1 1" />
    </default>
  </default>
  <worldbody>
    <geom name="base0" class="base" />
    <geom name="base1" class="base" pos="0.4 0 0" />
    <camera name="overview" pos="0.428333 -0.368397 0.329814" xyaxes="0.911922 0.410365 0 -0.209246 0.464991 0.860233" />
    <light name="key" pos="0.2 -0.104555 0.974258" dir="0 0.242536 -0.970143" type="directional" />
    <body name="link1">
      <joint name="crank" damping="0.01161" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0.06483627670417677 0.10097651817694758 0" />
      <body name="link2" pos="0.06483627670417677 0.10097651817694758 0">
        <joint name="crank_coupler" damping="0.005" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0.3019201365552552 0.177043020597978 0" />
      </body>
    </body>
    <body name="link3" pos="0.4 0 0">
      <joint name="rocker" damping="0.004787" axis="0 0 -1" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 -0.0332435867405681 0.2780195387749256 0" />
      <body name="coupler_rocker:end" pos="-0.0332435867405681 0.2780195387749256 0">
        <inertial pos="0 0 0" mass="0.01362" diaginertia="3.231e-05 3.231e-05 3.231e-05" />
        <joint name="coupler_rocker" damping="6.462e-05" axis="0 0 -1" />
        <geom class="closing" />
      </body>
    </body>
  </worldbody>
  <equality>
    <weld name="coupler_rocker:weld" body1="coupler_rocker:end" body2="link2" anchor="0.3019201365552552 0.177043020597978 0" relpose="0 0 0 1 0 0 0" />
  </equality>
  <actuator>
    <position name="crank" joint="crank" ctrlrange="-0.25 0.25" forcerange="-0.1191 0.1191" kp="0.1191" kv="0.01895" />
  </actuator>
  <keyframe>
    <key name="assembled" />
  </keyframe>
</mujoco>
