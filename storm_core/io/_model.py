"""An imported robot file: the mechanism and what the file calls its parts (:class:`ImportedModel`).

Every loader (:func:`storm_core.load` for mechanism XML, URDF and SDF; :func:`storm_sim.load` for those
and MJCF) returns one :class:`ImportedModel`. Besides the :class:`~storm_core.Mechanism` it keeps what a
user names when choosing a pose or a point: the file's joints (:class:`FileJoint`, each with the indices
of its coordinates in the mechanism's ``q``), the file's links with their world frames at the reference
configuration, the link chosen as the tip, and the file's keyframes.

Pose rule: the mechanism's coordinates *are* the file's joint coordinates, shifted by the joint's
reference value: ``q = value - offset``. ``offset`` is 0 for mechanism XML, URDF and SDF (whose reference
is every joint at 0) and MuJoCo's ``qpos0`` for MJCF hinges and slides (0 unless the joint has a ``ref``).
So one import serves any number of poses: ``analyze(model.mechanism, model.q(shoulder=0.3))``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from storm_core._validate import FloatArray
from storm_core.io._visuals import LinkVisuals
from storm_core.mechanism._mechanism import Mechanism
from storm_core.mechanism._parts import Coupling

#: Half-width of the range a random pose draws an unlimited coordinate from: radians for rotations
#: (a full turn), metres for translations.
UNLIMITED_ROTATION = math.pi
UNLIMITED_TRANSLATION = 0.5


@dataclass(frozen=True)
class FileJoint:
    """A moving joint of the file: its ``name``, file ``kind`` ("revolute", "hinge", "ball", ...),
    ``dof`` (freedoms), ``indices`` (of its coordinates in the mechanism's ``q``; empty when the joint
    is off the analysed mechanism) and ``offset`` (the file value at ``q = 0``, one per freedom)."""

    name: str
    kind: str
    dof: int
    indices: tuple[int, ...] = ()
    offset: tuple[float, ...] = ()

    @property
    def in_mechanism(self) -> bool:
        """Whether the joint is one of the analysed mechanism's."""
        return bool(self.indices)


def _empty_frames() -> dict[str, FloatArray]:
    return {}


@dataclass(frozen=True)
class PolynomialCoupling:
    """A coupling whose slope depends on the pose (MJCF joint and tendon equalities with ``polycoef``):
    ``Σ f_j q_j = p(x)``, ``x = x0 + Σ l_j q_j``, ``p(x) = a0 + a1 x + a2 x² + a3 x³ + a4 x⁴``; at the
    velocity level the row ``Σ f_j q̇_j − p'(x) Σ l_j q̇_j = 0``, whose slope ``p'(x)`` is taken at the pose
    analysed (:meth:`at`). ``name``: the mechanism's :class:`~storm_core.Coupling` it replaces; ``follower``
    and ``leader``: ``(coordinate, coefficient)`` terms; ``coef``: ``(a0, ..., a4)``."""

    name: str
    follower: tuple[tuple[str, float], ...]
    leader: tuple[tuple[str, float], ...]
    coef: tuple[float, ...]
    x0: float = 0.0
    where: str = ""

    def slope(self, x: float) -> float:
        """``p'(x)``."""
        return sum(k * a * x ** (k - 1) for k, a in enumerate(self.coef) if k > 0)

    def at(self, q: FloatArray, index: Mapping[str, int]) -> Coupling:
        """The linear coupling at the pose ``q`` (``index``: coordinate name -> position in ``q``; terms of
        coordinates off the mechanism, held joints, are left out)."""
        x = self.x0 + sum(c * float(q[index[n]]) for n, c in self.leader if n in index)
        k = self.slope(x)
        rows: dict[str, float] = {}
        for n, c in self.follower:
            rows[n] = rows.get(n, 0.0) + c
        for n, c in self.leader:
            rows[n] = rows.get(n, 0.0) - k * c
        terms = tuple((n, c) for n, c in rows.items() if n in index)
        return Coupling(terms, 0.0, self.name, self.where)


