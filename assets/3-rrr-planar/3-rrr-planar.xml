<mujoco model="3-rrr-planar">
  <compiler angle="radian" />
  <option timestep="0.001" tolerance="1e-10" integrator="implicitfast" />
  <size nkey="1" />
  <statistic meansize="0.0147841" extent="0.98561" center="0 0.0494909 0" />
  <default>
    <geom contype="0" conaffinity="0" />
    <site size="0.00887049 0.005 0.005" rgba="0.9 0.2 0.2 1" />
    <equality solref="0.002" solimp="0.999 0.9999" />
    <default class="link">
      <geom size="0.0147841 0 0" type="capsule" rgba="0.35 0.55 0.8 1" />
    </default>
    <default class="joint">
      <geom size="0.0206978 0 0" rgba="0.9 0.6 0.2 1" />
    </default>
    <default class="slide">
      <geom size="0.0236546 0 0" type="capsule" rgba="0.5 0.5 0.55 1" />
    </default>
    <default class="closing">
      <geom size="0.0118273 0 0" rgba="0.9 0.6 0.2 0.5" />
    </default>
    <default class="base">
      <geom size="0.0295683 0 0" rgba="0.3 0.3 0.3 1" />
    </default>
    <default class="cable">
      <tendon width="0.00443524" rgba="0.95 0.85 0.1 1" />
    </default>
  </default>
  <worldbody>
    <geom name="base0" class="base" pos="2.4492935982947065e-17 0.4 0" />
    <geom name="base1" class="base" pos="-0.34641016151377557 -0.1999999999999999 0" />
    <geom name="base2" class="base" pos="0.34641016151377535 -0.20000000000000018 0" />
    <camera name="overview" pos="0.461986 -0.977145 0.667314" xyaxes="0.911922 0.410365 0 -0.209246 0.464991 0.860233" />
    <light name="key" pos="0 -0.443314 1.97122" dir="0 0.242536 -0.970143" type="directional" />
    <body name="leg1.link1" pos="2.4492935982947065e-17 0.4 0">
      <joint name="leg1.base" damping="0.1273" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0.2007952702980045 -0.14893374173084922 0" />
      <body name="leg1.link2" pos="0.2007952702980045 -0.14893374173084922 0">
        <joint name="leg1.elbow" damping="0.06276" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 -0.19077861196268736 -0.16156584174134822 0" />
        <body name="platform" pos="-0.19077861196268736 -0.16156584174134822 0">
          <joint name="leg1.platform" damping="0.005665" />
          <geom class="joint" />
          <geom class="link" fromto="0 0 0 -0.07119487590318585 -0.15789645228797877 0" />
          <geom class="link" fromto="0 0 0 0.10114490089723424 -0.14060479729542902 0" />
        </body>
      </body>
    </body>
    <body name="leg2.link1" pos="-0.34641016151377557 -0.1999999999999999 0">
      <joint name="leg2.base" damping="0.06351" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0.06112979021433196 0.24241111515017574 0" />
      <body name="leg2.link2" pos="0.06112979021433196 0.24241111515017574 0">
        <joint name="leg2.elbow" damping="0.02436" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0.22410215373157494 -0.11080715091035205 0" />
        <body name="leg2.platform:end" pos="0.22410215373157494 -0.11080715091035205 0">
          <inertial pos="0 0 0" mass="0.1128" diaginertia="0.001096 0.001096 0.001096" />
          <joint name="leg2.platform" damping="0.002192" />
          <geom class="closing" />
        </body>
      </body>
    </body>
    <body name="leg3.link1" pos="0.34641016151377535 -0.20000000000000018 0">
      <joint name="leg3.base" damping="0.05482" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 -0.2286817432858561 -0.10101811861117688 0" />
      <body name="leg3.link2" pos="-0.2286817432858561 -0.10101811861117688 0">
        <joint name="leg3.elbow" damping="0.02436" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 -0.006566858995367825 0.24991373784355062 0" />
        <body name="leg3.platform:end" pos="-0.006566858995367825 0.24991373784355062 0">
          <inertial pos="0 0 0" mass="0.1128" diaginertia="0.001096 0.001096 0.001096" />
          <joint name="leg3.platform" damping="0.002192" />
          <geom class="closing" />
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <weld name="leg2.platform:weld" body1="leg2.platform:end" body2="platform" anchor="-0.07119487590318585 -0.15789645228797877 0" relpose="0 0 0 1 0 0 0" />
    <weld name="leg3.platform:weld" body1="leg3.platform:end" body2="platform" anchor="0.10114490089723424 -0.14060479729542902 0" relpose="0 0 0 1 0 0 0" />
  </equality>
  <actuator>
    <position name="leg1.base" joint="leg1.base" ctrlrange="-0.25 0.25" forcerange="-6.416 6.416" kp="6.416" kv="1.021" />
    <position name="leg2.base" joint="leg2.base" ctrlrange="-0.25 0.25" forcerange="-6.399 6.399" kp="6.399" kv="1.019" />
    <position name="leg3.base" joint="leg3.base" ctrlrange="-0.25 0.25" forcerange="-5.726 5.726" kp="5.726" kv="0.9112" />
  </actuator>
  <keyframe>
    <key name="assembled" />
  </keyframe>
</mujoco>
