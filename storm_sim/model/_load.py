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
from dataclasses import replace

import mujoco
import numpy as np
import numpy.typing as npt
from scipy.spatial.transform import Rotation

from storm_core import Mechanism
from storm_core.io import (
    FileJoint,
    ImportedModel,
    NotAMechanismError,
    PolynomialCoupling,
    file_kind,
    parse_xml,
    read_bytes,
)
from storm_core.io import load_model as load_core
from storm_core.screws import written_precision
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
    return model_from_mujoco(mj, source=p, tip=tip, base=base, platform=platform,
                             precision=mjcf_precision(p))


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
                      base: str | None = None, platform: str | None = None,
                      precision: float = 0.0) -> ImportedModel:
    """The :class:`storm_core.ImportedModel` of a compiled MuJoCo model, imported at ``qpos0``;
    ``precision``: the relative precision of the numbers it was written with (:func:`mjcf_precision`), the
    floor of the rank tolerance (:attr:`storm_core.Mechanism.precision`)."""
    data = mujoco.MjData(mj)
    try:
        imported = import_mujoco(mj, data, platform=platform, end_body=tip, base_body=base)
    except ValueError as exc:
        kind = NotAMechanismError if isinstance(exc, NotAMechanismError) else ValueError
        raise kind(f"{source}: {exc}" if source else str(exc)) from None
    mech = imported.mechanism
    if precision:
        mech = replace(mech, precision=precision)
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
    _derived_closed(mech, keyframes, joints)
    locked = _removed_freedoms(mj, joints)
    return ImportedModel(mech, {}, bodies, source=source, format="mjcf", joints=joints, frames=frames,
                         tip=_body_name(mj, imported.tip), keyframes=keyframes, locked=locked,
                         polynomials=polynomial_couplings(mj, mech))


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


#: The attributes that place bodies and joints in MJCF (``<body>``, ``<joint>``, ``<frame>``, defaults too).
PLACING = ("pos", "quat", "axis", "euler", "axisangle", "xyaxes", "zaxis")


def mjcf_precision(path: PathLike) -> float:
    """The relative precision of the numbers that place an MJCF file's bodies and joints (the attributes
    :data:`PLACING` of every ``<body>``, ``<joint>`` and ``<frame>``, of the file and the files it
    includes), by the rule of :func:`storm_core.screws.written_precision` (as for URDF and SDF)."""
    texts: list[str] = []
    pending, seen = [os.fspath(path)], set()
    while pending:
        p = pending.pop()
        if os.path.realpath(p) in seen or not os.path.isfile(p):
            continue
        seen.add(os.path.realpath(p))
        data, name = read_bytes(p, "MJCF")
        for el in parse_xml(data, name).iter():
            if el.tag in ("body", "joint", "frame"):
                texts.extend(t for a in PLACING for t in str(el.get(a, "")).split())
            elif el.tag == "include" and el.get("file"):
                pending.append(os.path.join(os.path.dirname(p), str(el.get("file"))))
    return written_precision(texts)


def polynomial_couplings(mj: mujoco.MjModel, mech: Mechanism) -> tuple[PolynomialCoupling, ...]:
    """The active joint and fixed-tendon equalities of ``mj`` with a nonlinear ``polycoef`` that are
    couplings of ``mech`` (imported at ``qpos0``: ``x = q`` of the leader), as pose-dependent couplings."""
    mine = {c.name for c in mech.couplings}
    out = []
    for e in range(mj.neq):
        coef = tuple(float(c) for c in mj.eq_data[e, 0:5])
        etype = int(mj.eq_type[e])
        name = mujoco.mj_id2name(mj, mujoco.mjtObj.mjOBJ_EQUALITY, e) or f"equality{e}"
        o1, o2 = int(mj.eq_obj1id[e]), int(mj.eq_obj2id[e])
        if not bool(mj.eq_active0[e]) or o2 < 0 or not any(coef[2:]) or name not in mine:
            continue
        follower: tuple[tuple[str, float], ...]
        leader: tuple[tuple[str, float], ...]
        if etype == int(mujoco.mjtEq.mjEQ_JOINT):
            follower, leader = ((_joint_name(mj, o1), 1.0),), ((_joint_name(mj, o2), 1.0),)
        elif etype == int(mujoco.mjtEq.mjEQ_TENDON):
            follower, leader = _tendon_terms(mj, o1), _tendon_terms(mj, o2)
        else:
            continue
        out.append(PolynomialCoupling(name, follower, leader, coef, where=f"equality {name!r} (polycoef)"))
    return tuple(out)


