"""MuJoCo models built from mechanisms, and mechanisms read from MuJoCo models and files.

Names are imported on first use (:mod:`storm_sim._lazy`): importing this package loads no MuJoCo.
"""

from typing import TYPE_CHECKING

from storm_sim._lazy import lazy_exports

if TYPE_CHECKING:
    from storm_sim.model._file_dynamics import file_dynamics as file_dynamics
    from storm_sim.model._file_dynamics import mjcf_dynamics as mjcf_dynamics
    from storm_sim.model._file_dynamics import simulate_file as simulate_file
    from storm_sim.model._from_mujoco import Imported as Imported
    from storm_sim.model._from_mujoco import close_loops as close_loops
    from storm_sim.model._from_mujoco import graph_from_mujoco as graph_from_mujoco
    from storm_sim.model._from_mujoco import import_mujoco as import_mujoco
    from storm_sim.model._from_mujoco import loop_gaps as loop_gaps
    from storm_sim.model._from_mujoco import mechanism_from_file as mechanism_from_file
    from storm_sim.model._from_mujoco import mechanism_from_mujoco as mechanism_from_mujoco
    from storm_sim.model._from_mujoco import model_name as model_name
    from storm_sim.model._load import load as load
    from storm_sim.model._load import model_from_mujoco as model_from_mujoco
    from storm_sim.model._mjcf import ClosureGaps as ClosureGaps
    from storm_sim.model._mjcf import Rollout as Rollout
    from storm_sim.model._mjcf import SimMechanism as SimMechanism
    from storm_sim.model._mjcf import build_sim as build_sim
    from storm_sim.model._mjcf import closure_gaps as closure_gaps
    from storm_sim.model._mjcf import menagerie_folders as menagerie_folders
    from storm_sim.model._mjcf import random_controls as random_controls
    from storm_sim.model._mjcf import random_rollout as random_rollout
    from storm_sim.model._mjcf import sim_leg_screws as sim_leg_screws
    from storm_sim.model._mjcf import warning_counts as warning_counts
    from storm_sim.model._mjcf import write_menagerie as write_menagerie
    from storm_sim.model._mjcf_file import compile_mjcf as compile_mjcf

#: Public name -> the private module it lives in.
_EXPORTS: dict[str, str] = {
    "ClosureGaps": "storm_sim.model._mjcf",
    "Rollout": "storm_sim.model._mjcf",
    "SimMechanism": "storm_sim.model._mjcf",
    "build_sim": "storm_sim.model._mjcf",
    "closure_gaps": "storm_sim.model._mjcf",
    "menagerie_folders": "storm_sim.model._mjcf",
    "random_controls": "storm_sim.model._mjcf",
    "random_rollout": "storm_sim.model._mjcf",
    "sim_leg_screws": "storm_sim.model._mjcf",
    "warning_counts": "storm_sim.model._mjcf",
    "write_menagerie": "storm_sim.model._mjcf",
    "compile_mjcf": "storm_sim.model._mjcf_file",
    "Imported": "storm_sim.model._from_mujoco",
    "close_loops": "storm_sim.model._from_mujoco",
    "graph_from_mujoco": "storm_sim.model._from_mujoco",
    "import_mujoco": "storm_sim.model._from_mujoco",
    "loop_gaps": "storm_sim.model._from_mujoco",
    "mechanism_from_file": "storm_sim.model._from_mujoco",
    "mechanism_from_mujoco": "storm_sim.model._from_mujoco",
    "model_name": "storm_sim.model._from_mujoco",
    "load": "storm_sim.model._load",
    "model_from_mujoco": "storm_sim.model._load",
    "file_dynamics": "storm_sim.model._file_dynamics",
    "mjcf_dynamics": "storm_sim.model._file_dynamics",
    "simulate_file": "storm_sim.model._file_dynamics",
}

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
__all__ = list(_EXPORTS)
