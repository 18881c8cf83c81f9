<?xml version="1.0" encoding="utf-8"?>
<mechanism version="1" name="bennett" topology="loop" loop_size="4">
  <description>Bennett's spatial 4R linkage (a skew isogram): mobile although CGK gives -2.</description>
  <source>Bennett 1903 (Engineering 76)</source>
  <leg name="leg1">
    <joint type="R" name="A" point="0.2 0.0 0.1" axis="-0.7001400420140049 0.14002800840280097 0.7001400420140049" actuated="true"/>
    <joint type="R" name="B" point="0.05 0.25 -0.1" axis="0.0 0.6246950475544244 0.7808688094430303"/>
  </leg>
  <leg name="leg2">
    <joint type="R" name="D" point="-0.05 -0.25 -0.1" axis="0.0 -0.6246950475544244 0.7808688094430303" inverted="true"/>
    <joint type="R" name="C" point="-0.2 0.0 0.1" axis="0.7001400420140049 -0.14002800840280097 0.7001400420140049" inverted="true"/>
  </leg>
  <joint_order>
    <item joint="A"/>
    <item joint="B"/>
    <item joint="C"/>
    <item joint="D"/>
  </joint_order>
</mechanism>
