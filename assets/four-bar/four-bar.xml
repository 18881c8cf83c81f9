<mujoco model="four-bar">
  <compiler angle="radian" autolimits="true" />
  <option timestep="0.001" integrator="implicitfast" solver="Newton" iterations="100" ls_iterations="50" tolerance="1e-10" />
  <statistic center="0.2 0.13901 0" extent="0.487129" meansize="0.00730694" />
  <default>
    <geom contype="0" conaffinity="0" density="1000" />
    <equality solref="0.002 1" solimp="0.999 0.9999 0.001 0.5 2" />
    <site size="0.00438416" rgba="0.9 0.2 0.2 1" />
    <default class="link">
      <geom type="capsule" size="0.00730694" rgba="0.35 0.55 0.8 1" />
    </default>
    <default class="joint">
      <geom type="sphere" size="0.0102297" rgba="0.9 0.6 0.2 1" />
    </default>
    <default class="slide">
      <geom type="capsule" size="0.0116911" rgba="0.5 0.5 0.55 1" />
    </default>
    <default class="closing">
      <geom type="sphere" size="0.00584555" rgba="0.9 0.6 0.2 0.5" />
    </default>
    <default class="base">
      <geom type="sphere" size="0.0146139" rgba="0.3 0.3 0.3 1" />
    </default>
    <default class="cable">
      <tendon width="0.00219208" rgba="0.95 0.85 0.1 1" />
    </default>
  </default>
  <worldbody>
    <light name="key" pos="0.2 -0.104555 0.974258" dir="0 0.242536 -0.970143" directional="true" />
    <camera name="overview" pos="0.428333 -0.368397 0.329814" xyaxes="0.911922 0.410365 0 -0.209246 0.464991 0.860233" />
    <geom name="base0" class="base" pos="0 0 0" />
    <geom name="base1" class="base" pos="0.4 0 0" />
    <body name="link1" pos="0 0 0">
      <joint name="crank" type="hinge" axis="0 0 1" damping="0.01161" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0.06483627670417677 0.10097651817694758 0" />
      <body name="link2" pos="0.06483627670417677 0.10097651817694758 0">
        <joint name="crank_coupler" type="hinge" axis="0 0 1" damping="0.005" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0.3019201365552552 0.177043020597978 0" />
      </body>
    </body>
    <body name="link3" pos="0.4 0 0">
      <joint name="rocker" type="hinge" axis="0 0 -1" damping="0.004787" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 -0.0332435867405681 0.2780195387749256 0" />
      <body name="coupler_rocker:end" pos="-0.0332435867405681 0.2780195387749256 0">
        <joint name="coupler_rocker" type="hinge" axis="0 0 -1" damping="6.462e-05" />
        <inertial pos="0 0 0" mass="0.01362" diaginertia="3.231e-05 3.231e-05 3.231e-05" />
        <geom class="closing" />
      </body>
    </body>
  </worldbody>
  <equality>
    <weld name="coupler_rocker:weld" body1="coupler_rocker:end" body2="link2" anchor="0.3019201365552552 0.177043020597978 0" relpose="0 0 0 1 0 0 0" />
  </equality>
  <actuator>
    <position name="crank" joint="crank" kp="0.1191" kv="0.01895" ctrlrange="-0.25 0.25" forcerange="-0.1191 0.1191" />
  </actuator>
  <keyframe>
    <key name="assembled" qpos="0 0 0 0" ctrl="0" />
  </keyframe>
</mujoco>
