<mujoco model="3-rps">
  <compiler angle="radian" />
  <option timestep="0.001" tolerance="1e-10" integrator="implicitfast" />
  <size nkey="1" />
  <statistic meansize="0.0119295" extent="0.795299" center="0.075 0 0.2" />
  <default>
    <geom contype="0" conaffinity="0" />
    <site size="0.00715769 0.005 0.005" rgba="0.9 0.2 0.2 1" />
    <equality solref="0.002" solimp="0.999 0.9999" />
    <default class="link">
      <geom size="0.0119295 0 0" type="capsule" rgba="0.35 0.55 0.8 1" />
    </default>
    <default class="joint">
      <geom size="0.0167013 0 0" rgba="0.9 0.6 0.2 1" />
    </default>
    <default class="slide">
      <geom size="0.0190872 0 0" type="capsule" rgba="0.5 0.5 0.55 1" />
    </default>
    <default class="closing">
      <geom size="0.00954358 0 0" rgba="0.9 0.6 0.2 0.5" />
    </default>
    <default class="base">
      <geom size="0.023859 0 0" rgba="0.3 0.3 0.3 1" />
    </default>
    <default class="cable">
      <tendon width="0.00357884" rgba="0.95 0.85 0.1 1" />
    </default>
  </default>
  <worldbody>
    <geom name="base0" class="base" pos="0.3 0 0" />
    <geom name="base1" class="base" pos="-0.14999999999999994 0.2598076211353316 0" />
    <geom name="base2" class="base" pos="-0.15000000000000013 -0.2598076211353315 0" />
    <camera name="overview" pos="0.447782 -0.828404 0.738462" xyaxes="0.911922 0.410365 0 -0.209246 0.464991 0.860233" />
    <light name="key" pos="0.075 -0.397649 1.7906" dir="0 0.242536 -0.970143" type="directional" />
    <body name="leg1.link1" pos="0.3 0 0">
      <joint name="leg1.R" damping="0.1559" axis="0 1 0" />
      <geom class="joint" />
      <geom class="slide" fromto="0 0 0 -0.07499999999999998 0 0.19999999999999998" />
      <body name="leg1.link2">
        <joint name="leg1.P" type="slide" damping="0.9673" axis="-0.35112344158839165 0 0.9363291775690444" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 -0.15 0 0.4" />
        <body name="platform" pos="-0.15 0 0.4">
          <joint name="leg1.S" type="ball" damping="0.00766" />
          <geom class="joint" />
          <geom class="link" fromto="0 0 0 -0.22499999999999998 0.1299038105676658 0" />
          <geom class="link" fromto="0 0 0 -0.22500000000000006 -0.12990381056766576 0" />
        </body>
      </body>
    </body>
    <body name="leg2.link1" pos="-0.14999999999999994 0.2598076211353316 0">
      <joint name="leg2.R" damping="0.03349" axis="-0.8660254037844388 -0.49999999999999983 0" />
      <geom class="joint" />
      <geom class="slide" fromto="0 0 0 0.03749999999999998 -0.06495190528383289 0.19999999999999998" />
      <body name="leg2.link2">
        <joint name="leg2.P" type="slide" damping="0.4352" axis="0.17556172079419574 -0.30408182027976866 0.9363291775690444" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0.07499999999999997 -0.1299038105676658 0.4" />
      </body>
    </body>
    <body name="leg3.link1" pos="-0.15000000000000013 -0.2598076211353315 0">
      <joint name="leg3.R" damping="0.03349" axis="0.8660254037844384 -0.5000000000000004 0" />
      <geom class="joint" />
      <geom class="slide" fromto="0 0 0 0.03750000000000003 0.06495190528383286 0.19999999999999998" />
      <body name="leg3.link2">
        <joint name="leg3.P" type="slide" damping="0.4352" axis="0.175561720794196 0.30408182027976854 0.9363291775690444" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0.07500000000000007 0.12990381056766576 0.4" />
      </body>
    </body>
  </worldbody>
  <equality>
    <connect name="leg2.S:connect" body1="leg2.link2" body2="platform" anchor="0.07499999999999997 -0.1299038105676658 0.4" />
    <connect name="leg3.S:connect" body1="leg3.link2" body2="platform" anchor="0.07500000000000007 0.12990381056766576 0.4" />
  </equality>
  <actuator>
    <position name="leg1.P" joint="leg1.P" ctrlrange="-0.03976493430146717 0.03976493430146717" forcerange="-148.4 148.4" kp="933.3" kv="36.14" />
    <position name="leg2.P" joint="leg2.P" ctrlrange="-0.03976493430146717 0.03976493430146717" forcerange="-114.4 114.4" kp="719.5" kv="28.35" />
    <position name="leg3.P" joint="leg3.P" ctrlrange="-0.03976493430146717 0.03976493430146717" forcerange="-114.4 114.4" kp="719.5" kv="28.35" />
  </actuator>
  <keyframe>
    <key name="assembled" />
  </keyframe>
</mujoco>
