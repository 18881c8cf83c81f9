"""MuJoCo models (MJCF) built from a :class:`storm_core.Mechanism`, and readouts back to its coordinates.

The model mirrors the mechanism joint for joint (STORM Sec. II-A, Table I):

- R a hinge, P a slide, S a ball (three hinges when actuated, or with ``spherical="hinges"``), U two
  hinges, C a hinge and a slide, E (planar) two slides and a hinge, H a hinge and a slide on one axis
  coupled by a joint equality (``slide = pitch · hinge``). A multi-DOF joint puts its MuJoCo joints
  in one body, in the joint's elementary order: MuJoCo applies the joints of a body one after the
  other, each on the frame the previous ones moved, which is the product of exponentials inside the
  joint (the second U axis turns with the first), so no intermediate massless body is needed.
- Every body frame is aligned with the world at the reference configuration ``q = 0`` and sits at
  the point of the joint that moves it, so MuJoCo's ``qpos0`` *is* the reference and a hinge or
  slide ``qpos`` equals the mechanism coordinate (an inverted joint gets negated axes).
- Each leg is a chain of bodies from the world. The platform is the body at the end of leg 0; every
  other leg ends on it through an equality constraint: a ``connect`` at the centre of its last joint
  when that joint is spherical (the constraint *is* the ball joint), else a ``weld`` of a closing body
  (which carries the leg's last joint) onto the platform, with ``relpose`` the pose at the reference.
  Sub-loops alike: branch 0 continues the leg, the other branches close onto the link after it.
- Cables are spatial tendons from a site on the world (anchor) to a site on the link (attachment),
  pulled by a ``motor`` with ``gear="-1"`` and ``ctrlrange="0 T_max"``: a positive command is a
  positive tension (the actuator force shortens the tendon), read back by an ``actuatorfrc`` sensor.
- Joint names are the mechanism's coordinate names (joint name, plus ``[i]`` for a freedom of a
  multi-DOF joint; a ball keeps the joint name, a helical slide is ``<name>:slide``), body names the
  mechanism's link names, so readouts map back to the mechanism's coordinates.

The model is one ``mujoco.MjSpec`` compiled once (:func:`build_sim`, :mod:`storm_sim.model._build`): the
body tree (:mod:`._spec_bodies`), closures and couplings (:mod:`._spec_equalities`), actuators, cables and
sensors (:mod:`._spec_actuators`), gains (:mod:`._gains`); its file is the spec's XML (:mod:`._xml_text`).
This module gathers the public names and writes the menagerie folders: ``python -m storm_sim.model._mjcf``.

Solver settings keep the loops closed: ``implicitfast`` at ``timestep`` 1 ms, Newton with enough
iterations, and stiff, nearly hard equality constraints (``solref`` time constant 2·timestep, the
smallest MuJoCo allows; ``solimp`` 0.999 … 0.9999); the gap left is the integration drift, which
scales with timestep². A closing body gets a link-like inertia (a tiny one makes the weld soft).
Joint damping and the servo gains come from one compile of the model without actuators: the
inertia each actuator drives through the closed loops (the others locked) and the gravity load it
holds. A servo's range is the joint's limits, else the widest band around the assembled value whose
ends still close the loops (so random set points stay reachable).
"""

from __future__ import annotations

from storm_sim.model._build import build_sim
from storm_sim.model._gains import servo_attributes
from storm_sim.model._gaps import ClosureGaps, closure_gaps, warning_counts
from storm_sim.model._menagerie import (
    DEFAULT_ASSETS,
    copy_meshes,
    main,
    menagerie_folders,
    model_files,
    readme,
    scene_xml,
    write_menagerie,
)
from storm_sim.model._rollout import Rollout, random_controls, random_rollout
from storm_sim.model._settings import (
    DAMPING_TIME,
    DENSITY,
    EQUALITY_SOLIMP,
    KEYFRAME,
    RADIUS_FRACTION,
    SERVO_BAND_ANGLE,
    SERVO_BAND_LENGTH,
    SERVO_HZ,
    TIMESTEP,
    Actuator,
    Spherical,
)
from storm_sim.model._sim import SimMechanism, sim_leg_screws
from storm_sim.model._spherical import spherical_angles, spherical_rotation

__all__ = ["DAMPING_TIME", "DEFAULT_ASSETS", "DENSITY", "EQUALITY_SOLIMP", "KEYFRAME", "RADIUS_FRACTION",
           "SERVO_BAND_ANGLE", "SERVO_BAND_LENGTH", "SERVO_HZ", "TIMESTEP", "Actuator", "ClosureGaps",
           "Rollout",
           "SimMechanism", "Spherical",
           "build_sim", "closure_gaps", "copy_meshes", "main", "menagerie_folders", "model_files",
           "random_controls", "random_rollout", "readme", "scene_xml", "servo_attributes", "sim_leg_screws",
           "spherical_angles", "spherical_rotation", "warning_counts", "write_menagerie"]


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
