"""Screw readouts of a simulated MuJoCo state, in the project's convention."""
