<mujoco model="3-rrr-spherical">
  <compiler angle="radian" />
  <option timestep="0.001" tolerance="1e-10" integrator="implicitfast" />
  <size nkey="1" />
  <statistic meansize="0.00694573" extent="0.463049" center="-0.00592312 -0.0211325 0.221594" />
  <default>
    <geom contype="0" conaffinity="0" />
    <site size="0.00416744 0.005 0.005" rgba="0.9 0.2 0.2 1" />
    <equality solref="0.002" solimp="0.999 0.9999" />
    <default class="link">
      <geom size="0.00694573 0 0" type="capsule" rgba="0.35 0.55 0.8 1" />
    </default>
    <default class="joint">
      <geom size="0.00972403 0 0" rgba="0.9 0.6 0.2 1" />
    </default>
    <default class="slide">
      <geom size="0.0111132 0 0" type="capsule" rgba="0.5 0.5 0.55 1" />
    </default>
    <default class="closing">
      <geom size="0.00555659 0 0" rgba="0.9 0.6 0.2 0.5" />
    </default>
    <default class="base">
      <geom size="0.0138915 0 0" rgba="0.3 0.3 0.3 1" />
    </default>
    <default class="cable">
      <tendon width="0.00208372" rgba="0.95 0.85 0.1 1" />
    </default>
  </default>
  <worldbody>
    <geom name="base0" class="base" pos="0.04226497308103738 -0.15773502691896263 0.1345299461620748" />
    <geom name="base1" class="base" pos="-0.15773502691896263 0.04226497308103738 0.1345299461620748" />
    <geom name="base2" class="base" pos="0.11547005383792518 0.11547005383792518 0.13452994616207475" />
    <camera name="overview" pos="0.211123 -0.503456 0.535105" xyaxes="0.911922 0.410365 0 -0.209246 0.464991 0.860233" />
    <light name="key" pos="-0.00592312 -0.252657 1.14769" dir="0 0.242536 -0.970143" type="directional" />
    <body name="leg1.link1" pos="0.04226497308103738 -0.15773502691896263 0.1345299461620748">
      <joint name="leg1.base" damping="0.003792" axis="0.21132486540518686 -0.7886751345948129 -0.5773502691896257" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0.10362381031906298 0.2618205167937139 0.02668563135530916" />
      <body name="leg1.link2" pos="0.10362381031906298 0.2618205167937139 0.02668563135530916">
        <joint name="leg1.middle" damping="0.001278" axis="0.7294439170005018 0.5204274493737563 -0.4439221124130801" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 -0.06727243095034224 -0.14546913742499312 0.16944955028225922" />
        <body name="platform" pos="-0.06727243095034224 -0.14546913742499312 0.16944955028225922">
          <joint name="leg1.platform" damping="0.0005378" axis="-0.6551362704146511 0.3448637295853489 -0.6722093983303601" />
          <geom class="joint" />
          <geom class="link" fromto="0 0 0 -0.1592814802494013 -0.03928148024940134 -0.043432422900126944" />
          <geom class="link" fromto="0 0 0 -0.11999999999999998 0.11999999999999998 0" />
        </body>
      </body>
    </body>
    <body name="leg2.link1" pos="-0.15773502691896263 0.04226497308103738 0.1345299461620748">
      <joint name="leg2.base" damping="0.003228" axis="-0.7886751345948129 0.21132486540518686 -0.5773502691896257" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 0.22369766164197302 -0.1716830042166296 -0.022006867997652668" />
      <body name="leg2.link2" pos="0.22369766164197302 -0.1716830042166296 -0.022006867997652668">
        <joint name="leg2.middle" damping="0.000749" axis="0.329813173615052 -0.6470901556779611 -0.6873846091778892" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 -0.1466277625226536 0.04875290333594902 0.1747096267350941" />
        <body name="leg2.platform:end" pos="-0.1466277625226536 0.04875290333594902 0.1747096267350941">
          <inertial pos="0 0 0" mass="0.0117" diaginertia="2.508e-05 2.508e-05 2.508e-05" />
          <joint name="leg2.platform" damping="5.016e-05" axis="0.67220939833036 0.67220939833036 -0.31027254082930217" />
          <geom class="closing" />
        </body>
      </body>
    </body>
    <body name="leg3.link1" pos="0.11547005383792518 0.11547005383792518 0.13452994616207475">
      <joint name="leg3.base" damping="0.003228" axis="0.5773502691896257 0.5773502691896257 -0.5773502691896261" />
      <geom class="joint" />
      <geom class="link" fromto="0 0 0 -0.27219878910604967 -0.07681812324744702 -0.002606750839721006" />
      <body name="leg3.link2" pos="-0.27219878910604967 -0.07681812324744702 -0.002606750839721006">
        <joint name="leg3.middle" damping="0.000749" axis="-0.7836436763406224 0.19325965295239078 -0.5903840233882313" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0.11534508771788261 0.03996442185927997 0.19874193247728944" />
        <body name="leg3.platform:end" pos="0.11534508771788261 0.03996442185927997 0.19874193247728944">
          <inertial pos="0 0 0" mass="0.0117" diaginertia="2.508e-05 2.508e-05 2.508e-05" />
          <joint name="leg3.platform" damping="5.016e-05" axis="0.3448637295853489 -0.6551362704146511 -0.6722093983303601" />
          <geom class="closing" />
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <weld name="leg2.platform:weld" body1="leg2.platform:end" body2="platform" anchor="-0.1592814802494013 -0.03928148024940134 -0.043432422900126944" relpose="0 0 0 1 0 0 0" />
    <weld name="leg3.platform:weld" body1="leg3.platform:end" body2="platform" anchor="-0.11999999999999998 0.11999999999999998 0" relpose="0 0 0 1 0 0 0" />
  </equality>
  <actuator>
    <position name="leg1.base" joint="leg1.base" ctrlrange="-0.25 0.25" forcerange="-1.73 1.73" kp="1.73" kv="0.1271" />
    <position name="leg2.base" joint="leg2.base" ctrlrange="-0.25 0.25" forcerange="-2.33 2.33" kp="2.33" kv="0.1467" />
    <position name="leg3.base" joint="leg3.base" ctrlrange="-0.25 0.25" forcerange="-1.645 1.645" kp="1.645" kv="0.1238" />
  </actuator>
  <keyframe>
    <key name="assembled" />
  </keyframe>
</mujoco>