@dataclass(frozen=True)
class ImportedModel:
    """An imported file (see the module doc).

    ``mechanism``; ``visuals`` (mesh visuals by mechanism link name); ``links``: for each link (MJCF:
    body) of the file, the mechanism link it belongs to (fixed joints merge links; links off the chosen
    chain are left out); ``source``: the file; ``format``: "xml", "urdf", "sdf" or "mjcf";
    ``joints``: every moving joint of the file by name; ``frames``: each file link's world pose
    ``(4, 4)`` at the reference; ``tip``: the file link whose frame :meth:`point` refers to (the
    chain's end, else ``None``: the end link's reference frame is the world); ``keyframes``: named
    configurations ``(nq,)`` (MJCF keyframes); ``locked``: freedoms the file itself removes outside the
    analysed mechanism (a joint held at a value, a coupling with a joint off the mechanism), taken off the
    whole-body mobility; ``polynomials``: couplings of the mechanism whose slope depends on the pose
    (:class:`PolynomialCoupling`; :meth:`mechanism_at` takes them at the pose).
    """

    mechanism: Mechanism
    visuals: LinkVisuals
    links: dict[str, str]
    source: str = ""
    format: str = ""
    joints: Mapping[str, FileJoint] = field(default_factory=dict)
    frames: Mapping[str, FloatArray] = field(default_factory=_empty_frames)
    tip: str | None = None
    keyframes: Mapping[str, FloatArray] = field(default_factory=_empty_frames)
    locked: int = 0
    polynomials: tuple[PolynomialCoupling, ...] = ()

    # ---- poses ------------------------------------------------------------------------------
    @property
    def where(self) -> str:
        """The file (or the mechanism's name) for messages."""
        return self.source or self.mechanism.name or "model"

    def q(self, values: Mapping[str, float] | str | None = None, at: FloatArray | None = None, /,
          **named: float) -> FloatArray:
        """The configuration ``(nq,)`` with the given joint values, the rest as in ``at`` (default: the
        reference, ``q = 0``).

        ``values``: a mapping or a text ``"name=value,name=value"``; ``named``: the same as keywords.
        A name is a joint of the file (one freedom; its file value, e.g. MJCF ``qpos`` or a URDF angle)
        or a coordinate of the mechanism (``mechanism.coordinates``, e.g. ``"root.S[1]"``: ``q``
        directly). A joint of the file that is off the analysed mechanism does not move it and is
        accepted; any other name is a ``ValueError`` listing the joints.
        """
        given = parse_assignments(values, f"{self.where}: q") if isinstance(values, str) else values or {}
        items = dict(given)
        items.update(named)
        nq = self.mechanism.nq
        q = np.zeros(nq) if at is None else np.array(at, dtype=float).reshape(nq)
        coords = {c.name: i for i, c in enumerate(self.mechanism.coordinates)}
        for name, value in items.items():
            v = float(value)
            if not math.isfinite(v):
                raise ValueError(f"{self.where}: q: {name}={value!r} is not a finite number")
            joint = self.joints.get(name)
            if joint is not None:
                if joint.dof != 1:
                    raise ValueError(f"{self.where}: q: joint {name!r} has {joint.dof} freedoms; set its "
                                     f"coordinates ({', '.join(self._coordinate_names(joint))}) one by one")
                if joint.indices:
                    q[joint.indices[0]] = v - (joint.offset[0] if joint.offset else 0.0)
            elif name in coords:
                q[coords[name]] = v
            else:
                known = sorted(self.joints) or list(coords)
                raise ValueError(f"{self.where}: q: no joint named {name!r} (joints: {', '.join(known)})")
        return q

    def mechanism_at(self, q: FloatArray) -> Mechanism:
        """The mechanism to analyse at ``q``: :attr:`mechanism` with each pose-dependent coupling
        (:attr:`polynomials`) replaced by its row at ``q`` (the slope of its polynomial there); the mechanism
        itself when it has none."""
        if not self.polynomials:
            return self.mechanism
        mech = self.mechanism
        qq = np.asarray(q, dtype=float).reshape(mech.nq)
        index = {c.name: i for i, c in enumerate(mech.coordinates)}
        by_name = {p.name: p for p in self.polynomials}
        return mech.with_couplings([by_name[c.name].at(qq, index) if c.name in by_name else c
                                    for c in mech.couplings])

    def _coordinate_names(self, joint: FileJoint) -> list[str]:
        coords = self.mechanism.coordinates
        return [coords[i].name for i in joint.indices] or [f"{joint.name} (off the analysed mechanism)"]

    def keyframe(self, name: str) -> FloatArray:
        """The configuration ``(nq,)`` of the file's keyframe ``name`` (a ``ValueError`` lists them)."""
        if name not in self.keyframes:
            have = ", ".join(repr(k) for k in self.keyframes) or "none"
            raise ValueError(f"{self.where}: keyframe: no keyframe named {name!r} (keyframes: {have})")
        return np.array(self.keyframes[name], dtype=float)

    def random_q(self, seed: int, n: int | None = None) -> FloatArray:
        """A random configuration ``(nq,)`` (or ``n`` of them, ``(n, nq)``) inside the joint limits.

        Uniform per coordinate between its limits; an unlimited rotation in ±:data:`UNLIMITED_ROTATION`,
        an unlimited translation in ±:data:`UNLIMITED_TRANSLATION` m. Deterministic in ``seed``. Loops are
        not closed here (see :meth:`Mechanism.close`).
        """
        rng = np.random.default_rng(int(seed))
        lo, hi = self.limits()
        shape = (self.mechanism.nq,) if n is None else (int(n), self.mechanism.nq)
        out: FloatArray = lo + (hi - lo) * rng.random(shape)
        return out

    def limits(self) -> tuple[FloatArray, FloatArray]:
        """Lower and upper bounds ``(nq,)`` of each coordinate, the unlimited ones replaced by the ranges
        of :meth:`random_q`."""
        coords = self.mechanism.coordinates
        half = np.array([UNLIMITED_TRANSLATION if c.kind == "P" else UNLIMITED_ROTATION for c in coords])
        lo = np.array([c.lower for c in coords], dtype=float)
        hi = np.array([c.upper for c in coords], dtype=float)
        lo_ok, hi_ok = np.isfinite(lo), np.isfinite(hi)
        lo, hi = (np.where(lo_ok, lo, np.where(hi_ok, hi - 2 * half, -half)),
                  np.where(hi_ok, hi, np.where(lo_ok, lo + 2 * half, half)))
        return lo, hi

    # ---- points and counts --------------------------------------------------------------------
    @property
    def tip_frame(self) -> FloatArray:
        """World pose ``(4, 4)`` at the reference of the frame :meth:`point` refers to."""
        if self.tip is not None and self.tip in self.frames:
            return np.array(self.frames[self.tip], dtype=float)
        return np.eye(4)

    def point(self, q: FloatArray, local: FloatArray) -> FloatArray:
        """World position ``(3,)`` at ``q`` of the point ``local (3,)`` fixed in the tip frame (the end
        link of the mechanism: its last link, or the platform's chain end)."""
        p0 = self.tip_frame @ np.append(np.asarray(local, dtype=float), 1.0)
        out: FloatArray = (self.mechanism.end_displacement(q) @ p0)[:3]
        return out

    @property
    def whole_body_freedoms(self) -> int:
        """Freedoms of every moving joint of the file (the joints off the analysed mechanism too)."""
        if not self.joints:
            return self.mechanism.nq
        return sum(j.dof for j in self.joints.values())

    @property
    def off_mechanism_freedoms(self) -> int:
        """Freedoms of the file's joints that are not in the analysed mechanism."""
        return sum(j.dof for j in self.joints.values() if not j.indices)


