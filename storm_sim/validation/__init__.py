"""Validation by simulation: predicted mobility, motion patterns and cable force closure checked in MuJoCo."""
