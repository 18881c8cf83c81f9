<mujoco model="bennett">
  <compiler angle="radian" />
  <option timestep="0.001" tolerance="1e-10" integrator="implicitfast" />
  <size nkey="1" />
  <statistic meansize="0.0100623" extent="0.67082" center="0 0 0" />
  <default>
    <geom contype="0" conaffinity="0" />
    <site size="0.00603738 0.005 0.005" rgba="0.9 0.2 0.2 1" />
    <equality solref="0.002" solimp="0.999 0.9999" />
    <default class="link">
      <geom size="0.0100623 0 0" type="capsule" rgba="0.35 0.55 0.8 1" />
    </default>
    <default class="joint">
      <geom size="0.0140872 0 0" rgba="0.9 0.6 0.2 1" />
    </default>
    <default class="slide">
      <geom size="0.0160997 0 0" type="capsule" rgba="0.5 0.5 0.55 1" />
    </default>
    <default class="closing">
      <geom size="0.00804984 0 0" rgba="0.9 0.6 0.2 0.5" />
    </default>
    <default class="base">
      <geom size="0.0201246 0 0" rgba="0.3 0.3 0.3 1" />
    </default>
    <default class="cable">
      <tendon width="0.00301869" rgba="0.95 0.85 0.1 1" />
    </default>
  </default>
  <worldbody>
    <geom name="base0" class="base" pos="0.2 0 0.1" />
    <geom name="base1" class="base" pos="-0.05 -0.25 -0.1" />
    <camera name="overview" pos="0.314435 -0.698744 0.454183" xyaxes="0.911922 0.410365 0 -0.209246 0.464991 0.860233" />
    <light name="key" pos="0 -0.33541 1.34164" dir="0 0.242536 -0.970143" type="directional" />
    <body name="link1" pos="0.2 0 0.1">
      <joint name="A" damping="0.03671" axis="-0.7001400420140049 0.14002800840280097 0.7001400420140049" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 -0.15000000000000002 0.25 -0.2" />
      <body name="link2" pos="-0.15000000000000002 0.25 -0.2">
        <joint name="B" damping="0.01494" axis="0 0.6246950475544244 0.7808688094430303" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 -0.25 -0.25 0.2" />
      </body>
    </body>
    <body name="link3" pos="-0.05 -0.25 -0.1">
      <joint name="D" damping="0.01913" axis="0 0.6246950475544244 -0.7808688094430303" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 -0.15000000000000002 0.25 0.2" />
      <body name="C:end" pos="-0.15000000000000002 0.25 0.2">
        <inertial pos="0 0 0" mass="0.03556" diaginertia="0.00016 0.00016 0.00016" />
        <joint name="C" damping="0.00032" axis="-0.7001400420140049 0.14002800840280097 -0.7001400420140049" />
        <geom class="closing" />
      </body>
    </body>
  </worldbody>
  <equality>
    <weld name="C:weld" body1="C:end" body2="link2" anchor="-0.25 -0.25 0.2" relpose="0 0 0 1 0 0 0" />
  </equality>
  <actuator>
    <position name="A" joint="A" ctrlrange="-0.25 0.25" forcerange="-13.57 13.57" kp="13.57" kv="1.243" />
  </actuator>
  <keyframe>
    <key name="assembled" />
  </keyframe>
</mujoco>
