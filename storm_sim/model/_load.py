"""One entry point for every robot file, MJCF included: :func:`load`.

Mechanism XML, URDF and SDF go through :func:`storm_core.load`; an MJCF file (root ``<mujoco>``) is
compiled by MuJoCo and imported at ``qpos0`` by the rules of :mod:`storm_sim.model._from_mujoco`. Either way
the result is a :class:`storm_core.ImportedModel`, whose coordinates are the file's joint coordinates:
for MJCF, ``q = qpos - qpos0`` for hinges and slides (``qpos0`` is 0 unless a joint has a ``ref``), and for
ball and free joints (``qpos`` a quaternion) the mechanism's coordinates are the translation from
``qpos0`` and the rotation from ``qpos0`` as intrinsic x-y-z angles about the world axes through the
joint (the three R of :meth:`storm_core.Joint.spherical`). Keyframes are converted by the same rule.
"""

from __future__ import annotations

import os
from collections.abc import Iterable

import mujoco
import numpy as np
import numpy.typing as npt
from scipy.spatial.transform import Rotation

from storm_core import Mechanism
from storm_core.io import FileJoint, ImportedModel, file_kind
from storm_core.io import load_model as load_core
from storm_sim.model._from_mujoco import import_mujoco, model_name

PathLike = str | os.PathLike[str]
FloatArray = npt.NDArray[np.float64]

_KINDS = {int(mujoco.mjtJoint.mjJNT_FREE): ("free", 6), int(mujoco.mjtJoint.mjJNT_BALL): ("ball", 3),
          int(mujoco.mjtJoint.mjJNT_SLIDE): ("slide", 1), int(mujoco.mjtJoint.mjJNT_HINGE): ("hinge", 1)}


def load(path: PathLike, *, tip: str | None = None, base: str | None = None, model: str | None = None,
         platform: str | None = None, check_meshes: bool = False, package_paths: Iterable[PathLike] = (),
         allow_outside: bool = False) -> ImportedModel:
    """The :class:`storm_core.ImportedModel` of a mechanism XML, URDF, SDF or MJCF file (told apart by the
    root element). ``tip`` / ``base``: the links (MJCF: bodies) between which a chain of a tree is
    analysed (see :func:`storm_core.load`); ``platform``: the platform body of an MJCF model with loops;
    ``model``: the model of an SDF file with several; ``check_meshes``, ``package_paths``, ``allow_outside``:
    as in :func:`storm_core.load` (MuJoCo reads an MJCF file's meshes itself)."""
    p = os.fspath(path)
    if file_kind(p) != "mjcf":
        if platform is not None:
            raise ValueError(f"{p}: platform: for URDF and SDF declare it in the file "
                             "(<storm:platform link=...>)")
        return load_core(p, tip=tip, base=base, model=model, check_meshes=check_meshes,
                         package_paths=package_paths, allow_outside=allow_outside)
    if model is not None:
        raise ValueError(f"{p}: model: only an SDF file holds several models")
    mj = compiled_mjcf(p, package_paths=package_paths, allow_outside=allow_outside)
    return model_from_mujoco(mj, source=p, tip=tip, base=base, platform=platform)


_LAST: dict[tuple[object, ...], mujoco.MjModel] = {}


def compiled_mjcf(path: PathLike, *, package_paths: Iterable[PathLike] = (),
                  allow_outside: bool = False) -> mujoco.MjModel:
    """:func:`storm_sim.model._mjcf_file.compile_mjcf`, remembering the last file compiled (by its path,
    size and modification time and the search options), so that a load followed by the file's dynamics
    (``storm validate FILE``) compiles it once. Callers read the model; they do not change it."""
    from storm_sim.model._mjcf_file import compile_mjcf

    p = os.fspath(path)
    st = os.stat(p)
    key = (os.path.realpath(p), st.st_size, st.st_mtime_ns, tuple(os.fspath(x) for x in package_paths),
           allow_outside)
    if key not in _LAST:
        mj = compile_mjcf(p, package_paths=package_paths, allow_outside=allow_outside)
        _LAST.clear()
        _LAST[key] = mj
    return _LAST[key]


def model_from_mujoco(mj: mujoco.MjModel, *, source: str = "", tip: str | None = None,
                      base: str | None = None,
                      platform: str | None = None) -> ImportedModel:
    """The :class:`storm_core.ImportedModel` of a compiled MuJoCo model, imported at ``qpos0``."""
    data = mujoco.MjData(mj)
    try:
        imported = import_mujoco(mj, data, platform=platform, end_body=tip, base_body=base)
    except ValueError as exc:
        raise ValueError(f"{source}: {exc}" if source else str(exc)) from None
    mech = imported.mechanism
    bodies = {_body_name(mj, b): link for b, link in imported.links.items()}
    frames = {}
    for b in range(mj.nbody):
        g = np.eye(4)
        g[:3, :3] = np.asarray(data.xmat[b]).reshape(3, 3)
        g[:3, 3] = data.xpos[b]
        frames[_body_name(mj, b)] = g
    joints = _file_joints(mj, data, mech)
    converter = _Qpos(mj, data, joints)
    keyframes = {}
    for k in range(mj.nkey):
        kname = mujoco.mj_id2name(mj, mujoco.mjtObj.mjOBJ_KEY, k) or str(k)
        keyframes[kname] = converter.q(np.asarray(mj.key_qpos[k], dtype=float), mech.nq)
    locked = _removed_freedoms(mj, joints)
    return ImportedModel(mech, {}, bodies, source=source, format="mjcf", joints=joints, frames=frames,
                         tip=_body_name(mj, imported.tip), keyframes=keyframes, locked=locked)


