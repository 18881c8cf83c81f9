<?xml version="1.0" encoding="utf-8"?>
<mechanism version="1" name="3-rps" topology="parallel">
  <description>3-RPS in-parallel platform: translation along z and two rotations (1T2R).</description>
  <source>Hunt 1983 (J. Mech. Trans. Autom. Des. 105(4))</source>
  <leg name="leg1">
    <joint type="R" name="leg1.R" point="0.3 0.0 0.0" axis="-0.0 1.0 0.0"/>
    <joint type="P" name="leg1.P" point="0.3 0.0 0.0" axis="-0.35112344158839165 0.0 0.9363291775690444" actuated="true"/>
    <joint type="S" name="leg1.S" point="0.15 0.0 0.4" axes="1.0 0.0 0.0; 0.0 1.0 0.0; 0.0 0.0 1.0"/>
  </leg>
  <leg name="leg2">
    <joint type="R" name="leg2.R" point="-0.14999999999999994 0.2598076211353316 0.0" axis="-0.8660254037844388 -0.49999999999999983 0.0"/>
    <joint type="P" name="leg2.P" point="-0.14999999999999994 0.2598076211353316 0.0" axis="0.17556172079419574 -0.30408182027976866 0.9363291775690444" actuated="true"/>
    <joint type="S" name="leg2.S" point="-0.07499999999999997 0.1299038105676658 0.4" axes="1.0 0.0 0.0; 0.0 1.0 0.0; 0.0 0.0 1.0"/>
  </leg>
  <leg name="leg3">
    <joint type="R" name="leg3.R" point="-0.15000000000000013 -0.2598076211353315 0.0" axis="0.8660254037844384 -0.5000000000000004 0.0"/>
    <joint type="P" name="leg3.P" point="-0.15000000000000013 -0.2598076211353315 0.0" axis="0.175561720794196 0.30408182027976854 0.9363291775690444" actuated="true"/>
    <joint type="S" name="leg3.S" point="-0.07500000000000007 -0.12990381056766576 0.4" axes="1.0 0.0 0.0; 0.0 1.0 0.0; 0.0 0.0 1.0"/>
  </leg>
</mechanism>
