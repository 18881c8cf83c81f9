"""What the STORM-Sim environments share: the model, the frame step, readouts, the screw check, rendering.

An environment owns one :class:`storm_sim.SimMechanism` (``build_sim`` of its mechanism) and one
``MjData``. A step maps the normalized action to the actuators' controls, steps MuJoCo ``frame_skip``
times and reads the mechanism back by index arrays (:class:`storm_sim.readouts.MechanismReader`): its
coordinates and their rates, the platform pose and its twist ``[ω; v]`` (:func:`storm_sim.body_twist`:
``v`` the velocity of the body point at the world origin, STORM eq. 1).

The screw information of a step (:mod:`storm_envs._probe`) is STORM's analysis of the simulated state
from MuJoCo's joint screws (DOF, motion type, platform freedoms, margins), every ``analysis_every`` steps,
and the residual of the observed platform twist against the predicted freedoms at every step.

Rendering is off-screen (``render_mode="rgb_array"``) through :class:`storm_sim.OverlayRenderer`, with the
screw overlays of :class:`storm_sim.MechanismScene` (constraint wrenches, platform twists, cable tensions)
unless ``overlays=False``.
"""

from __future__ import annotations

from storm_sim.render import select_backend

select_backend()  # MUJOCO_GL must be set before the first `import mujoco` (rendering is off-screen).

import math  # noqa: E402
import os  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import TYPE_CHECKING, Any  # noqa: E402

import gymnasium as gym  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import numpy.typing as npt  # noqa: E402

from storm_core import Mechanism, library_names  # noqa: E402
from storm_core.io import read_mechanism  # noqa: E402
from storm_core.library import load_mechanism  # noqa: E402
from storm_sim import build_sim  # noqa: E402
from storm_sim.readouts import LiveAnalysis, MechanismReader  # noqa: E402
from storm_sim.validation import Scale  # noqa: E402

from ._probe import FREEDOM_TOL, ClosedProbe, LiveProbe  # noqa: E402

if TYPE_CHECKING:
    from storm_sim.model import SimMechanism

FloatArray = npt.NDArray[np.float64]
ActionArray = npt.NDArray[np.float32]
Camera = str | tuple[float, ...] | None
"""A camera: ``None`` (the default view of storm_sim), ``(azimuth, elevation[, distance])`` (degrees,
degrees, multiples of the model extent) or the name of a model camera."""

#: Floor of the twist norm in the relative residual, in model lengths per second: a platform slower than
#: this is at rest, and its twist is measured against the floor (compliance, not motion).
RESIDUAL_SPEED_FLOOR = 1e-2


# ---- constructor arguments ----------------------------------------------------------------------

def resolve_mechanism(model: object, argument: str = "model") -> Mechanism:
    """A mechanism: a library model name, a mechanism file (XML, URDF, SDF) or a storm_core Mechanism.

    ValueError naming ``argument``; an unknown name lists the known ones."""
    if isinstance(model, Mechanism):
        return model
    names = library_names()
    if isinstance(model, (str, os.PathLike)):
        text = os.fspath(model)
        if isinstance(model, str) and text in names:
            return load_mechanism(text)
        path = Path(text)
        if path.is_file():
            try:
                return read_mechanism(path)
            except ValueError as exc:
                raise ValueError(f"{argument}: {exc}") from None
        raise ValueError(f"{argument}: unknown model {text!r} (known: {', '.join(names)}; "
                         "or the path of a mechanism XML, URDF or SDF file)")
    raise ValueError(f"{argument}: expected a library model name, a mechanism file path or a storm_core "
                     f"Mechanism, got {type(model).__name__}")


def positive_int(value: object, argument: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or int(value) < 1:
        raise ValueError(f"{argument}: must be a positive integer, got {value!r}")
    return int(value)


def finite_number(value: object, argument: str, *, positive: bool = False, low: float | None = None,
                  high: float | None = None) -> float:
    """``value`` as a float; ValueError naming ``argument`` unless finite (and > 0, and in [low, high])."""
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"{argument}: expected a number, got {value!r}") from None
    if isinstance(value, bool) or not math.isfinite(x):
        raise ValueError(f"{argument}: must be a finite number, got {value!r}")
    if positive and x <= 0:
        raise ValueError(f"{argument}: must be positive, got {value!r}")
    if (low is not None and x < low) or (high is not None and x > high):
        raise ValueError(f"{argument}: must be in [{low:g}, {high:g}], got {value!r}")
    return x


def check_camera(camera: object) -> Camera:
    if camera is None or isinstance(camera, str):
        return camera
    if isinstance(camera, (tuple, list)) and len(camera) in (2, 3):
        values = tuple(finite_number(v, "camera") for v in camera)
        if len(values) == 3 and values[2] <= 0:
            raise ValueError(f"camera: the distance must be positive, got {camera!r}")
        return values
    raise ValueError(f"camera: expected None, a model camera name or (azimuth, elevation[, distance]), "
                     f"got {camera!r}")


