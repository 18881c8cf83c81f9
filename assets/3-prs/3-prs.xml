<mujoco model="3-prs">
  <compiler angle="radian" />
  <option timestep="0.001" tolerance="1e-10" integrator="implicitfast" />
  <size nkey="1" />
  <statistic meansize="0.0123238" extent="0.821584" center="0.075 0 0.225" />
  <default>
    <geom contype="0" conaffinity="0" />
    <site size="0.00739425 0.005 0.005" rgba="0.9 0.2 0.2 1" />
    <equality solref="0.002" solimp="0.999 0.9999" />
    <default class="link">
      <geom size="0.0123238 0 0" type="capsule" rgba="0.35 0.55 0.8 1" />
    </default>
    <default class="joint">
      <geom size="0.0172533 0 0" rgba="0.9 0.6 0.2 1" />
    </default>
    <default class="slide">
      <geom size="0.019718 0 0" type="capsule" rgba="0.5 0.5 0.55 1" />
    </default>
    <default class="closing">
      <geom size="0.00985901 0 0" rgba="0.9 0.6 0.2 0.5" />
    </default>
    <default class="base">
      <geom size="0.0246475 0 0" rgba="0.3 0.3 0.3 1" />
    </default>
    <default class="cable">
      <tendon width="0.00369713" rgba="0.95 0.85 0.1 1" />
    </default>
  </default>
  <worldbody>
    <geom name="base0" class="base" pos="0.3 0 0" />
    <geom name="base1" class="base" pos="-0.14999999999999994 0.2598076211353316 0" />
    <geom name="base2" class="base" pos="-0.15000000000000013 -0.2598076211353315 0" />
    <camera name="overview" pos="0.460102 -0.855783 0.781259" xyaxes="0.911922 0.410365 0 -0.209246 0.464991 0.860233" />
    <light name="key" pos="0.075 -0.410792 1.86817" dir="0 0.242536 -0.970143" type="directional" />
    <body name="leg1.link1" pos="0.3 0 0">
      <joint name="leg1.P" type="slide" damping="1.146" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0 0 0.1" />
      <body name="leg1.link2" pos="0 0 0.1">
        <joint name="leg1.R" damping="0.1284" axis="0 1 0" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 -0.15 0 0.35" />
        <body name="platform" pos="-0.15 0 0.35">
          <joint name="leg1.S" type="ball" damping="0.008201" />
          <geom class="joint" />
          <geom class="link" fromto="0 0 0 -0.22499999999999998 0.1299038105676658 0" />
          <geom class="link" fromto="0 0 0 -0.22500000000000006 -0.12990381056766576 0" />
        </body>
      </body>
    </body>
    <body name="leg2.link1" pos="-0.14999999999999994 0.2598076211353316 0">
      <joint name="leg2.P" type="slide" damping="0.5762" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0 0 0.1" />
      <body name="leg2.link2" pos="0 0 0.1">
        <joint name="leg2.R" damping="0.01875" axis="-0.8660254037844388 -0.49999999999999983 0" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0.07499999999999997 -0.1299038105676658 0.35" />
      </body>
    </body>
    <body name="leg3.link1" pos="-0.15000000000000013 -0.2598076211353315 0">
      <joint name="leg3.P" type="slide" damping="0.5762" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0 0 0.1" />
      <body name="leg3.link2" pos="0 0 0.1">
        <joint name="leg3.R" damping="0.01875" axis="0.8660254037844384 -0.5000000000000004 0" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0.07500000000000007 0.12990381056766576 0.35" />
      </body>
    </body>
  </worldbody>
  <equality>
    <connect name="leg2.S:connect" body1="leg2.link2" body2="platform" anchor="0.07499999999999997 -0.1299038105676658 0.35" />
    <connect name="leg3.S:connect" body1="leg3.link2" body2="platform" anchor="0.07500000000000007 0.12990381056766576 0.35" />
  </equality>
  <actuator>
    <position name="leg1.P" joint="leg1.P" ctrlrange="-0.04107919181288747 0.04107919181288747" forcerange="-173.2 173.2" kp="1054" kv="41.1" />
    <position name="leg2.P" joint="leg2.P" ctrlrange="-0.04107919181288747 0.04107919181288747" forcerange="-138.9 138.9" kp="845.4" kv="33.6" />
    <position name="leg3.P" joint="leg3.P" ctrlrange="-0.04107919181288747 0.04107919181288747" forcerange="-138.9 138.9" kp="845.4" kv="33.6" />
  </actuator>
  <keyframe>
    <key name="assembled" />
  </keyframe>
</mujoco>