def _joint_name(mj: mujoco.MjModel, j: int) -> str:
    return mujoco.mj_id2name(mj, mujoco.mjtObj.mjOBJ_JOINT, j) or f"joint{j}"


def _tendon_terms(mj: mujoco.MjModel, t: int) -> tuple[tuple[str, float], ...]:
    """``(joint, coefficient)`` of a fixed tendon (its length is ``Σ c_j q_j``)."""
    adr, num = int(mj.tendon_adr[t]), int(mj.tendon_num[t])
    return tuple((_joint_name(mj, int(mj.wrap_objid[k])), float(mj.wrap_prm[k]))
                 for k in range(adr, adr + num) if int(mj.wrap_type[k]) == int(mujoco.mjtWrap.mjWRAP_JOINT))


def written_resolution(text: str) -> float:
    """Half a unit of the last digit a number is written with (``"0.5236"``: 5e-5, ``"-1.2e-3"``: 5e-5);
    0 for integers and for numbers of more than 12 digits (exact, or printed in full by a program)."""
    mantissa, _, exp = text.strip().lower().lstrip("+-").partition("e")
    whole, dot, frac = mantissa.partition(".")
    digits = (whole + frac).lstrip("0")
    if not dot or not (whole + frac).isdigit() or len(digits) > 12:
        return 0.0
    try:
        shift = int(exp) if exp else 0
    except ValueError:
        return 0.0
    return 0.5 * 10.0 ** (shift - len(frac))


def keyframe_gap_tolerance(model: ImportedModel, name: str) -> tuple[float, str]:
    """How far the loops of an MJCF keyframe may be open and still count as assembled, with the reason:
    each of its ``qpos`` numbers is known to half a unit of its last digit (:func:`written_resolution`),
    which moves a point of the mechanism by at most that times the mechanism's size; so the loops close to
    within the size times the sum of those halves (and within the geometry's
    :attr:`~storm_core.Mechanism.precision` times the size); at least
    :data:`storm_core.analysis.CLOSURE_TOL`."""
    from storm_core.analysis import CLOSURE_TOL

    mech = model.mechanism
    pts = np.array([j.point for j in mech.joints]).reshape(-1, 3)
    spread = float(np.max(np.linalg.norm(pts - pts.mean(axis=0), axis=1))) if pts.size else 0.0
    size = max(2.0 * spread, 1.0)
    halves: list[float] = []
    if model.format == "mjcf" and os.path.isfile(model.source):
        data, fname = read_bytes(model.source, "MJCF")
        keys = list(parse_xml(data, fname).iter("key"))
        named = [k for k in keys if k.get("name") == name]
        chosen = named or ([keys[int(name)]] if name.isdigit() and int(name) < len(keys) else [])
        if chosen:
            halves = [written_resolution(t) for t in str(chosen[0].get("qpos", "")).split()]
    from_key, from_geometry = size * sum(halves), mech.precision * size
    tol = max(CLOSURE_TOL, from_key, from_geometry)
    if tol == from_key:
        why = (f"its {len(halves)} qpos numbers are written to +-{max(halves):.0e}, a mechanism of size "
               f"{size:.3g} m")
    elif tol == from_geometry:
        why = f"the file's geometry is written to {mech.precision:.0e} relative"
    else:
        why = "the closure tolerance of the analysis"
    return tol, why


def _derived_closed(mech: Mechanism, keyframes: dict[str, FloatArray], joints: dict[str, FileJoint]) -> None:
    """Keyframes hold the file's joints; the coordinates the file does not have (the S joint of a connect
    equality) are solved from the loops with those held (least squares: a loop gap stays a gap)."""
    given = {i for fj in joints.values() for i in fj.indices}
    if len(given) == mech.nq or not mech.program.closures.shape[0]:
        return
    fixed = sorted(given)
    for kname, q in keyframes.items():
        keyframes[kname] = np.asarray(mech.close(q, fixed=fixed).q, dtype=float)


__all__ = ["PLACING", "compiled_mjcf", "keyframe_gap_tolerance", "load", "mjcf_precision",
           "model_from_mujoco", "model_name", "polynomial_couplings", "written_resolution"]
