"""Screw readouts of a simulated MuJoCo state, in the project's convention.

Joint screws ``[s; r x s + h s]`` (STORM eq. 1) and body twists ``[w; v]`` read from ``MjData``, and the
whole readout of a :class:`storm_sim.model.SimMechanism` state (legs, platform, cables).

Names are imported on first use (:mod:`storm_sim._lazy`): importing this package loads no MuJoCo.
"""

from typing import TYPE_CHECKING

from storm_sim._lazy import lazy_exports

if TYPE_CHECKING:
    from storm_sim.readouts._readouts import JointScrews as JointScrews
    from storm_sim.readouts._readouts import body_twist as body_twist
    from storm_sim.readouts._readouts import body_twist_jacobian as body_twist_jacobian
    from storm_sim.readouts._readouts import joint_screws as joint_screws
    from storm_sim.readouts._state import StateReadout as StateReadout
    from storm_sim.readouts._state import cable_lines as cable_lines
    from storm_sim.readouts._state import read_state as read_state
    from storm_sim.readouts._state import tendon_path as tendon_path

#: Public name -> the private module it lives in.
_EXPORTS: dict[str, str] = {
    "JointScrews": "storm_sim.readouts._readouts",
    "body_twist": "storm_sim.readouts._readouts",
    "body_twist_jacobian": "storm_sim.readouts._readouts",
    "joint_screws": "storm_sim.readouts._readouts",
    "StateReadout": "storm_sim.readouts._state",
    "cable_lines": "storm_sim.readouts._state",
    "read_state": "storm_sim.readouts._state",
    "tendon_path": "storm_sim.readouts._state",
}

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
__all__ = list(_EXPORTS)
