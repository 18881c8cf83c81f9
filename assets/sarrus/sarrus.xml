<mujoco model="sarrus">
  <compiler angle="radian" />
  <option timestep="0.001" tolerance="1e-10" integrator="implicitfast" />
  <size nkey="1" />
  <statistic meansize="0.00695521" extent="0.463681" center="0.125 -0.125 0.15" />
  <default>
    <geom contype="0" conaffinity="0" />
    <site size="0.00417313 0.005 0.005" rgba="0.9 0.2 0.2 1" />
    <equality solref="0.002" solimp="0.999 0.9999" />
    <default class="link">
      <geom size="0.00695521 0 0" type="capsule" rgba="0.35 0.55 0.8 1" />
    </default>
    <default class="joint">
      <geom size="0.0097373 0 0" rgba="0.9 0.6 0.2 1" />
    </default>
    <default class="slide">
      <geom size="0.0111283 0 0" type="capsule" rgba="0.5 0.5 0.55 1" />
    </default>
    <default class="closing">
      <geom size="0.00556417 0 0" rgba="0.9 0.6 0.2 0.5" />
    </default>
    <default class="base">
      <geom size="0.0139104 0 0" rgba="0.3 0.3 0.3 1" />
    </default>
    <default class="cable">
      <tendon width="0.00208656" rgba="0.95 0.85 0.1 1" />
    </default>
  </default>
  <worldbody>
    <geom name="base0" class="base" pos="0 -0.15 0" />
    <geom name="base1" class="base" pos="0.15 0 0" />
    <camera name="overview" pos="0.342342 -0.607982 0.463938" xyaxes="0.911922 0.410365 0 -0.209246 0.464991 0.860233" />
    <light name="key" pos="0.125 -0.35684 1.07736" dir="0 0.242536 -0.970143" type="directional" />
    <body name="leg1.link1" pos="0 -0.15 0">
      <joint name="leg1.base" damping="0.0114" axis="1 0 0" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0 -0.1 0.15" />
      <body name="leg1.link2" pos="0 -0.1 0.15">
        <joint name="leg1.knee" damping="0.004607" axis="1 0 0" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0 0.1 0.15" />
        <body name="platform" pos="0 0.1 0.15">
          <joint name="leg1.top" damping="0.0005176" axis="1 0 0" />
          <geom class="joint" />
          <geom class="link" fromto="0 0 0 0.15 0.15 0" />
        </body>
      </body>
    </body>
    <body name="leg2.link1" pos="0.15 0 0">
      <joint name="leg2.base" damping="0.006291" axis="0 1 0" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0.1 0 0.15" />
      <body name="leg2.link2" pos="0.1 0 0.15">
        <joint name="leg2.knee" damping="0.001455" axis="0 1 0" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 -0.1 0 0.15" />
        <body name="leg2.top:end" pos="-0.1 0 0.15">
          <inertial pos="0 0 0" mass="0.01174" diaginertia="2.525e-05 2.525e-05 2.525e-05" />
          <joint name="leg2.top" damping="5.05e-05" axis="0 1 0" />
          <geom class="closing" />
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <weld name="leg2.top:weld" body1="leg2.top:end" body2="platform" anchor="0.15 0.15 0" relpose="0 0 0 1 0 0 0" />
  </equality>
  <actuator>
    <position name="leg1.base" joint="leg1.base" ctrlrange="-0.25 0.25" forcerange="-8.691 8.691" kp="8.691" kv="0.4024" />
  </actuator>
  <keyframe>
    <key name="assembled" />
  </keyframe>
</mujoco>
