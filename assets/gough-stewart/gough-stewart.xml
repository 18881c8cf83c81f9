<mujoco model="gough-stewart">
  <compiler angle="radian" />
  <option timestep="0.001" tolerance="1e-10" integrator="implicitfast" />
  <size nkey="1" />
  <statistic meansize="0.0205821" extent="1.37214" center="0.0647048 0 0.25" />
  <default>
    <geom contype="0" conaffinity="0" />
    <site size="0.0123493 0.005 0.005" rgba="0.9 0.2 0.2 1" />
    <equality solref="0.002" solimp="0.999 0.9999" />
    <default class="link">
      <geom size="0.0205821 0 0" type="capsule" rgba="0.35 0.55 0.8 1" />
    </default>
    <default class="joint">
      <geom size="0.028815 0 0" rgba="0.9 0.6 0.2 1" />
    </default>
    <default class="slide">
      <geom size="0.0329314 0 0" type="capsule" rgba="0.5 0.5 0.55 1" />
    </default>
    <default class="closing">
      <geom size="0.0164657 0 0" rgba="0.9 0.6 0.2 0.5" />
    </default>
    <default class="base">
      <geom size="0.0411642 0 0" rgba="0.3 0.3 0.3 1" />
    </default>
    <default class="cable">
      <tendon width="0.00617464" rgba="0.95 0.85 0.1 1" />
    </default>
  </default>
  <worldbody>
    <geom name="base0" class="base" pos="0.48296291314453416 -0.12940952255126037 0" />
    <geom name="base1" class="base" pos="0.48296291314453416 0.12940952255126037 0" />
    <geom name="base2" class="base" pos="-0.12940952255126043 0.48296291314453416 0" />
    <geom name="base3" class="base" pos="-0.35355339059327373 0.3535533905932738 0" />
    <geom name="base4" class="base" pos="-0.35355339059327384 -0.35355339059327373 0" />
    <geom name="base5" class="base" pos="-0.12940952255126031 -0.48296291314453416 0" />
    <camera name="overview" pos="0.707871 -1.42926 1.17902" xyaxes="0.911922 0.410365 0 -0.209246 0.464991 0.860233" />
    <light name="key" pos="0.0647048 -0.686071 2.99428" dir="0 0.242536 -0.970143" type="directional" />
    <body name="leg1.link1" pos="0.48296291314453416 -0.12940952255126037 0">
      <joint name="leg1.U[0]" damping="2.896" axis="0.292117223797062 -0.9563825215681732 0" />
      <joint name="leg1.U[1]" damping="3.089" axis="0.8321816062018371 0.25418132914020664 0.4928139874393265" />
      <geom class="joint" />
      <geom class="slide" fromto="0 0 0 -0.13541543939428496 -0.041361255902351936 0.25000000000000006" />
      <body name="leg1.link2">
        <joint name="leg1.P" type="slide" damping="8.22" axis="-0.471318683971289 -0.14395945385913622 0.8701346871514498" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 -0.27083087878856993 -0.08272251180470386 0.5" />
        <body name="platform" pos="-0.27083087878856993 -0.08272251180470386 0.5">
          <joint name="leg1.S" type="ball" damping="0.3566" />
          <geom class="joint" />
          <geom class="link" fromto="0 0 0 0 0.42426406871192845 0" />
          <geom class="link" fromto="0 0 0 -0.13448632082520803 0.5019097822426848 0" />
          <geom class="link" fromto="0 0 0 -0.5019097822426847 0.2897777478867205 0" />
          <geom class="link" fromto="0 0 0 -0.5019097822426848 0.134486320825208 0" />
          <geom class="link" fromto="0 0 0 -0.13448632082520817 -0.07764571353075628 0" />
        </body>
      </body>
    </body>
    <body name="leg2.link1" pos="0.48296291314453416 0.12940952255126037 0">
      <joint name="leg2.U[0]" damping="0.249" axis="-0.292117223797062 -0.9563825215681732 0" />
      <joint name="leg2.U[1]" damping="0.249" axis="0.8321816062018371 -0.25418132914020664 0.4928139874393265" />
      <geom class="joint" />
      <geom class="slide" fromto="0 0 0 -0.13541543939428496 0.041361255902351936 0.25000000000000006" />
      <body name="leg2.link2">
        <joint name="leg2.P" type="slide" damping="1.803" axis="-0.471318683971289 0.14395945385913622 0.8701346871514498" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 -0.27083087878856993 0.08272251180470386 0.5" />
      </body>
    </body>
    <body name="leg3.link1" pos="-0.12940952255126043 0.48296291314453416 0">
      <joint name="leg3.U[0]" damping="0.249" axis="0.6821929475149257 0.7311721974753266 0" />
      <joint name="leg3.U[1]" damping="0.249" axis="-0.6362182913040314 0.5935997469628254 0.4928139874393264" />
      <geom class="joint" />
      <geom class="slide" fromto="0 0 0 0.10352761804100834 -0.09659258262890684 0.25000000000000006" />
      <body name="leg3.link2">
        <joint name="leg3.P" type="slide" damping="1.803" axis="0.36033188614259026 -0.3361942266678176 0.8701346871514498" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0.20705523608201665 -0.19318516525781365 0.5" />
      </body>
    </body>
    <body name="leg4.link1" pos="-0.35355339059327373 0.3535533905932738 0">
      <joint name="leg4.U[0]" damping="0.249" axis="0.9743101713119878 0.22521032409284672 0" />
      <joint name="leg4.U[1]" damping="0.249" axis="-0.1959633148978058 0.847781076103032 0.4928139874393264" />
      <geom class="joint" />
      <geom class="slide" fromto="0 0 0 0.03188782135327664 -0.13795383853125875 0.25" />
      <body name="leg4.link2">
        <joint name="leg4.P" type="slide" damping="1.803" axis="0.11098679782869877 -0.48015368052695384 0.8701346871514498" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0.06377564270655328 -0.2759076770625175 0.5" />
      </body>
    </body>
    <body name="leg5.link1" pos="-0.35355339059327384 -0.35355339059327373 0">
      <joint name="leg5.U[0]" damping="0.249" axis="-0.9743101713119877 0.22521032409284691 0" />
      <joint name="leg5.U[1]" damping="0.249" axis="-0.19596331489780597 -0.8477810761030319 0.4928139874393264" />
      <geom class="joint" />
      <geom class="slide" fromto="0 0 0 0.03188782135327667 0.13795383853125875 0.25" />
      <body name="leg5.link2">
        <joint name="leg5.P" type="slide" damping="1.803" axis="0.11098679782869887 0.48015368052695384 0.8701346871514498" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0.06377564270655334 0.2759076770625175 0.5" />
      </body>
    </body>
    <body name="leg6.link1" pos="-0.12940952255126031 -0.48296291314453416 0">
      <joint name="leg6.U[0]" damping="0.249" axis="-0.6821929475149261 0.7311721974753262 0" />
      <joint name="leg6.U[1]" damping="0.249" axis="-0.6362182913040311 -0.5935997469628257 0.4928139874393262" />
      <geom class="joint" />
      <geom class="slide" fromto="0 0 0 0.1035276180410082 0.09659258262890681 0.24999999999999997" />
      <body name="leg6.link2">
        <joint name="leg6.P" type="slide" damping="1.803" axis="0.36033188614258993 0.3361942266678177 0.8701346871514499" />
        <geom class="joint" />
        <geom class="link" fromto="0 0 0 0.2070552360820164 0.19318516525781365 0.5" />
      </body>
    </body>
  </worldbody>
  <equality>
    <connect name="leg2.S:connect" body1="leg2.link2" body2="platform" anchor="-0.27083087878856993 0.08272251180470386 0.5" />
    <connect name="leg3.S:connect" body1="leg3.link2" body2="platform" anchor="0.20705523608201665 -0.19318516525781365 0.5" />
    <connect name="leg4.S:connect" body1="leg4.link2" body2="platform" anchor="0.06377564270655328 -0.2759076770625175 0.5" />
    <connect name="leg5.S:connect" body1="leg5.link2" body2="platform" anchor="0.06377564270655334 0.2759076770625175 0.5" />
    <connect name="leg6.S:connect" body1="leg6.link2" body2="platform" anchor="0.2070552360820164 0.19318516525781365 0.5" />
  </equality>
  <actuator>
    <position name="leg1.P" joint="leg1.P" ctrlrange="-0.06860707376632864 0.06860707376632864" forcerange="-777.9 777.9" kp="2835" kv="254.3" />
    <position name="leg2.P" joint="leg2.P" ctrlrange="-0.06860707376632864 0.06860707376632864" forcerange="-545.8 545.8" kp="1989" kv="196.1" />
    <position name="leg3.P" joint="leg3.P" ctrlrange="-0.06860707376632864 0.06860707376632864" forcerange="-624 624" kp="2274" kv="204.4" />
    <position name="leg4.P" joint="leg4.P" ctrlrange="-0.06860707376632864 0.06860707376632864" forcerange="-523.9 523.9" kp="1909" kv="180.9" />
    <position name="leg5.P" joint="leg5.P" ctrlrange="-0.06860707376632864 0.06860707376632864" forcerange="-469.3 469.3" kp="1710" kv="175.2" />
    <position name="leg6.P" joint="leg6.P" ctrlrange="-0.06860707376632864 0.06860707376632864" forcerange="-801.5 801.5" kp="2921" kv="257.3" />
  </actuator>
  <keyframe>
    <key name="assembled" />
  </keyframe>
</mujoco>
