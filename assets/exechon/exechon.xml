<mujoco model="exechon">
  <compiler angle="radian" />
  <option timestep="0.001" tolerance="1e-10" integrator="implicitfast" />
  <size nkey="1" />
  <statistic meansize="0.0173151" extent="1.15434" center="0 0.225 0.35" />
  <default>
    <geom contype="0" conaffinity="0" />
    <site size="0.0103891 0.005 0.005" rgba="0.9 0.2 0.2 1" />
    <equality solref="0.002" solimp="0.999 0.9999" />
    <default class="link">
      <geom size="0.0173151 0 0" type="capsule" rgba="0.35 0.55 0.8 1" />
    </default>
    <default class="joint">
      <geom size="0.0242411 0 0" rgba="0.9 0.6 0.2 1" />
    </default>
    <default class="slide">
      <geom size="0.0277042 0 0" type="capsule" rgba="0.5 0.5 0.55 1" />
    </default>
    <default class="closing">
      <geom size="0.0138521 0 0" rgba="0.9 0.6 0.2 0.5" />
    </default>
    <default class="base">
      <geom size="0.0346302 0 0" rgba="0.3 0.3 0.3 1" />
    </default>
    <default class="cable">
      <tendon width="0.00519453" rgba="0.95 0.85 0.1 1" />
    </default>
  </default>
  <worldbody>
    <geom name="base0" class="base" pos="-0.4 0 0" />
    <geom name="base1" class="base" pos="0.4 0 0" />
    <geom name="base2" class="base" pos="0 0.45 0" />
    <camera name="overview" pos="0.541075 -0.97739 1.13155" xyaxes="0.911922 0.410365 0 -0.209246 0.464991 0.860233" />
    <light name="key" pos="0 -0.35217 2.65868" dir="0 0.242536 -0.970143" type="directional" />
    <body name="leg1.link1" pos="-0.4 0 0">
      <joint name="leg1.R1" damping="0.9984" axis="1 0 0" />
      <geom class="joint" />
      <body name="leg1.link2">
        <joint name="leg1.R2" damping="1.306" axis="0 1 0" />
        <geom class="joint" />
        <geom class="slide" fromto="0 0 0 0.12499999999999997 0 0.29999999999999993" />
        <body name="leg1.link3">
          <joint name="leg1.P" type="slide" damping="3.412" axis="0.3846153846153846 0 0.923076923076923" />
          <geom class="joint" />
          <geom class="link" fromto="0 0 0 0.25 0 0.6" />
          <body name="platform" pos="0.25 0 0.6">
            <joint name="leg1.R3" damping="0.03983" axis="0 1 0" />
            <geom class="joint" />
            <geom class="link" fromto="0 0 0 0.3 0 0" />
            <geom class="link" fromto="0 0 0 0.15 0.15 0" />
            <geom class="link" fromto="0 0 0 0.15 0 0.09999999999999998" />
            <body name="carried.link1" pos="0.15 0 0.09999999999999998">
              <joint name="wrist.S[0]" damping="0.002142" axis="1 0 0" />
              <joint name="wrist.S[1]" damping="0.002142" axis="0 1 0" />
              <joint name="wrist.S[2]" damping="8.956e-05" />
              <geom class="joint" />
              <geom class="link" fromto="0 0 0 0 0 -0.09999999999999998" />
              <body name="carried.link2" pos="0 0 -0.09999999999999998">
                <joint name="wrist.spindle" damping="2.805e-05" />
                <geom class="joint" />
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body name="leg2.link1" pos="0.4 0 0">
      <joint name="leg2.R1" damping="0.3464" axis="1 0 0" />
      <geom class="joint" />
      <body name="leg2.link2">
        <joint name="leg2.R2" damping="0.4055" axis="0 1 0" />
        <geom class="joint" />
        <geom class="slide" fromto="0 0 0 -0.12499999999999997 0 0.29999999999999993" />
        <body name="leg2.link3">
          <joint name="leg2.P" type="slide" damping="1.75" axis="-0.3846153846153846 0 0.923076923076923" />
          <geom class="joint" />
          <geom class="link" fromto="0 0 0 -0.25 0 0.6" />
          <body name="leg2.R3:end" pos="-0.25 0 0.6">
            <inertial pos="0 0 0" mass="0.1812" diaginertia="0.002415 0.002415 0.002415" />
            <joint name="leg2.R3" damping="0.00483" axis="0 1 0" />
            <geom class="closing" />
          </body>
        </body>
      </body>
    </body>
    <body name="leg3.link1" pos="0 0.45 0">
      <joint name="leg3.S" type="ball" damping="0.2948" />
      <geom class="joint" />
      <geom class="slide" fromto="0 0 0 0 -0.15 0.29999999999999993" />
      <body name="leg3.link2">
        <joint name="leg3.P" type="slide" damping="1.789" axis="0 -0.447213595499958 0.8944271909999159" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0 -0.30000000000000004 0.6" />
        <body name="leg3.R:end" pos="0 -0.30000000000000004 0.6">
          <inertial pos="0 0 0" mass="0.1812" diaginertia="0.002415 0.002415 0.002415" />
          <joint name="leg3.R" damping="0.00483" axis="1 0 0" />
          <geom class="closing" />
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <weld name="leg2.R3:weld" body1="leg2.R3:end" body2="platform" anchor="0.3 0 0" relpose="0 0 0 1 0 0 0" />
    <weld name="leg3.R:weld" body1="leg3.R:end" body2="platform" anchor="0.15 0.15 0" relpose="0 0 0 1 0 0 0" />
  </equality>
  <actuator>
    <position name="leg1.P" joint="leg1.P" ctrlrange="-0.05771698190307598 0.05771698190307598" forcerange="-641.3 641.3" kp="2778" kv="205.7" />
    <position name="leg2.P" joint="leg2.P" ctrlrange="-0.05771698190307598 0.05771698190307598" forcerange="-627.8 627.8" kp="2719" kv="202.6" />
    <position name="leg3.P" joint="leg3.P" ctrlrange="-0.05771698190307598 0.05771698190307598" forcerange="-208.4 208.4" kp="902.8" kv="143.7" />
    <position name="wrist.S[0]" joint="wrist.S[0]" ctrlrange="-0.25 0.25" forcerange="-0.1692 0.1692" kp="0.1692" kv="0.02692" />
    <position name="wrist.S[1]" joint="wrist.S[1]" ctrlrange="-0.25 0.25" forcerange="-0.1692 0.1692" kp="0.1692" kv="0.02692" />
    <position name="wrist.S[2]" joint="wrist.S[2]" ctrlrange="-0.25 0.25" forcerange="-0.007071 0.007071" kp="0.007071" kv="0.001125" />
    <position name="wrist.spindle" joint="wrist.spindle" ctrlrange="-0.25 0.25" forcerange="-0.002215 0.002215" kp="0.002215" kv="0.0003525" />
  </actuator>
  <keyframe>
    <key name="assembled" />
  </keyframe>
</mujoco>
