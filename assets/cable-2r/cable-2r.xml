<mujoco model="cable-2r">
  <compiler angle="radian" />
  <option timestep="0.001" tolerance="1e-10" integrator="implicitfast" />
  <size nkey="1" />
  <statistic meansize="0.0171026" extent="1.14018" center="0.35 0 0" />
  <default>
    <geom contype="0" conaffinity="0" />
    <site size="0.0102616 0.005 0.005" rgba="0.9 0.2 0.2 1" />
    <equality solref="0.002" solimp="0.999 0.9999" />
    <default class="link">
      <geom size="0.0171026 0 0" type="capsule" rgba="0.35 0.55 0.8 1" />
    </default>
    <default class="joint">
      <geom size="0.0239437 0 0" rgba="0.9 0.6 0.2 1" />
    </default>
    <default class="slide">
      <geom size="0.0273642 0 0" type="capsule" rgba="0.5 0.5 0.55 1" />
    </default>
    <default class="closing">
      <geom size="0.0136821 0 0" rgba="0.9 0.6 0.2 0.5" />
    </default>
    <default class="base">
      <geom size="0.0342053 0 0" rgba="0.3 0.3 0.3 1" />
    </default>
    <default class="cable">
      <tendon width="0.00513079" rgba="0.95 0.85 0.1 1" />
    </default>
  </default>
  <worldbody>
    <geom name="base0" class="base" />
    <geom name="base1" class="base" pos="-0.1 0.3 0" />
    <geom name="base2" class="base" pos="-0.1 -0.3 0" />
    <geom name="base3" class="base" pos="0.8 0.35 0" />
    <geom name="base4" class="base" pos="0.8 -0.35 0" />
    <site name="c1:anchor" pos="-0.1 0.3 0" />
    <site name="c2:anchor" pos="-0.1 -0.3 0" />
    <site name="c3:anchor" pos="0.8 0.35 0" />
    <site name="c4:anchor" pos="0.8 -0.35 0" />
    <camera name="overview" pos="0.884436 -1.18764 0.771963" xyaxes="0.911922 0.410365 0 -0.209246 0.464991 0.860233" />
    <light name="key" pos="0.35 -0.570088 2.28035" dir="0 0.242536 -0.970143" type="directional" />
    <body name="link1">
      <joint name="shoulder" damping="0.1763" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0.4 0 0" />
      <geom class="link" fromto="0 0 0 0.25 0 0" />
      <site name="c1:attachment" pos="0.25 0 0" />
      <site name="c2:attachment" pos="0.25 0 0" />
      <body name="link2" pos="0.4 0 0">
        <joint name="elbow" damping="0.005851" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0.19999999999999996 0 0" />
        <site name="c3:attachment" pos="0.19999999999999996 0 0" />
        <site name="c4:attachment" pos="0.19999999999999996 0 0" />
      </body>
    </body>
  </worldbody>
  <tendon>
    <spatial name="c1" class="cable">
      <site site="c1:anchor" />
      <site site="c1:attachment" />
    </spatial>
    <spatial name="c2" class="cable">
      <site site="c2:anchor" />
      <site site="c2:attachment" />
    </spatial>
    <spatial name="c3" class="cable">
      <site site="c3:anchor" />
      <site site="c3:attachment" />
    </spatial>
    <spatial name="c4" class="cable">
      <site site="c4:anchor" />
      <site site="c4:attachment" />
    </spatial>
  </tendon>
  <actuator>
    <motor name="c1" tendon="c1" ctrlrange="0 18.81" gear="-1" />
    <motor name="c2" tendon="c2" ctrlrange="0 18.81" gear="-1" />
    <motor name="c3" tendon="c3" ctrlrange="0 18.81" gear="-1" />
    <motor name="c4" tendon="c4" ctrlrange="0 18.81" gear="-1" />
  </actuator>
  <sensor>
    <actuatorfrc actuator="c1" name="c1:tension" />
    <actuatorfrc actuator="c2" name="c2:tension" />
    <actuatorfrc actuator="c3" name="c3:tension" />
    <actuatorfrc actuator="c4" name="c4:tension" />
  </sensor>
  <keyframe>
    <key name="assembled" />
  </keyframe>
</mujoco>
