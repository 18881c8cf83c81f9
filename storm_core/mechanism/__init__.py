"""Joints, legs, mechanisms and their kinematics; general graphs of bodies and joints."""
