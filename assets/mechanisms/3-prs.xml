<?xml version="1.0" encoding="utf-8"?>
<mechanism version="1" name="3-prs" topology="parallel">
  <description>3-PRS platform with vertical actuated slides (1T2R).</description>
  <source>Carretero, Podhorodeski, Nahon &amp; Gosselin 2000 (J. Mech. Des. 122(1)); Tsai 1999</source>
  <leg name="leg1">
    <joint type="P" name="leg1.P" point="0.3 0.0 0.0" axis="0.0 0.0 1.0" actuated="true"/>
    <joint type="R" name="leg1.R" point="0.3 0.0 0.1" axis="-0.0 1.0 0.0"/>
    <joint type="S" name="leg1.S" point="0.15 0.0 0.45" axes="1.0 0.0 0.0; 0.0 1.0 0.0; 0.0 0.0 1.0"/>
  </leg>
  <leg name="leg2">
    <joint type="P" name="leg2.P" point="-0.14999999999999994 0.2598076211353316 0.0" axis="0.0 0.0 1.0" actuated="true"/>
    <joint type="R" name="leg2.R" point="-0.14999999999999994 0.2598076211353316 0.1" axis="-0.8660254037844388 -0.49999999999999983 0.0"/>
    <joint type="S" name="leg2.S" point="-0.07499999999999997 0.1299038105676658 0.45" axes="1.0 0.0 0.0; 0.0 1.0 0.0; 0.0 0.0 1.0"/>
  </leg>
  <leg name="leg3">
    <joint type="P" name="leg3.P" point="-0.15000000000000013 -0.2598076211353315 0.0" axis="0.0 0.0 1.0" actuated="true"/>
    <joint type="R" name="leg3.R" point="-0.15000000000000013 -0.2598076211353315 0.1" axis="0.8660254037844384 -0.5000000000000004 0.0"/>
    <joint type="S" name="leg3.S" point="-0.07500000000000007 -0.12990381056766576 0.45" axes="1.0 0.0 0.0; 0.0 1.0 0.0; 0.0 0.0 1.0"/>
  </leg>
</mechanism>
