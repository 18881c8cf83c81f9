<?xml version="1.0" encoding="utf-8"?>
<mechanism version="1" name="3-rrr-planar" topology="parallel">
  <description>Planar 3-RRR parallel manipulator (2T1R).</description>
  <source>Gosselin &amp; Angeles 1988 (J. Mech. Trans. Autom. Des. 110(1))</source>
  <leg name="leg1">
    <joint type="R" name="leg1.base" point="2.4492935982947065e-17 0.4 0.0" axis="0.0 0.0 1.0" actuated="true"/>
    <joint type="R" name="leg1.elbow" point="0.20079527029800454 0.2510662582691508 0.0" axis="0.0 0.0 1.0"/>
    <joint type="R" name="leg1.platform" point="0.010016658335317181 0.08950041652780258 0.0" axis="0.0 0.0 1.0"/>
  </leg>
  <leg name="leg2">
    <joint type="R" name="leg2.base" point="-0.34641016151377557 -0.1999999999999999 0.0" axis="0.0 0.0 1.0" actuated="true"/>
    <joint type="R" name="leg2.elbow" point="-0.2852803712994436 0.04241111515017584 0.0" axis="0.0 0.0 1.0"/>
    <joint type="R" name="leg2.platform" point="-0.06117821756786866 -0.06839603576017621 0.0" axis="0.0 0.0 1.0"/>
  </leg>
  <leg name="leg3">
    <joint type="R" name="leg3.base" point="0.34641016151377535 -0.20000000000000018 0.0" axis="0.0 0.0 1.0" actuated="true"/>
    <joint type="R" name="leg3.elbow" point="0.11772841822791925 -0.30101811861117705 0.0" axis="0.0 0.0 1.0"/>
    <joint type="R" name="leg3.platform" point="0.11116155923255143 -0.05110438076762643 0.0" axis="0.0 0.0 1.0"/>
  </leg>
</mechanism>
