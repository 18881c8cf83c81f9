"""The simulated mechanism: a MuJoCo model built from a :class:`storm_core.Mechanism`, with the map from the
mechanism's coordinates to MuJoCo's state and the readouts back (joint screws, closure gaps, tensions)."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import mujoco
import numpy as np
import numpy.typing as npt

from storm_core import Joint, Mechanism
from storm_sim.model._gaps import ClosureGaps, _GapProbe
from storm_sim.model._plan import _JointMap
from storm_sim.model._settings import FloatArray, IntArray
from storm_sim.model._spherical import (
    _mat,
    _quat,
    _rot,
    _spherical_steps,
    spherical_angles,
    spherical_rotation,
)
from storm_sim.readouts._readouts import joint_screws


@dataclass(frozen=True, eq=False)
class SimMechanism:
    """A mechanism as a MuJoCo model, with the map from its coordinates to MuJoCo's state.

    ``xml``: the model file (MJCF text); ``model``: it compiled (on first use); ``mechanism``: the
    source; ``q0 (nq,)``: the assembled configuration in the ``"assembled"`` keyframe.
    Per mechanism coordinate ``i`` (the order of ``mechanism.coordinates``): ``joints[i]`` the MuJoCo
    joint ("" for an S closed by a connect), ``kinds[i]`` ("hinge", "slide", "ball", "connect"),
    ``qpos_address[i]`` / ``qvel_address[i]`` its entries (a ball: the first of its 4 / 3; −1 for a
    connect), so for hinges and slides ``qpos[qpos_address[i]] == q[i]``; balls convert through
    :meth:`qpos` and :meth:`coordinates`. ``platform``: the platform (or end-effector) body;
    ``end_body``: the end of the carried chain (hybrid) or the platform. ``tendons``: one spatial
    tendon per cable; ``actuators``: actuator names (actuated coordinates in coordinate order, then
    the cables);
    ``tension_sensors``: one ``actuatorfrc`` sensor per cable (tension, N, positive when pulling);
    ``closures``: names of the loop-closing equalities.
    """

    xml: str
    mechanism: Mechanism
    q0: FloatArray
    joints: tuple[str, ...]
    kinds: tuple[str, ...]
    qpos_address: IntArray
    qvel_address: IntArray
    platform: str
    end_body: str
    tendons: tuple[str, ...]
    actuators: tuple[str, ...]
    tension_sensors: tuple[str, ...]
    closures: tuple[str, ...]
    maps: tuple[_JointMap, ...] = field(repr=False)
    leg_maps: tuple[tuple[int, ...], ...] = field(repr=False)
    built_spec: mujoco.MjSpec | None = field(default=None, repr=False)

    @cached_property
    def model(self) -> mujoco.MjModel:
        """The compiled model (compiled once, on first use)."""
        return mujoco.MjModel.from_xml_string(self.xml)

    def spec(self) -> mujoco.MjSpec:
        """A new ``mujoco.MjSpec`` of the model, to extend (add actuators, sensors, then ``compile()``)
        without touching this one: a copy of the spec :func:`build_sim` compiled, else the model file
        parsed."""
        if self.built_spec is not None:
            return self.built_spec.copy()
        return mujoco.MjSpec.from_string(self.xml)

    def make_data(self, q: npt.ArrayLike | None = None) -> mujoco.MjData:
        """A fresh ``MjData`` at the assembled configuration (or at ``q``), after ``mj_forward``."""
        data = mujoco.MjData(self.model)
        mujoco.mj_resetDataKeyframe(self.model, data, 0)
        if q is not None:
            data.qpos[:] = self.qpos(q)
        mujoco.mj_forward(self.model, data)
        return data

    # ---- coordinates <-> MuJoCo state ---------------------------------------------------------
    def _offset(self, joint: Joint) -> int:
        return self.mechanism.index(joint.name, 0)

    def qpos(self, q: npt.ArrayLike) -> FloatArray:
        """MuJoCo ``qpos (nq_mj,)`` of the mechanism configuration ``q (nq,)`` (helical slides and ball
        quaternions included; an S closed by a connect has no entry)."""
        qq = np.asarray(q, dtype=float)
        if qq.shape != (self.mechanism.nq,):
            raise ValueError(f"q: expected shape ({self.mechanism.nq},), got {qq.shape}")
        model = self.model
        out = np.array(model.qpos0)
        for m in self.maps:
            j = m.joint
            off = self._offset(j)
            if m.kind == "connect":
                continue
            if m.kind == "ball":
                adr = model.jnt_qposadr[_jid(model, m.steps[0])]
                out[adr:adr + 4] = _quat(spherical_rotation(j, qq[off:off + 3]))
                continue
            idx, _ = j.elementary()
            for f, n, sl in zip(idx, m.steps, m.slides, strict=True):
                out[model.jnt_qposadr[_jid(model, n)]] = qq[off + f]
                if sl:
                    out[model.jnt_qposadr[_jid(model, sl)]] = j.pitch * qq[off + f]
        return out

    def coordinates(self, data: mujoco.MjData, hint: npt.ArrayLike | None = None) -> FloatArray:
        """Mechanism coordinates ``(nq,)`` at the state of ``data`` (needs ``xmat`` filled for an S closed by
        a connect). Spherical angles are chosen nearest ``hint (nq,)`` (see :func:`spherical_angles`)."""
        model = self.model
        out = np.zeros(self.mechanism.nq)
        h = None if hint is None else np.asarray(hint, dtype=float)
        for m in self.maps:
            j = m.joint
            off = self._offset(j)
            if m.kind in ("ball", "connect"):
                out[off:off + 3] = spherical_angles(j, self._relative_rotation(m, data),
                                                    None if h is None else h[off:off + 3])
                continue
            idx, _ = j.elementary()
            for f, n in zip(idx, m.steps, strict=True):
                out[off + f] = data.qpos[model.jnt_qposadr[_jid(model, n)]]
        return out

    def _relative_rotation(self, m: _JointMap, data: mujoco.MjData) -> FloatArray:
        model = self.model
        if m.kind == "ball":
            adr = model.jnt_qposadr[_jid(model, m.steps[0])]
            return _mat(data.qpos[adr:adr + 4])
        rp = _body_rot(model, data, m.parent)
        rc = _body_rot(model, data, m.child)
        out: FloatArray = rp.T @ rc
        return out

    def reset(self, data: mujoco.MjData, q: npt.ArrayLike | None = None) -> None:
        """Put ``data`` at configuration ``q`` (default: the assembled one) at rest, controls at the
        keyframe's, then ``mj_forward``."""
        mujoco.mj_resetDataKeyframe(self.model, data, 0)
        if q is not None:
            data.qpos[:] = self.qpos(q)
        mujoco.mj_forward(self.model, data)

    # ---- readouts ----------------------------------------------------------------------------
    def leg_screws(self, data: mujoco.MjData, hint: npt.ArrayLike | None = None) -> list[FloatArray]:
        """Joint screws ``(k_L, 6)`` of each leg read from the simulated state, in the order of
        ``mechanism.leg_screws(q)`` (elementary steps; sub-loops: branch 0).

        Hinges and slides through :func:`storm_sim.joint_screws` (``xanchor``, ``xaxis``); a helical
        joint is its hinge twist plus ``pitch`` times its slide twist; a spherical joint is three
        rotations through its centre about the parent-frame axes turned by the preceding steps, at
        the angles decomposed from the relative rotation of its two bodies (nearest ``hint``).
        """
        model = self.model
        h = None if hint is None else np.asarray(hint, dtype=float)
        out = []
        for path in self.leg_maps:
            rows: list[FloatArray] = []
            for mi in path:
                m = self.maps[mi]
                rows.extend(self._joint_rows(model, data, m, h))
            out.append(np.array(rows).reshape(-1, 6))
        return out

    def _joint_rows(self, model: mujoco.MjModel, data: mujoco.MjData, m: _JointMap,
                    hint: FloatArray | None) -> list[FloatArray]:
        j = m.joint
        if m.kind == "direct":
            return [joint_screws(model, data, n).twists[0] for n in m.steps]
        if m.kind == "helical":
            hinge = joint_screws(model, data, m.steps[0]).twists[0]
            slide = joint_screws(model, data, m.slides[0]).twists[0]
            return [hinge + j.pitch * slide]
        off = self._offset(j)
        near = None if hint is None else hint[off:off + 3]
        angles = spherical_angles(j, self._relative_rotation(m, data), near)
        rp = _body_rot(model, data, m.parent)
        if m.kind == "ball":
            centre = np.array(data.xanchor[_jid(model, m.steps[0])])
        else:
            centre = _body_point(model, data, m.parent, m.centre - self._origin(m.parent))
        idx, axes = _spherical_steps(j)
        cur = rp
        rows = []
        for f, ax in zip(idx, axes, strict=True):
            w = cur @ ax
            rows.append(np.concatenate([w, np.cross(centre, w)]))
            cur = cur @ _rot(ax, float(angles[f]))
        return rows

    def _origin(self, body: str) -> FloatArray:
        if not body:
            return np.zeros(3)
        model = self.model
        bid = _bid(model, body)
        # reference world position of the body: the sum of the body offsets up the tree (frames are
        # world-aligned at the reference)
        pos = np.zeros(3)
        while bid > 0:
            pos += model.body_pos[bid]
            bid = int(model.body_parentid[bid])
        return pos

    @cached_property
    def _gaps(self) -> _GapProbe:
        return _GapProbe.of(self.model)

    def closure_gaps(self, data: mujoco.MjData) -> ClosureGaps:
        """Gaps of the loop-closing equalities at the state of ``data`` (see :func:`closure_gaps`)."""
        return self._gaps(data)

    def tensions(self, data: mujoco.MjData) -> FloatArray:
        """Cable tensions ``(n_cables,)`` (N, from the ``actuatorfrc`` sensors; positive = pulling)."""
        model = self.model
        out = np.zeros(len(self.tension_sensors))
        for i, s in enumerate(self.tension_sensors):
            sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, s)
            out[i] = data.sensordata[model.sensor_adr[sid]]
        return out


def sim_leg_screws(sim: SimMechanism, data: mujoco.MjData,
                   hint: npt.ArrayLike | None = None) -> list[FloatArray]:
    """Joint screws of each leg read from the simulated state, in the order of ``mechanism.leg_screws(q)``
    (the same as :meth:`SimMechanism.leg_screws`)."""
    return sim.leg_screws(data, hint)


def _jid(model: mujoco.MjModel, name: str) -> int:
    jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
    if jid < 0:
        raise ValueError(f"joint: no joint named {name!r} in the model")
    return int(jid)


def _bid(model: mujoco.MjModel, name: str) -> int:
    bid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
    if bid < 0:
        raise ValueError(f"body: no body named {name!r} in the model")
    return int(bid)


def _body_rot(model: mujoco.MjModel, data: mujoco.MjData, body: str) -> FloatArray:
    if not body:
        return np.eye(3)
    return np.array(data.xmat[_bid(model, body)]).reshape(3, 3)


def _body_point(model: mujoco.MjModel, data: mujoco.MjData, body: str, local: FloatArray) -> FloatArray:
    if not body:
        return np.array(local)
    bid = _bid(model, body)
    out: FloatArray = data.xpos[bid] + data.xmat[bid].reshape(3, 3) @ local
    return out

