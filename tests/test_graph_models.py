"""The whole-body graphs of models that ship inside the installed dependencies (dm_control's suite,
gymnasium's MuJoCo assets): mobility from the joint list and the equalities (a hand-written table), and a
coupled leg's twist system derived by hand."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from storm_core import analyze_graph
from storm_sim.model import graph_from_mujoco


def suite(name: str) -> Path:
    import dm_control

    return Path(dm_control.__file__).parent / "suite" / f"{name}.xml"


def gym(name: str) -> Path:
    import gymnasium

    return Path(gymnasium.__file__).parent / "envs" / "mujoco" / "assets" / f"{name}.xml"


# (file, joint freedoms, freedoms the equalities remove, whole-body mobility)
TABLE = [
    (suite("manipulator"), 14, 1, 13),  # 8 arm/hand hinges + ball (3) + peg (3) slides; thumb = finger tendon
    (suite("quadruped"), 28, 4, 24),  # 2 free joints (12) + 4 legs x 4 hinges; one tendon coupling per leg
    (suite("stacker"), 20, 1, 19),  # the manipulator's arm and hand + boxes; the thumb = finger tendon
    (suite("humanoid"), 27, 0, 27),  # free (6) + 21 hinges
    (suite("cheetah"), 9, 0, 9),  # 3 root slides/hinge + 6 hinges
    (gym("ant"), 14, 0, 14),  # free (6) + 8 hinges
]


@pytest.mark.parametrize(("path", "freedoms", "removed", "mobility"), TABLE,
                         ids=[f"{p.parent.parent.name}-{p.stem}" for p, *_ in TABLE])
def test_shipped_models_whole_body_mobility(path: Path, freedoms: int, removed: int, mobility: int) -> None:
    model = mujoco.MjModel.from_xml_path(str(path))
    g = graph_from_mujoco(model)
    assert g.nq == freedoms == model.nv and len(g.couplings) == removed and g.n_loops == 0
    assert analyze_graph(g).mobility == mobility


def test_quadruped_coupled_leg_keeps_the_foot_orientation() -> None:
    """dm_control's quadruped: each leg has a yaw hinge (z) then pitch, knee and ankle hinges on parallel
    axes (−x + y), the tendon 'coupling' holding pitch + knee + ankle. The ankle relative to the torso: the
    yaw, and the sagittal rates of zero sum (two translations: the foot keeps its pitch): 3 DOF, 2T1R.
    Without the coupling the three parallel hinges are a planar 2T1R and the yaw adds a second rotation
    axis: 4 DOF, 2T2R."""
    model = mujoco.MjModel.from_xml_path(str(suite("quadruped")))
    g = graph_from_mujoco(model)
    a = analyze_graph(g, body="ankle_front_left", relative_to="torso")
    assert (a.dof, a.motion_type, a.mobility) == (3, "2T1R", 24)
    free = analyze_graph(type(g)(g.bodies, g.edges, (), g.name), body="ankle_front_left", relative_to="torso")
    assert (free.dof, free.motion_type) == (4, "2T2R")
    assert np.all(np.abs(a.twist_rows[:, :3] @ np.array([-1.0, 1.0, 0.0])) < 1e-9)  # no pitch rotation
