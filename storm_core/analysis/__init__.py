"""The analysis of a mechanism at a configuration."""

from storm_core.analysis._singular import PoseCheck, pose_check

__all__ = ["PoseCheck", "pose_check"]