def _body_name(mj: mujoco.MjModel, b: int) -> str:
    return mujoco.mj_id2name(mj, mujoco.mjtObj.mjOBJ_BODY, b) or ("world" if b == 0 else f"body{b}")


def _file_joints(mj: mujoco.MjModel, data: mujoco.MjData, mech: Mechanism) -> dict[str, FileJoint]:
    by_joint: dict[str, list[int]] = {}
    for i, c in enumerate(mech.coordinates):
        by_joint.setdefault(c.joint, []).append(i)
    out: dict[str, FileJoint] = {}
    for j in range(mj.njnt):
        name = mujoco.mj_id2name(mj, mujoco.mjtObj.mjOBJ_JOINT, j) or f"joint{j}"
        kind, dof = _KINDS[int(mj.jnt_type[j])]
        parts = [f"{name}.x", f"{name}.y", f"{name}.z", f"{name}.S"] if kind == "free" else [name]
        idx = tuple(i for part in parts for i in by_joint.get(part, ()))
        adr = int(mj.jnt_qposadr[j])
        offset = (float(data.qpos[adr]),) if dof == 1 and idx else ()
        out[name] = FileJoint(name, kind, dof, idx, offset)
    return out


def _removed_freedoms(mj: mujoco.MjModel, joints: dict[str, FileJoint]) -> int:
    """Freedoms of joints off the mechanism that the file's active equalities remove: a joint held at a
    value (1), a coupling (joint or fixed-tendon equality) with a joint off the mechanism (1; a coupling
    of the mechanism's own joints is the mechanism's)."""
    out = 0
    for e in range(mj.neq):
        etype = int(mj.eq_type[e])
        if not bool(mj.eq_active0[e]):
            continue
        if etype == int(mujoco.mjtEq.mjEQ_JOINT):
            ids = [i for i in (int(mj.eq_obj1id[e]), int(mj.eq_obj2id[e])) if i >= 0]
        elif etype == int(mujoco.mjtEq.mjEQ_TENDON):
            ids = []
            for t in (int(mj.eq_obj1id[e]), int(mj.eq_obj2id[e])):
                if t >= 0:
                    adr, num = int(mj.tendon_adr[t]), int(mj.tendon_num[t])
                    ids += [int(mj.wrap_objid[k]) for k in range(adr, adr + num)
                            if int(mj.wrap_type[k]) == int(mujoco.mjtWrap.mjWRAP_JOINT)]
        else:
            continue
        names = [mujoco.mj_id2name(mj, mujoco.mjtObj.mjOBJ_JOINT, i) or f"joint{i}" for i in ids]
        if any(not joints[n].indices for n in names if n in joints):
            out += 1
    return out


class _Qpos:
    """MuJoCo ``qpos`` -> the mechanism's ``q`` (the module doc's rule)."""

    def __init__(self, mj: mujoco.MjModel, data: mujoco.MjData, joints: dict[str, FileJoint]) -> None:
        self.mj, self.joints = mj, joints
        self.qpos0 = np.array(data.qpos, dtype=float)
        self.frames = {j: np.asarray(data.xmat[int(mj.jnt_bodyid[j])]).reshape(3, 3).copy()
                       for j in range(mj.njnt)}

    def q(self, qpos: FloatArray, nq: int) -> FloatArray:
        out = np.zeros(nq)
        mj = self.mj
        for j in range(mj.njnt):
            name = mujoco.mj_id2name(mj, mujoco.mjtObj.mjOBJ_JOINT, j) or f"joint{j}"
            fj = self.joints[name]
            if not fj.indices:
                continue
            adr = int(mj.jnt_qposadr[j])
            if fj.dof == 1:
                out[fj.indices[0]] = qpos[adr] - self.qpos0[adr]
                continue
            quat = slice(adr + 3, adr + 7) if fj.kind == "free" else slice(adr, adr + 4)
            r, r0 = _rotation(qpos[quat]), _rotation(self.qpos0[quat])
            if fj.kind == "free":
                out[list(fj.indices[:3])] = qpos[adr:adr + 3] - self.qpos0[adr:adr + 3]
                delta = r @ r0.T
            else:  # the ball's rotation acts in the body frame, which is x0 at qpos0
                x0 = self.frames[j]
                delta = x0 @ r0.T @ r @ x0.T
            out[list(fj.indices[-3:])] = Rotation.from_matrix(delta).as_euler("XYZ")
        return out


def _rotation(quat_wxyz: FloatArray) -> FloatArray:
    w, x, y, z = (float(v) for v in quat_wxyz)
    out: FloatArray = Rotation.from_quat([x, y, z, w]).as_matrix()
    return out


__all__ = ["compiled_mjcf", "load", "model_from_mujoco", "model_name"]
