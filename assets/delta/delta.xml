<mujoco model="delta">
  <compiler angle="radian" />
  <option timestep="0.001" tolerance="1e-10" integrator="implicitfast" />
  <size nkey="1" />
  <statistic meansize="0.0164618" extent="1.09745" center="0.0911362 0 -0.232554" />
  <default>
    <geom contype="0" conaffinity="0" />
    <site size="0.00987709 0.005 0.005" rgba="0.9 0.2 0.2 1" />
    <equality solref="0.002" solimp="0.999 0.9999" />
    <default class="link">
      <geom size="0.0164618 0 0" type="capsule" rgba="0.35 0.55 0.8 1" />
    </default>
    <default class="joint">
      <geom size="0.0230465 0 0" rgba="0.9 0.6 0.2 1" />
    </default>
    <default class="slide">
      <geom size="0.0263389 0 0" type="capsule" rgba="0.5 0.5 0.55 1" />
    </default>
    <default class="closing">
      <geom size="0.0131694 0 0" rgba="0.9 0.6 0.2 0.5" />
    </default>
    <default class="base">
      <geom size="0.0329236 0 0" rgba="0.3 0.3 0.3 1" />
    </default>
    <default class="cable">
      <tendon width="0.00493854" rgba="0.95 0.85 0.1 1" />
    </default>
  </default>
  <worldbody>
    <geom name="base0" class="base" pos="0.2 0 0" />
    <geom name="base1" class="base" pos="-0.09999999999999996 0.17320508075688776 0" />
    <geom name="base2" class="base" pos="-0.10000000000000009 -0.17320508075688767 0" />
    <camera name="overview" pos="0.605548 -1.14314 0.510485" xyaxes="0.911922 0.410365 0 -0.209246 0.464991 0.860233" />
    <light name="key" pos="0.0911362 -0.548727 1.96235" dir="0 0.242536 -0.970143" type="directional" />
    <body name="leg1.link1" pos="0.2 0 0">
      <joint name="leg1.hip" damping="0.5126" axis="0 1 0" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0.21650635094610965 0 -0.12499999999999999" />
      <body name="leg1.link2" pos="0.21650635094610965 0 -0.12499999999999999">
        <joint name="leg1.elbow" damping="0.445" axis="0 1 0" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0 -0.03 0" />
        <geom class="link" fromto="0 0 0 0 0.03 0" />
        <body name="leg1.Pa.b1.link1" pos="0 -0.03 0">
          <joint name="leg1.Pa.E1" damping="0.2881" axis="-0.6802149504859977 0 0.7330127018922195" />
          <geom class="joint" />
          <geom class="link" fromto="0 0 0 -0.36650635094610967 0 -0.3401074752429988" />
          <body name="leg1.link3" pos="-0.36650635094610967 0 -0.3401074752429988">
            <joint name="leg1.Pa.F1" damping="0.001455" axis="-0.6802149504859977 0 0.7330127018922195" />
            <geom class="joint" />
            <geom class="link" fromto="0 0 0 0 0.06 0" />
            <geom class="link" fromto="0 0 0 0 0.03 0" />
            <body name="platform" pos="0 0.03 0">
              <joint name="leg1.wrist" damping="0.000848" axis="0 1 0" />
              <geom class="joint" />
              <geom class="link" fromto="0 0 0 -0.075 0.04330127018922194 0" />
              <geom class="link" fromto="0 0 0 -0.07500000000000002 -0.04330127018922192 0" />
            </body>
          </body>
        </body>
        <body name="leg1.Pa.b2.link1" pos="0 0.03 0">
          <joint name="leg1.Pa.E2" damping="0.1574" axis="-0.6802149504859977 0 0.7330127018922195" />
          <geom class="joint" />
          <geom class="link" fromto="0 0 0 -0.36650635094610967 0 -0.3401074752429988" />
          <body name="leg1.Pa.F2:end" pos="-0.36650635094610967 0 -0.3401074752429988">
            <inertial pos="0 0 0" mass="0.1557" diaginertia="0.001875 0.001875 0.001875" />
            <joint name="leg1.Pa.F2" damping="0.00375" axis="-0.6802149504859977 0 0.7330127018922195" />
            <geom class="closing" />
          </body>
        </body>
      </body>
    </body>
    <body name="leg2.link1" pos="-0.09999999999999996 0.17320508075688776 0">
      <joint name="leg2.hip" damping="0.473" axis="-0.8660254037844388 -0.49999999999999983 0" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 -0.10825317547305481 0.18750000000000003 -0.12499999999999999" />
      <body name="leg2.link2" pos="-0.10825317547305481 0.18750000000000003 -0.12499999999999999">
        <joint name="leg2.elbow" damping="0.3976" axis="-0.8660254037844388 -0.49999999999999983 0" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0.025980762113533173 0.015000000000000013 0" />
        <geom class="link" fromto="0 0 0 -0.025980762113533173 -0.015000000000000013 0" />
        <body name="leg2.Pa.b1.link1" pos="0.025980762113533173 0.015000000000000013 0">
          <joint name="leg2.Pa.E1" damping="0.2406" axis="0.34010747524299867 -0.5890834271548481 0.7330127018922195" />
          <geom class="joint" />
          <geom class="link" fromto="0 0 0 0.18325317547305478 -0.31740381056766587 -0.3401074752429988" />
          <body name="leg2.link3" pos="0.18325317547305478 -0.31740381056766587 -0.3401074752429988">
            <joint name="leg2.Pa.F1" damping="0.004313" axis="0.34010747524299867 -0.5890834271548481 0.7330127018922195" />
            <geom class="joint" />
            <geom class="link" fromto="0 0 0 -0.05196152422706632 -0.029999999999999985 0" />
            <geom class="link" fromto="0 0 0 -0.02598076211353316 -0.014999999999999993 0" />
            <body name="leg2.wrist:end" pos="-0.02598076211353316 -0.014999999999999993 0">
              <inertial pos="0 0 0" mass="0.1557" diaginertia="0.001875 0.001875 0.001875" />
              <joint name="leg2.wrist" damping="0.00375" axis="-0.8660254037844388 -0.49999999999999983 0" />
              <geom class="closing" />
            </body>
          </body>
        </body>
        <body name="leg2.Pa.b2.link1" pos="-0.025980762113533173 -0.015000000000000013 0">
          <joint name="leg2.Pa.E2" damping="0.1574" axis="0.34010747524299867 -0.5890834271548481 0.7330127018922195" />
          <geom class="joint" />
          <geom class="link" fromto="0 0 0 0.1832531754730548 -0.3174038105676658 -0.3401074752429988" />
          <body name="leg2.Pa.F2:end" pos="0.1832531754730548 -0.3174038105676658 -0.3401074752429988">
            <inertial pos="0 0 0" mass="0.1557" diaginertia="0.001875 0.001875 0.001875" />
            <joint name="leg2.Pa.F2" damping="0.00375" axis="0.34010747524299867 -0.5890834271548481 0.7330127018922195" />
            <geom class="closing" />
          </body>
        </body>
      </body>
    </body>
    <body name="leg3.link1" pos="-0.10000000000000009 -0.17320508075688767 0">
      <joint name="leg3.hip" damping="0.473" axis="0.8660254037844384 -0.5000000000000004 0" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 -0.10825317547305494 -0.18749999999999994 -0.12499999999999999" />
      <body name="leg3.link2" pos="-0.10825317547305494 -0.18749999999999994 -0.12499999999999999">
        <joint name="leg3.elbow" damping="0.3976" axis="0.8660254037844384 -0.5000000000000004 0" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 -0.025980762113533146 0.015000000000000013 0" />
        <geom class="link" fromto="0 0 0 0.025980762113533146 -0.015000000000000013 0" />
        <body name="leg3.Pa.b1.link1" pos="-0.025980762113533146 0.015000000000000013 0">
          <joint name="leg3.Pa.E1" damping="0.2406" axis="0.3401074752429991 0.5890834271548478 0.7330127018922195" />
          <geom class="joint" />
          <geom class="link" fromto="0 0 0 0.183253175473055 0.3174038105676657 -0.3401074752429988" />
          <body name="leg3.link3" pos="0.183253175473055 0.3174038105676657 -0.3401074752429988">
            <joint name="leg3.Pa.F1" damping="0.004313" axis="0.3401074752429991 0.5890834271548478 0.7330127018922195" />
            <geom class="joint" />
            <geom class="link" fromto="0 0 0 0.05196152422706629 -0.030000000000000027 0" />
            <geom class="link" fromto="0 0 0 0.025980762113533146 -0.015000000000000013 0" />
            <body name="leg3.wrist:end" pos="0.025980762113533146 -0.015000000000000013 0">
              <inertial pos="0 0 0" mass="0.1557" diaginertia="0.001875 0.001875 0.001875" />
              <joint name="leg3.wrist" damping="0.00375" axis="0.8660254037844384 -0.5000000000000004 0" />
              <geom class="closing" />
            </body>
          </body>
        </body>
        <body name="leg3.Pa.b2.link1" pos="0.025980762113533146 -0.015000000000000013 0">
          <joint name="leg3.Pa.E2" damping="0.1574" axis="0.3401074752429991 0.5890834271548478 0.7330127018922195" />
          <geom class="joint" />
          <geom class="link" fromto="0 0 0 0.183253175473055 0.3174038105676657 -0.3401074752429988" />
          <body name="leg3.Pa.F2:end" pos="0.183253175473055 0.3174038105676657 -0.3401074752429988">
            <inertial pos="0 0 0" mass="0.1557" diaginertia="0.001875 0.001875 0.001875" />
            <joint name="leg3.Pa.F2" damping="0.00375" axis="0.3401074752429991 0.5890834271548478 0.7330127018922195" />
            <geom class="closing" />
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <weld name="leg1.Pa.F2:weld" body1="leg1.Pa.F2:end" body2="leg1.link3" anchor="0 0.06 0" relpose="0 0 0 1 0 0 0" />
    <weld name="leg2.Pa.F2:weld" body1="leg2.Pa.F2:end" body2="leg2.link3" anchor="-0.05196152422706632 -0.029999999999999985 0" relpose="0 0 0 1 0 0 0" />
    <weld name="leg2.wrist:weld" body1="leg2.wrist:end" body2="platform" anchor="-0.075 0.04330127018922194 0" relpose="0 0 0 1 0 0 0" />
    <weld name="leg3.Pa.F2:weld" body1="leg3.Pa.F2:end" body2="leg3.link3" anchor="0.05196152422706629 -0.030000000000000027 0" relpose="0 0 0 1 0 0 0" />
    <weld name="leg3.wrist:weld" body1="leg3.wrist:end" body2="platform" anchor="-0.07500000000000002 -0.04330127018922192 0" relpose="0 0 0 1 0 0 0" />
  </equality>
  <actuator>
    <position name="leg1.hip" joint="leg1.hip" ctrlrange="-0.25 0.25" forcerange="-198.8 198.8" kp="198.8" kv="12.67" />
    <position name="leg2.hip" joint="leg2.hip" ctrlrange="-0.25 0.25" forcerange="-198.8 198.8" kp="198.8" kv="12.67" />
    <position name="leg3.hip" joint="leg3.hip" ctrlrange="-0.25 0.25" forcerange="-198.8 198.8" kp="198.8" kv="12.67" />
  </actuator>
  <keyframe>
    <key name="assembled" />
  </keyframe>
</mujoco>
