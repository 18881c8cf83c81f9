"""Screw readouts of a simulated MuJoCo state, in the project's convention.

Joint screws ``[s; r x s + h s]`` (STORM eq. 1) and body twists ``[w; v]`` read from ``MjData``, and the
whole readout of a :class:`storm_sim.model.SimMechanism` state (legs, platform, cables); the fast reads
of an environment step (:class:`MechanismReader`) and the live screw analysis of a simulated state from
MuJoCo's joint screws (:class:`LiveAnalysis`).

Names are imported on first use (:mod:`storm_sim._lazy`): importing this package loads no MuJoCo.
"""

from typing import TYPE_CHECKING

from storm_sim._lazy import lazy_exports

if TYPE_CHECKING:
    from storm_sim.readouts._live import LIVE_RANK_TOL as LIVE_RANK_TOL
    from storm_sim.readouts._live import LiveAnalysis as LiveAnalysis
    from storm_sim.readouts._live import LiveState as LiveState
    from storm_sim.readouts._reader import MechanismReader as MechanismReader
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
    # fast reads of a mechanism state and the live screw analysis (environments)
    "MechanismReader": "storm_sim.readouts._reader",
    "LIVE_RANK_TOL": "storm_sim.readouts._live",
    "LiveAnalysis": "storm_sim.readouts._live",
    "LiveState": "storm_sim.readouts._live",
}

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
__all__ = list(_EXPORTS)
