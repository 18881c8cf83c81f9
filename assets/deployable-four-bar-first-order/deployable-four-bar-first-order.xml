<mujoco model="deployable-four-bar-first-order">
  <compiler angle="radian" />
  <option timestep="0.001" tolerance="1e-10" integrator="implicitfast" />
  <size nkey="1" />
  <statistic meansize="0.010227" extent="0.681801" center="0.0292893 0 0.279289" />
  <default>
    <geom contype="0" conaffinity="0" />
    <site size="0.00613621 0.005 0.005" rgba="0.9 0.2 0.2 1" />
    <equality solref="0.002" solimp="0.999 0.9999" />
    <default class="link">
      <geom size="0.010227 0 0" type="capsule" rgba="0.35 0.55 0.8 1" />
    </default>
    <default class="joint">
      <geom size="0.0143178 0 0" rgba="0.9 0.6 0.2 1" />
    </default>
    <default class="slide">
      <geom size="0.0163632 0 0" type="capsule" rgba="0.5 0.5 0.55 1" />
    </default>
    <default class="closing">
      <geom size="0.00818161 0 0" rgba="0.9 0.6 0.2 0.5" />
    </default>
    <default class="base">
      <geom size="0.020454 0 0" rgba="0.3 0.3 0.3 1" />
    </default>
    <default class="cable">
      <tendon width="0.0030681" rgba="0.95 0.85 0.1 1" />
    </default>
  </default>
  <worldbody>
    <geom name="base0" class="base" pos="-0.19142135623730955 -0.25 0.20857864376269047" />
    <geom name="base1" class="base" pos="-0.09142135623730953 -0.25 0.20857864376269047" />
    <geom name="base2" class="base" pos="0.25 -0.19142135623730955 0.20857864376269047" />
    <geom name="base3" class="base" pos="0.25 -0.09142135623730953 0.20857864376269047" />
    <geom name="base4" class="base" pos="0.19142135623730955 0.25 0.20857864376269047" />
    <geom name="base5" class="base" pos="0.09142135623730953 0.25 0.20857864376269047" />
    <camera name="overview" pos="0.348871 -0.710182 0.740907" xyaxes="0.911922 0.410365 0 -0.209246 0.464991 0.860233" />
    <light name="key" pos="0.0292893 -0.340901 1.64289" dir="0 0.242536 -0.970143" type="directional" />
    <body name="crank1.Pa.b1.link1" pos="-0.19142135623730955 -0.25 0.20857864376269047">
      <joint name="crank1.crank1" damping="0.06014" axis="0 1 0" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0.14142135623730953 0 0.1414213562373095" />
      <body name="crank1.link1" pos="0.14142135623730953 0 0.1414213562373095">
        <joint name="crank1.coupler1" damping="0.009994" axis="0 1 0" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0.10000000000000002 0 0" />
        <geom class="link" fromto="0 0 0 0.05000000000000002 0 0" />
        <body name="platform" pos="0.05000000000000002 0 0">
          <joint name="crank1.R" damping="0.03879" />
          <geom class="joint" />
          <geom class="link" fromto="0 0 0 0.25 0.25 0" />
          <geom class="link" fromto="0 0 0 0 0.5 0" />
        </body>
      </body>
    </body>
    <body name="crank1.Pa.b2.link1" pos="-0.09142135623730953 -0.25 0.20857864376269047">
      <joint name="crank1.crank2" damping="0.005279" axis="0 1 0" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0.14142135623730953 0 0.1414213562373095" />
      <body name="crank1.coupler2:end" pos="0.14142135623730953 0 0.1414213562373095">
        <inertial pos="0 0 0" mass="0.03734" diaginertia="0.0001736 0.0001736 0.0001736" />
        <joint name="crank1.coupler2" damping="0.0003472" axis="0 1 0" />
        <geom class="closing" />
      </body>
    </body>
    <body name="crank2.Pa.b1.link1" pos="0.25 -0.19142135623730955 0.20857864376269047">
      <joint name="crank2.crank1" damping="0.01383" axis="-1 0 0" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0 0.14142135623730953 0.1414213562373095" />
      <body name="crank2.link1" pos="0 0.14142135623730953 0.1414213562373095">
        <joint name="crank2.coupler1" damping="0.0008468" axis="-1 0 0" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0 0.10000000000000002 0" />
        <geom class="link" fromto="0 0 0 0 0.05000000000000002 0" />
        <body name="crank2.R:end" pos="0 0.05000000000000002 0">
          <inertial pos="0 0 0" mass="0.03734" diaginertia="0.0001736 0.0001736 0.0001736" />
          <joint name="crank2.R" damping="0.0003472" />
          <geom class="closing" />
        </body>
      </body>
    </body>
    <body name="crank2.Pa.b2.link1" pos="0.25 -0.09142135623730953 0.20857864376269047">
      <joint name="crank2.crank2" damping="0.005279" axis="-1 0 0" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0 0.14142135623730953 0.1414213562373095" />
      <body name="crank2.coupler2:end" pos="0 0.14142135623730953 0.1414213562373095">
        <inertial pos="0 0 0" mass="0.03734" diaginertia="0.0001736 0.0001736 0.0001736" />
        <joint name="crank2.coupler2" damping="0.0003472" axis="-1 0 0" />
        <geom class="closing" />
      </body>
    </body>
    <body name="crank3.Pa.b1.link1" pos="0.19142135623730955 0.25 0.20857864376269047">
      <joint name="crank3.crank1" damping="0.009253" axis="0 -1 0" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 -0.14142135623730953 0 0.1414213562373095" />
      <body name="crank3.link1" pos="-0.14142135623730953 0 0.1414213562373095">
        <joint name="crank3.coupler1" damping="0.0003129" axis="0 -1 0" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 -0.10000000000000002 0 0" />
        <geom class="link" fromto="0 0 0 -0.05000000000000002 0 0" />
      </body>
    </body>
    <body name="crank3.Pa.b2.link1" pos="0.09142135623730953 0.25 0.20857864376269047">
      <joint name="crank3.crank2" damping="0.005279" axis="0 -1 0" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 -0.14142135623730953 0 0.1414213562373095" />
      <body name="crank3.coupler2:end" pos="-0.14142135623730953 0 0.1414213562373095">
        <inertial pos="0 0 0" mass="0.03734" diaginertia="0.0001736 0.0001736 0.0001736" />
        <joint name="crank3.coupler2" damping="0.0003472" axis="0 -1 0" />
        <geom class="closing" />
      </body>
    </body>
  </worldbody>
  <equality>
    <weld name="crank1.coupler2:weld" body1="crank1.coupler2:end" body2="crank1.link1" anchor="0.10000000000000002 0 0" relpose="0 0 0 1 0 0 0" />
    <weld name="crank2.coupler2:weld" body1="crank2.coupler2:end" body2="crank2.link1" anchor="0 0.10000000000000002 0" relpose="0 0 0 1 0 0 0" />
    <weld name="crank2.R:weld" body1="crank2.R:end" body2="platform" anchor="0.25 0.25 0" relpose="0 0 0 1 0 0 0" />
    <weld name="crank3.coupler2:weld" body1="crank3.coupler2:end" body2="crank3.link1" anchor="-0.10000000000000002 0 0" relpose="0 0 0 1 0 0 0" />
    <connect name="crank3.S:connect" body1="crank3.link1" body2="platform" anchor="-0.05000000000000002 0 0" />
  </equality>
  <actuator>
    <position name="crank1.crank1" joint="crank1.crank1" ctrlrange="-0.00390625 0.00390625" forcerange="-28.75 28.75" kp="1840" kv="14.72" />
  </actuator>
  <keyframe>
    <key name="assembled" />
  </keyframe>
</mujoco>
