"""Joints, legs, mechanisms and their kinematics; general graphs of bodies and joints."""

from storm_core.mechanism._graph import GAP_TOL

__all__ = ["GAP_TOL"]