def library_model(mechanism: Mechanism, name: str = "") -> ImportedModel:
    """A mechanism (a registered model, say) as an :class:`ImportedModel`: its own links and joints."""
    kinds = {j.name: (j.kind, j.dof) for j in mechanism.joints}
    return ImportedModel(mechanism, {}, {n: n for n in mechanism.link_names}, source=name, format="library",
                         joints=file_joints(mechanism, kinds))


def parse_assignments(text: str, what: str) -> dict[str, float]:
    """``"a=1,b=-0.5"`` -> ``{"a": 1.0, "b": -0.5}``; a malformed entry is one ``ValueError`` line."""
    out: dict[str, float] = {}
    for part in (p.strip() for p in text.split(",")):
        if not part:
            continue
        name, sep, value = part.partition("=")
        name = name.strip()
        try:
            number = float(value)
        except ValueError:
            number = math.nan
        if not sep or not name or not math.isfinite(number):
            raise ValueError(f"{what}: expected NAME=VALUE entries separated by commas (VALUE a finite "
                             f"number), got {part!r}")
        if name in out:
            raise ValueError(f"{what}: {name!r} is given twice")
        out[name] = number
    return out


def file_joints(mechanism: Mechanism, kinds: Mapping[str, tuple[str, int]],
                offsets: Mapping[str, tuple[float, ...]] | None = None) -> dict[str, FileJoint]:
    """The :class:`FileJoint` table of a mechanism whose joints keep their file names: ``kinds`` maps
    every moving joint of the file to its file type and freedoms (those not in ``mechanism`` are off it)."""
    offs = offsets or {}
    out: dict[str, FileJoint] = {}
    coords = mechanism.coordinates
    by_joint: dict[str, list[int]] = {}
    for i, c in enumerate(coords):
        by_joint.setdefault(c.joint, []).append(i)
    for name, (kind, dof) in kinds.items():
        idx = tuple(by_joint.get(name, ()))
        out[name] = FileJoint(name, kind, dof, idx, tuple(offs.get(name, (0.0,) * dof)) if idx else ())
    return out


__all__ = ["FileJoint", "ImportedModel", "PolynomialCoupling", "UNLIMITED_ROTATION", "UNLIMITED_TRANSLATION",
           "file_joints", "library_model", "parse_assignments"]
