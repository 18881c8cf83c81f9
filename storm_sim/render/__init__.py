"""Off-screen rendering, screw overlays (STORM Table I), stills and videos."""
