<mujoco model="deployable-four-bar">
  <compiler angle="radian" />
  <option timestep="0.001" tolerance="1e-10" integrator="implicitfast" />
  <size nkey="1" />
  <statistic meansize="0.0146921" extent="0.979476" center="0.130537 0.130537 0.279289" />
  <default>
    <geom contype="0" conaffinity="0" />
    <site size="0.00881529 0.005 0.005" rgba="0.9 0.2 0.2 1" />
    <equality solref="0.002" solimp="0.999 0.9999" />
    <default class="link">
      <geom size="0.0146921 0 0" type="capsule" rgba="0.35 0.55 0.8 1" />
    </default>
    <default class="joint">
      <geom size="0.020569 0 0" rgba="0.9 0.6 0.2 1" />
    </default>
    <default class="slide">
      <geom size="0.0235074 0 0" type="capsule" rgba="0.5 0.5 0.55 1" />
    </default>
    <default class="closing">
      <geom size="0.0117537 0 0" rgba="0.9 0.6 0.2 0.5" />
    </default>
    <default class="base">
      <geom size="0.0293843 0 0" rgba="0.3 0.3 0.3 1" />
    </default>
    <default class="cable">
      <tendon width="0.00440764" rgba="0.95 0.85 0.1 1" />
    </default>
  </default>
  <worldbody>
    <geom name="base0" class="base" pos="0.3732050807568878 0 0.25" />
    <geom name="base1" class="base" pos="0.4732050807568878 0 0.25" />
    <geom name="base2" class="base" pos="0 0.3732050807568878 0.25" />
    <geom name="base3" class="base" pos="0 0.4732050807568878 0.25" />
    <geom name="base4" class="base" pos="-0.03892695359907648 -0.03892695359907648 0.20857864376269047" />
    <geom name="base5" class="base" pos="0.03178372451957827 0.03178372451957827 0.20857864376269047" />
    <camera name="overview" pos="0.589648 -0.889711 0.94245" xyaxes="0.911922 0.410365 0 -0.209246 0.464991 0.860233" />
    <light name="key" pos="0.130537 -0.359202 2.23824" dir="0 0.242536 -0.970143" type="directional" />
    <body name="crank1.Pa.b1.link1" pos="0.3732050807568878 0 0.25">
      <joint name="crank1.crank1" range="-0.26179938779914913 2.356194490192345" damping="0.1487" axis="0 1 0" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 -0.17320508075688776 0 0.09999999999999998" />
      <body name="crank1.link1" pos="-0.17320508075688776 0 0.09999999999999998">
        <joint name="crank1.coupler1" damping="0.03519" axis="0 1 0" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0.1 0 0" />
        <geom class="link" fromto="0 0 0 0.04999999999999996 0 0" />
        <body name="crank1.link2" pos="0.04999999999999996 0 0">
          <joint name="crank1.R" damping="0.06925" />
          <geom class="joint" />
          <body name="platform">
            <joint name="crank1.C[0]" damping="0.05146" axis="0 1 0" />
            <joint name="crank1.C[1]" type="slide" damping="1.232" axis="0 1 0" />
            <geom class="joint" />
            <geom class="link" fromto="0 0 0 -0.25 0.25 0" />
            <geom class="link" fromto="0 0 0 -0.42677669529663687 -0.17677669529663687 0" />
          </body>
        </body>
      </body>
    </body>
    <body name="crank1.Pa.b2.link1" pos="0.4732050807568878 0 0.25">
      <joint name="crank1.crank2" damping="0.01519" axis="0 1 0" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 -0.17320508075688773 0 0.09999999999999998" />
      <body name="crank1.coupler2:end" pos="-0.17320508075688773 0 0.09999999999999998">
        <inertial pos="0 0 0" mass="0.1107" diaginertia="0.001062 0.001062 0.001062" />
        <joint name="crank1.coupler2" damping="0.002124" axis="0 1 0" />
        <geom class="closing" />
      </body>
    </body>
    <body name="crank2.Pa.b1.link1" pos="0 0.3732050807568878 0.25">
      <joint name="crank2.crank1" range="-0.26179938779914913 2.356194490192345" damping="0.02403" axis="-1 0 0" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0 -0.17320508075688776 0.09999999999999998" />
      <body name="crank2.link1" pos="0 -0.17320508075688776 0.09999999999999998">
        <joint name="crank2.coupler1" damping="0.003597" axis="-1 0 0" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0 0.1 0" />
        <geom class="link" fromto="0 0 0 0 0.04999999999999996 0" />
        <body name="crank2.link2" pos="0 0.04999999999999996 0">
          <joint name="crank2.R" damping="0.002136" />
          <geom class="joint" />
          <body name="crank2.C:end">
            <inertial pos="0 0 0" mass="0.1107" diaginertia="0.001062 0.001062 0.001062" />
            <joint name="crank2.C[0]" damping="0.002124" axis="-1 0 0" />
            <joint name="crank2.C[1]" type="slide" damping="0.2214" axis="-1 0 0" />
            <geom class="closing" />
          </body>
        </body>
      </body>
    </body>
    <body name="crank2.Pa.b2.link1" pos="0 0.4732050807568878 0.25">
      <joint name="crank2.crank2" damping="0.01519" axis="-1 0 0" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0 -0.17320508075688773 0.09999999999999998" />
      <body name="crank2.coupler2:end" pos="0 -0.17320508075688773 0.09999999999999998">
        <inertial pos="0 0 0" mass="0.1107" diaginertia="0.001062 0.001062 0.001062" />
        <joint name="crank2.coupler2" damping="0.002124" axis="-1 0 0" />
        <geom class="closing" />
      </body>
    </body>
    <body name="crank3.Pa.b1.link1" pos="-0.03892695359907648 -0.03892695359907648 0.20857864376269047">
      <joint name="crank3.crank1" range="-0.26179938779914913 2.356194490192345" damping="0.06957" axis="-0.7071067811865476 0.7071067811865476 0" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 -0.17320508075688773 -0.17320508075688773 0.1414213562373095" />
      <body name="crank3.link1" pos="-0.17320508075688773 -0.17320508075688773 0.1414213562373095">
        <joint name="crank3.coupler1" damping="0.004716" axis="-0.7071067811865476 0.7071067811865476 0" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0.07071067811865472 0.07071067811865472 0" />
        <geom class="link" fromto="0 0 0 0.03535533905932736 0.03535533905932736 0" />
        <geom class="slide" fromto="0.03535533905932736 0.03535533905932736 0 0.03535533905932736 0.03535533905932736 0.058768581076359905" />
        <body name="crank3.P:end" pos="0.03535533905932736 0.03535533905932736 0">
          <inertial pos="0 0 0" mass="0.1107" diaginertia="0.001062 0.001062 0.001062" />
          <joint name="crank3.P" type="slide" damping="0.2214" />
          <geom class="closing" />
        </body>
      </body>
    </body>
    <body name="crank3.Pa.b2.link1" pos="0.03178372451957827 0.03178372451957827 0.20857864376269047">
      <joint name="crank3.crank2" damping="0.03121" axis="-0.7071067811865476 0.7071067811865476 0" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 -0.17320508075688779 -0.17320508075688779 0.1414213562373095" />
      <body name="crank3.coupler2:end" pos="-0.17320508075688779 -0.17320508075688779 0.1414213562373095">
        <inertial pos="0 0 0" mass="0.1107" diaginertia="0.001062 0.001062 0.001062" />
        <joint name="crank3.coupler2" damping="0.002124" axis="-0.7071067811865476 0.7071067811865476 0" />
        <geom class="closing" />
      </body>
    </body>
  </worldbody>
  <equality>
    <weld name="crank1.coupler2:weld" body1="crank1.coupler2:end" body2="crank1.link1" anchor="0.1 0 0" relpose="0 0 0 1 0 0 0" />
    <weld name="crank2.coupler2:weld" body1="crank2.coupler2:end" body2="crank2.link1" anchor="0 0.1 0" relpose="0 0 0 1 0 0 0" />
    <weld name="crank2.C:weld" body1="crank2.C:end" body2="platform" anchor="-0.25 0.25 0" relpose="0 0 0 1 0 0 0" />
    <weld name="crank3.coupler2:weld" body1="crank3.coupler2:end" body2="crank3.link1" anchor="0.07071067811865472 0.07071067811865472 0" relpose="0 0 0 1 0 0 0" />
    <weld name="crank3.P:weld" body1="crank3.P:end" body2="platform" anchor="-0.42677669529663687 -0.17677669529663687 0" relpose="0 0 0 1 0 0 0" />
  </equality>
  <actuator>
    <position name="crank1.crank1" joint="crank1.crank1" ctrlrange="-0.26179938779914913 2.356194490192345" forcerange="-180.8 180.8" kp="34.53" kv="4.091" />
  </actuator>
  <keyframe>
    <key name="assembled" />
  </keyframe>
</mujoco>
