<?xml version="1.0" encoding="utf-8"?>
<mechanism version="1" name="exechon" topology="hybrid">
  <description>Exechon parallel module (2 RRPR + 1 SPR legs, 1T2R) carrying a spherical-revolute wrist.</description>
  <source>STORM paper, Sec. III-C, Figs. 7-8; Zoppi, Zlatanov &amp; Molfino 2006 (MMT 41(11))</source>
  <leg name="leg1">
    <joint type="R" name="leg1.R1" point="-0.4 0.0 0.0" axis="1.0 0.0 0.0"/>
    <joint type="R" name="leg1.R2" point="-0.4 0.0 0.0" axis="0.0 1.0 0.0"/>
    <joint type="P" name="leg1.P" point="-0.4 0.0 0.0" axis="0.3846153846153846 0.0 0.923076923076923" actuated="true"/>
    <joint type="R" name="leg1.R3" point="-0.15 0.0 0.6" axis="0.0 1.0 0.0"/>
  </leg>
  <leg name="leg2">
    <joint type="R" name="leg2.R1" point="0.4 0.0 0.0" axis="1.0 0.0 0.0"/>
    <joint type="R" name="leg2.R2" point="0.4 0.0 0.0" axis="0.0 1.0 0.0"/>
    <joint type="P" name="leg2.P" point="0.4 0.0 0.0" axis="-0.3846153846153846 0.0 0.923076923076923" actuated="true"/>
    <joint type="R" name="leg2.R3" point="0.15 0.0 0.6" axis="0.0 1.0 0.0"/>
  </leg>
  <leg name="leg3">
    <joint type="S" name="leg3.S" point="0.0 0.45 0.0" axes="1.0 0.0 0.0; 0.0 1.0 0.0; 0.0 0.0 1.0"/>
    <joint type="P" name="leg3.P" point="0.0 0.45 0.0" axis="0.0 -0.447213595499958 0.8944271909999159" actuated="true"/>
    <joint type="R" name="leg3.R" point="0.0 0.15 0.6" axis="1.0 0.0 0.0"/>
  </leg>
  <carried>
    <joint type="S" name="wrist.S" point="0.0 0.0 0.7" axes="1.0 0.0 0.0; 0.0 1.0 0.0; 0.0 0.0 1.0" actuated="true"/>
    <joint type="R" name="wrist.spindle" point="0.0 0.0 0.6" axis="0.0 0.0 1.0" actuated="true"/>
  </carried>
</mechanism>
