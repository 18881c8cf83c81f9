"""Cable-driven chains: cable wrenches, structure matrix, force closure, tensions."""
