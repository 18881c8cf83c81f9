<?xml version="1.0" encoding="utf-8"?>
<mechanism version="1" name="3-upu" topology="parallel">
  <description>Tsai's 3-UPU translational parallel manipulator (3T); equal radii: constraint singular.</description>
  <source>Tsai 1996; Tsai &amp; Joshi 2000 (J. Mech. Des. 122(4)); Zlatanov, Bonev &amp; Gosselin 2002 (ICRA)</source>
  <leg name="leg1">
    <joint type="U" name="leg1.U1" point="0.3 0.0 0.0" axis="-0.0 1.0 0.0" axis2="0.9363291775690445 0.0 0.3511234415883917"/>
    <joint type="P" name="leg1.P" point="0.3 0.0 0.0" axis="-0.3511234415883917 0.0 0.9363291775690445" actuated="true"/>
    <joint type="U" name="leg1.U2" point="0.15 0.0 0.4" axis="0.9363291775690445 0.0 0.3511234415883917" axis2="-0.0 1.0 0.0"/>
  </leg>
  <leg name="leg2">
    <joint type="U" name="leg2.U1" point="-0.14999999999999994 0.2598076211353316 0.0" axis="-0.8660254037844388 -0.49999999999999983 0.0" axis2="-0.4681645887845221 0.8108848540793834 0.3511234415883917"/>
    <joint type="P" name="leg2.P" point="-0.14999999999999994 0.2598076211353316 0.0" axis="0.17556172079419577 -0.3040818202797687 0.9363291775690445" actuated="true"/>
    <joint type="U" name="leg2.U2" point="-0.07499999999999997 0.1299038105676658 0.4" axis="-0.4681645887845221 0.8108848540793834 0.3511234415883917" axis2="-0.8660254037844388 -0.49999999999999983 0.0"/>
  </leg>
  <leg name="leg3">
    <joint type="U" name="leg3.U1" point="-0.15000000000000013 -0.2598076211353315 0.0" axis="0.8660254037844384 -0.5000000000000004 0.0" axis2="-0.46816458878452266 -0.8108848540793829 0.3511234415883917"/>
    <joint type="P" name="leg3.P" point="-0.15000000000000013 -0.2598076211353315 0.0" axis="0.17556172079419602 0.3040818202797686 0.9363291775690445" actuated="true"/>
    <joint type="U" name="leg3.U2" point="-0.07500000000000007 -0.12990381056766576 0.4" axis="-0.46816458878452266 -0.8108848540793829 0.3511234415883917" axis2="0.8660254037844384 -0.5000000000000004 0.0"/>
  </leg>
</mechanism>