# ---- geometry -----------------------------------------------------------------------------------

def quaternion_angle(a: FloatArray, b: FloatArray) -> float:
    """Rotation angle (rad, in [0, π]) between the orientations of the unit quaternions ``a`` and ``b``."""
    norms = math.sqrt(a.dot(a)) * math.sqrt(b.dot(b))  # np.linalg.norm's sqrt(x · x), without its checks
    dot = abs(float(a.dot(b)) / max(norms, 1e-300))
    return 2.0 * math.acos(min(1.0, dot))


# ---- the environment base -----------------------------------------------------------------------

class StormEnv(gym.Env[FloatArray, ActionArray]):
    """Base of the STORM-Sim environments (not registered): model, actuators, frame step, readouts, render.

    Subclasses set ``action_space`` / ``observation_space`` and implement ``reset`` and ``step``.
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, mechanism: Mechanism, *, frame_skip: int, width: int, height: int, camera: object,
                 overlays: bool, render_mode: str | None, analysis: bool, gravity: bool = True,
                 analysis_every: int = 1) -> None:
        self.frame_skip = positive_int(frame_skip, "frame_skip")
        self.analysis_every = positive_int(analysis_every, "analysis_every")
        self.width = positive_int(width, "width")
        self.height = positive_int(height, "height")
        self.camera = check_camera(camera)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode: must be None or one of {self.metadata['render_modes']}, "
                             f"got {render_mode!r}")
        self.render_mode = render_mode
        self.overlays = bool(overlays)
        self.analysis = bool(analysis)
        self.mechanism = mechanism
        self.sim: SimMechanism = build_sim(mechanism)
        self.model: Any = self.sim.model
        if not gravity:
            self.model.opt.gravity[:] = 0.0
        self.data: Any = self.sim.make_data()
        self._scratch: Any = mujoco.MjData(self.model)
        if self.camera is not None:
            from storm_sim.render import scene_camera

            try:
                scene_camera(self.sim, self.camera)
            except ValueError as exc:
                raise ValueError(f"camera: {exc}") from None
        fps = 1.0 / self.dt
        self.metadata = {**type(self).metadata, "render_fps": int(round(fps)) if abs(fps - round(fps)) < 1e-9
                         else fps}
        model = self.model
        self.platform_id = self.body_id(self.sim.platform)
        self.tool_id = self.body_id(self.sim.end_body)
        self.is_cable = np.array([a in self.sim.tendons for a in self.sim.actuators], bool)
        self.ctrl_low = np.array(model.actuator_ctrlrange[:, 0], dtype=float)
        self.ctrl_high = np.array(model.actuator_ctrlrange[:, 1], dtype=float)
        # force of a servo at half its range from its set point (kp · range / 2), a cable motor's top tension
        kp = np.array(model.actuator_gainprm[:, 0], dtype=float)
        half = 0.5 * (self.ctrl_high - self.ctrl_low)
        self.force_scale = np.where(self.is_cable, self.ctrl_high, np.abs(kp) * half)
        self.force_scale = np.where(self.force_scale > 0, self.force_scale, 1.0)
        # controls = offset + slope · clip(a, low, 1): servos from [-1, 1], cables from [0, 1] of their range
        self._action_low = np.where(self.is_cable, 0.0, -1.0)
        self._ctrl_slope = (self.ctrl_high - self.ctrl_low) / (1.0 - self._action_low)
        self._ctrl_offset = self.ctrl_low - self._action_low * self._ctrl_slope
        self._force_scale_sq = self.force_scale * self.force_scale
        pts = [np.asarray(mechanism.joint_points(), dtype=float).reshape(-1, 3)]
        if mechanism.cables:
            pts.append(np.array([c.anchor for c in mechanism.cables], dtype=float))
        self.scale: Scale = Scale.of_points(np.concatenate(pts))
        self.reader = MechanismReader(self.sim)
        floor = RESIDUAL_SPEED_FLOOR * self.scale.length
        live = LiveAnalysis(self.sim, self.scale.centre, self.scale.length, reader=self.reader)
        self.probe: LiveProbe | ClosedProbe = (
            LiveProbe(live, floor, self.analysis_every) if live.supported
            else ClosedProbe(mechanism, self.scale, floor, self.analysis_every))
        self._jacp = np.zeros((3, model.nv))
        self._jacr = np.zeros((3, model.nv))
        self._nu = int(model.nu)
        self._finite_qpos, self._finite_qvel = np.empty(model.nq, bool), np.empty(model.nv, bool)
        self._inv_force_scale_sq = 1.0 / self._force_scale_sq
        self._forces = np.zeros((self.frame_skip, model.nu))
        self._force_rows = list(self._forces)  # row views, written in place at each substep
        self._origin = np.zeros(3)
        self._q_hint = np.array(self.sim.q0, dtype=float)
        #: Configurations ``(k, nq)`` the default camera frames besides the assembled one (subclasses set it).
        self.frame_configurations: FloatArray | None = None
        self._renderer: Any = None
        self._scene: Any = None
        self._render_camera: Any = None
        self._scene_option: Any = None

    @property
    def dt(self) -> float:
        """Seconds of simulated time per step (``frame_skip · timestep``)."""
        return float(self.model.opt.timestep) * self.frame_skip

    def body_id(self, name: str) -> int:
        """Id of the MuJoCo body ``name`` (a mechanism link name)."""
        bid = int(mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, name))
        if bid < 0:  # pragma: no cover - build_sim names the bodies after the links
            raise ValueError(f"body: no body named {name!r} in the model")
        return bid

    # ---- actions ----------------------------------------------------------------------------
    def controls(self, action: npt.ArrayLike) -> FloatArray:
        """Actuator controls of a normalized action: servos ``[-1, 1]``, cables ``[0, 1]`` of their range."""
        a = np.asarray(action, dtype=float)
        if a.shape != self._action_low.shape:
            a = a.reshape(-1)
            if a.shape != self._action_low.shape:
                raise ValueError(f"action: expected shape ({self.model.nu},), got {np.shape(action)}")
        if not np.isfinite(a).all():
            raise ValueError(f"action: must be finite, got {a}")
        out: FloatArray = a.clip(self._action_low, 1.0)  # a new array: scaled in place
        out *= self._ctrl_slope
        out += self._ctrl_offset
        return out

    def normalized(self, ctrl: npt.ArrayLike) -> FloatArray:
        """The normalized action of actuator controls (the inverse of :meth:`controls`)."""
        c = np.asarray(ctrl, dtype=float)
        width = self.ctrl_high - self.ctrl_low
        frac = (c - self.ctrl_low) / np.where(width > 0, width, 1.0)
        out: FloatArray = np.where(self.is_cable, frac, 2.0 * frac - 1.0)
        return out

    def do_simulation(self, ctrl: FloatArray) -> float:
        """Step ``frame_skip`` times with the controls ``ctrl``; the effort, the mean over the substeps and
        actuators of ``(actuator force / force scale)²`` (servo: ``kp`` times half its range; cable: its top
        tension)."""
        model, data = self.model, self.data
        np.copyto(data.ctrl, ctrl)
        forces = self._forces  # (frame_skip, nu): the actuator forces of each substep
        force = data.actuator_force  # a view into MjData
        step = mujoco.mj_step
        for row in self._force_rows:
            step(model, data)
            row[:] = force
        # mj_step leaves the position-dependent quantities (xpos, xmat, Jacobians) at the state before its
        # last integration; recompute them for the readouts (this does not change the state)
        mujoco.mj_forward(model, data)
        if not self._nu:
            return 0.0
        return float(np.einsum("ki,ki,i->", forces, forces, self._inv_force_scale_sq)) / forces.size

    # ---- the step, in three parts (the dm_control tasks run the middle one themselves) --------
    def step(self, action: ActionArray) -> tuple[FloatArray, float, bool, bool, dict[str, Any]]:
        ctrl = self.prepare(action)
        effort = self.do_simulation(ctrl)
        obs, reward, terminated, info = self.conclude(ctrl, effort)
        return obs, reward, terminated, False, info

    def prepare(self, action: ActionArray) -> FloatArray:
        """The actuator controls of ``action`` (and whatever else acts during the step)."""
        return self.controls(action)

    def conclude(self, ctrl: FloatArray, effort: float) -> tuple[FloatArray, float, bool, dict[str, Any]]:
        """Observation, reward, termination and info after the simulation has advanced one step."""
        raise NotImplementedError

    def observation_blocks(self) -> tuple[tuple[str, int], ...]:
        """The observation's parts in order: (name, size) (the dm_control tasks' observation keys)."""
        raise NotImplementedError

    def effort_now(self) -> float:
        """``mean((actuator force / force scale)²)`` at the current state (:meth:`do_simulation`'s effort
        of one substep)."""
        if not self._nu:
            return 0.0
        force = np.asarray(self.data.actuator_force)
        return float(np.mean(force * force / self._force_scale_sq))

    def adopt_data(self, data: Any) -> None:
        """Run on ``data``, an ``MjData`` of this environment's model (a dm_control physics' data)."""
        self.data = data

    def set_state(self, q: FloatArray) -> None:
        """Put the simulation at the closed configuration ``q`` at rest, the servos holding it."""
        self.sim.reset(self.data, q)
        self.data.ctrl[:] = 0.0
        servo = ~self.is_cable
        if np.any(servo):
            self.data.ctrl[servo] = np.asarray(q, dtype=float)[self.mechanism.actuated_indices]
        mujoco.mj_forward(self.model, self.data)
        self._q_hint = np.array(q, dtype=float)

    # ---- readouts ---------------------------------------------------------------------------
    def finite(self) -> bool:
        """Whether the state (``qpos``, ``qvel``) is all finite numbers."""
        data = self.data
        return bool(np.isfinite(data.qpos, out=self._finite_qpos).all()
                    and np.isfinite(data.qvel, out=self._finite_qvel).all())

    def coordinates(self) -> tuple[FloatArray, FloatArray]:
        """Mechanism coordinates ``q (nq,)`` and rates ``q̇ (nq,)`` (rad, m; per second) at the current state
        (:meth:`storm_sim.readouts.MechanismReader.read`: hinges and slides from ``qpos``/``qvel``, a
        spherical joint's angles nearest the previous step's and their rates from its bodies' relative
        angular velocity); nan when the state is not finite."""
        return self.read_coordinates(not self.finite())

    def read_coordinates(self, diverged: bool) -> tuple[FloatArray, FloatArray]:
        """:meth:`coordinates` when the caller has already checked :meth:`finite` (``diverged`` its
        negation): nan when diverged."""
        if diverged:
            nan = np.full(self.mechanism.nq, np.nan)
            return nan, nan.copy()
        q, rates = self.reader.read(self.data, self._q_hint)
        self._q_hint = q
        return q, rates

    def body_pose(self, body: int) -> tuple[FloatArray, FloatArray]:
        """World position ``(3,)`` (m) and orientation quaternion ``(4,)`` (w, x, y, z) of body ``body``."""
        return np.array(self.data.xpos[body], dtype=float), np.array(self.data.xquat[body], dtype=float)

    def platform_twist(self) -> FloatArray:
        """The platform's twist ``[ω; v]`` (rad/s, m/s; ``v`` of the body point at the world origin)."""
        data = self.data
        mujoco.mj_jac(self.model, data, self._jacp, self._jacr, self._origin, self.platform_id)
        qvel = data.qvel
        out: FloatArray = np.empty(6)  # storm_sim.body_twist: [jacr qvel; jacp qvel], no temporaries
        np.dot(self._jacr, qvel, out=out[:3])
        np.dot(self._jacp, qvel, out=out[3:])
        return out

    def pose_at(self, q: FloatArray, body: int) -> tuple[FloatArray, FloatArray]:
        """Position and quaternion of body ``body`` at the mechanism configuration ``q`` (kinematics only)."""
        s = self._scratch
        s.qpos[:] = self.sim.qpos(q)
        mujoco.mj_kinematics(self.model, s)
        return np.array(s.xpos[body], dtype=float), np.array(s.xquat[body], dtype=float)

    def reset_probe(self, q: FloatArray) -> None:
        """Start the screw information over at the (closed) start configuration ``q``."""
        if self.analysis:
            self.probe.reset(q, self.data)

    def screw_info(self, q: FloatArray, twist: FloatArray | None = None) -> dict[str, Any]:
        """The probe's entries (:mod:`storm_envs._probe`) at the read coordinates ``q`` and the platform
        twist ``twist`` (default: read now; pass it when the observation already has it) (none with
        ``analysis=False``)."""
        if not self.analysis:
            return {}
        return self.probe(q, self.platform_twist() if twist is None else twist, self.data)

    # ---- rendering --------------------------------------------------------------------------
    def render(self) -> npt.NDArray[np.uint8] | None:
        """An RGB image ``(height, width, 3)`` of the current state (``render_mode="rgb_array"``), with the
        screw overlays of the analysis at that state unless ``overlays=False``; ``None`` otherwise."""
        if self.render_mode != "rgb_array":
            return None
        if self._renderer is None:
            from storm_sim import MechanismScene, OverlayRenderer
            from storm_sim.render import scene_camera

            self._renderer = OverlayRenderer(self.model, (self.width, self.height))
            self._render_camera = scene_camera(self.sim, self.camera, self.frame_configurations)
            self._scene_option = mujoco.MjvOption()
            if self.overlays:
                self._scene = MechanismScene(self.sim, pixel_scale=self.height / 480.0)
                if self.sim.tendons:  # the scene draws the cables, coloured by tension
                    self._scene_option.flags[mujoco.mjtVisFlag.mjVIS_TENDON] = 0
        image: npt.NDArray[np.uint8] = self._renderer.render(
            self.data, camera=self._render_camera, scene_option=self._scene_option,
            scene_callback=self._scene)
        return image

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
            self._scene = None


__all__ = ["FREEDOM_TOL", "RESIDUAL_SPEED_FLOOR", "StormEnv", "check_camera", "finite_number",
           "positive_int", "quaternion_angle", "resolve_mechanism"]
