<?xml version="1.0" encoding="utf-8"?>
<mechanism version="1" name="four-bar" topology="loop" loop_size="4">
  <description>Planar four-bar crank-rocker analysed as two 2R legs to the coupler (Fig. 4).</description>
  <source>STORM paper, Sec. III-A, Fig. 4</source>
  <leg name="leg1">
    <joint type="R" name="crank" point="0.0 0.0 0.0" axis="0.0 0.0 1.0" actuated="true"/>
    <joint type="R" name="crank_coupler" point="0.06483627670417677 0.10097651817694758 0.0" axis="0.0 0.0 1.0"/>
  </leg>
  <leg name="leg2">
    <joint type="R" name="rocker" point="0.4 0.0 0.0" axis="0.0 0.0 1.0" inverted="true"/>
    <joint type="R" name="coupler_rocker" point="0.3667564132594319 0.2780195387749256 0.0" axis="0.0 0.0 1.0" inverted="true"/>
  </leg>
  <joint_order>
    <item joint="crank"/>
    <item joint="crank_coupler"/>
    <item joint="coupler_rocker"/>
    <item joint="rocker"/>
  </joint_order>
</mechanism>
