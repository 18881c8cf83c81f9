"""Joints, legs, mechanisms and their kinematics; general graphs of bodies and joints."""

from storm_core.mechanism._graph import (
    GAP_TOL,
    GraphAnalysis,
    GraphEdge,
    JointGraph,
    analyze_graph,
)
from storm_core.mechanism._joint import FREEDOMS, KINDS, Joint
from storm_core.mechanism._kinematics import closure_error
from storm_core.mechanism._mechanism import TOPOLOGIES, Mechanism
from storm_core.mechanism._parts import Cable, Closure, Coordinate, Coupling, Leg, LoopGap, SubLoop
from storm_core.mechanism._poses import Poses, exp_poses, exp_twists, reference_point, rotation_log

__all__ = [
    # joints
    "FREEDOMS", "KINDS", "Joint",
    # mechanisms and their parts
    "TOPOLOGIES", "Cable", "Closure", "Coordinate", "Coupling", "Leg", "LoopGap", "Mechanism", "SubLoop",
    # kinematics (product of exponentials, STORM eq. 4)
    "Poses", "closure_error", "exp_poses", "exp_twists", "reference_point", "rotation_log",
    # general graphs of bodies and joints
    "GAP_TOL", "GraphAnalysis", "GraphEdge", "JointGraph", "analyze_graph",
]
