"""Screws, twists and wrenches; screw systems, their reciprocals and rank decisions (STORM Sec. II-B..D)."""
