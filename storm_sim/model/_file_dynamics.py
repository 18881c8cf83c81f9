"""An imported robot simulated with its own file's masses, inertias and joint damping.

:func:`storm_sim.build_sim` writes the MuJoCo model from the :class:`~storm_core.Mechanism` alone, with
capsule links of a fixed density; a robot file knows better. :func:`file_dynamics` reads the file's mass
properties (URDF and SDF through :func:`storm_core.io.urdf_dynamics`; MJCF through MuJoCo's own compile,
:func:`mjcf_dynamics`) and merges them per mechanism link; :func:`simulate_file` builds the simulation
with them (what ``storm validate FILE`` validates).
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping

import mujoco
import numpy as np

from storm_core import Mechanism
from storm_core.io import Dynamics, LinkInertia, sdf_dynamics, urdf_dynamics
from storm_sim.model._load import compiled_mjcf
from storm_sim.model._mjcf import SimMechanism, build_sim

PathLike = str | os.PathLike[str]


def mjcf_dynamics(path: PathLike, *, package_paths: Iterable[PathLike] = (),
                  allow_outside: bool = False) -> Dynamics:
    """Each body's mass, centre of mass and inertia tensor (world coordinates at ``qpos0``) as MuJoCo
    compiles them (geoms' densities, ``<inertial>``), by body name, and each joint's damping and armature
    by joint name (``package_paths``, ``allow_outside``: where its files may be read,
    :func:`storm_sim.model._mjcf_file.compile_mjcf`; a file just loaded is not compiled again)."""
    model = compiled_mjcf(path, package_paths=package_paths, allow_outside=allow_outside)
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    inertias: dict[str, LinkInertia] = {}
    for b in range(1, model.nbody):
        mass = float(model.body_mass[b])
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b)
        if mass <= 0.0 or not name:
            continue
        rot = np.array(data.ximat[b]).reshape(3, 3)
        tensor = rot @ np.diag(model.body_inertia[b]) @ rot.T
        inertias[name] = LinkInertia(mass, np.array(data.xipos[b]), 0.5 * (tensor + tensor.T))
    damping: dict[str, float] = {}
    armature: dict[str, float] = {}
    for j in range(model.njnt):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j)
        if name:
            damping[name] = float(model.dof_damping[int(model.jnt_dofadr[j])])
            armature[name] = float(model.dof_armature[int(model.jnt_dofadr[j])])
    return Dynamics(inertias, damping, armature)


def file_dynamics(path: PathLike, kind: str, links: Mapping[str, str], *,
                  package_paths: Iterable[PathLike] = (), allow_outside: bool = False) -> Dynamics | None:
    """The mass properties of a robot file of format ``kind`` ("urdf", "sdf", "mjcf"; a mechanism XML
    has none: ``None``) merged per mechanism link (``links``: file link -> mechanism link)."""
    if kind == "urdf":
        return urdf_dynamics(path, links)
    if kind == "sdf":
        return sdf_dynamics(path, links)
    if kind == "mjcf":
        return mjcf_dynamics(path, package_paths=package_paths, allow_outside=allow_outside).per_link(links)
    return None


def simulate_file(mechanism: Mechanism, path: PathLike, kind: str, links: Mapping[str, str], *,
                  package_paths: Iterable[PathLike] = (), allow_outside: bool = False) -> SimMechanism:
    """:func:`storm_sim.build_sim` of an imported ``mechanism`` with its file's dynamics
    (:func:`file_dynamics`)."""
    return build_sim(mechanism, dynamics=file_dynamics(path, kind, links, package_paths=package_paths,
                                                       allow_outside=allow_outside))


__all__ = ["file_dynamics", "mjcf_dynamics", "simulate_file"]
