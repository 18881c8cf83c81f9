"""STORM-Sim gymnasium environments (installed as ``storm_envs``; coming later).

Environments will be registered by string entry point with versioned ids, so importing this package
imports no MuJoCo.
"""
