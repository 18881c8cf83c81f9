"""Settings of the MuJoCo models built from mechanisms (:func:`storm_sim.model._build.build_sim`): the time
step, the equality impedance, the servo and damping rules, the link drawing, the keyframe name."""

from __future__ import annotations

from typing import Literal

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
Actuator = Literal["position", "motor"]
Spherical = Literal["ball", "hinges"]

#: Default simulation time step (s).
TIMESTEP = 1e-3
#: Equality-constraint impedance (dmin, dmax, width, midpoint, power): nearly hard constraints.
EQUALITY_SOLIMP = (0.999, 0.9999, 0.001, 0.5, 2.0)
#: Servo natural frequency (Hz) that sets ``kp`` from the joint-space inertia.
SERVO_HZ = 2.0
#: Time constant (s) of the passive joint damping, from the joint-space inertia.
DAMPING_TIME = 0.5
#: Half-width of the default servo range around the assembled value: radians, and lengths as a
#: fraction of the model size (used when a joint has no finite limits).
SERVO_BAND_ANGLE = 0.25
SERVO_BAND_LENGTH = 0.05
#: Link capsule radius as a fraction of the model size.
RADIUS_FRACTION = 0.015
#: Density of the link geoms (kg/m³).
DENSITY = 1000.0
#: Name of the keyframe that holds the assembled configuration.
KEYFRAME = "assembled"
#: Significant digits of the gains, damping and inertias written into a model (readable files).
GAIN_DIGITS = 4
