<?xml version="1.0" encoding="utf-8"?>
<mechanism version="1" name="sarrus" topology="parallel">
  <description>Sarrus linkage: two hinged 3R chains give the top plate a straight-line translation.</description>
  <source>Sarrus 1853 (C. R. Acad. Sci. Paris 36)</source>
  <leg name="leg1">
    <joint type="R" name="leg1.base" point="0.0 -0.15 0.0" axis="1.0 0.0 0.0" actuated="true"/>
    <joint type="R" name="leg1.knee" point="0.0 -0.25 0.15" axis="1.0 0.0 0.0"/>
    <joint type="R" name="leg1.top" point="0.0 -0.15 0.3" axis="1.0 0.0 0.0"/>
  </leg>
  <leg name="leg2">
    <joint type="R" name="leg2.base" point="0.15 0.0 0.0" axis="0.0 1.0 0.0"/>
    <joint type="R" name="leg2.knee" point="0.25 0.0 0.15" axis="0.0 1.0 0.0"/>
    <joint type="R" name="leg2.top" point="0.15 0.0 0.3" axis="0.0 1.0 0.0"/>
  </leg>
</mechanism>
