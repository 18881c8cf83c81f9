"""Every tolerance of storm_core, named and documented once (issue 12).

Rank decisions are relative: a singular value (or, for the cofactor method, a relative distance from the
span kept so far) counts when it exceeds ``tol`` times the largest, on the scale-normalized coordinates of
:mod:`storm_core.screws._rank` (centre of the axes' points, characteristic length ``L``, unit rows).
Closure tolerances are absolute, in radians and the mechanism's length unit (metres). The compiled kernel
(``storm_core/analysis/_kernel.c``) receives every tolerance it uses as an argument (:func:`kernel_rules`).
"""

from __future__ import annotations

# ---- rank decisions ------------------------------------------------------------------------------

#: Default relative tolerance of every rank decision (the ``tol`` of :func:`storm_core.analyze`).
DEFAULT_RTOL = 1e-9

#: A decision is flagged near-singular when a kept or dropped value is within this factor of ``tol``.
NEAR_SINGULAR_FACTOR = 1e3

#: Entries of a unit normalized basis screw below this fraction of ``tol`` are noise and are set to zero
#: (:func:`hat_zero`; a tenth of the tolerance: 1e-10 at the default). A computed reciprocal screw
#: inherits the input's inaccuracy (loops closed to ~1e-12, axes parallel to rounding): the couple of a
#: 3-UPU leg came out with a direction part ~1e-11, a "wrench" of pitch 1e11 m that spoiled the next
#: length scale (and the motion type). Components that small are below what the rank decision at ``tol``
#: treats as zero, so clearing them is consistent.
HAT_ZERO_OF_TOL = 0.1

#: The clearing level at the default tolerance (``HAT_ZERO_OF_TOL * DEFAULT_RTOL``).
HAT_ZERO = HAT_ZERO_OF_TOL * DEFAULT_RTOL


def hat_zero(tol: float) -> float:
    """The level below which entries of unit normalized screws are noise at tolerance ``tol``
    (:data:`HAT_ZERO_OF_TOL` ``* tol``)."""
    return HAT_ZERO_OF_TOL * tol


#: The tolerance of a mechanism analysis (:func:`storm_core.analyze`) lies in this range. Above the top,
#: a well-conditioned system counts as singular (1e-2 is, for one, a 1 mm offset on a 10 cm leg), and the
#: decisions of one analysis stop agreeing with one another (``tol=1`` made every system rank 0: motion
#: type "6T"). Below the bottom, ten times ``HAT_ZERO``, the clearing of noise entries of the reciprocal
#: screws (each analysis step feeds the next) would itself decide orders.
ANALYSIS_RTOL_RANGE = (10 * HAT_ZERO, 1e-2)

#: A screw's direction part counts (finite pitch) when ``|s|² > FINITE_PITCH_RATIO |s0|²``: below, the
#: screw is a couple / translation ``[0; s0]`` to rounding (a pitch above 1e12 in the length unit).
FINITE_PITCH_RATIO = 1e-24

#: A length scale below this fraction of the coordinates' own lengths (``|s0|/|s|``, ``|c|``) is
#: rounding noise; see :func:`storm_core.screws._rank.length_scale`.
LENGTH_NOISE = 1e-12

#: Lengths below this, in the coordinates' own unit (a micrometre when they are in metres), are
#: rounding noise too: axes that all meet within it of the origin count as concurrent there.
ABSOLUTE_LENGTH_NOISE = 1e-6

#: A mechanism smaller than this (largest distance of a joint point from their centroid, in its length
#: unit) is refused by the analysis: its offsets would approach ``ABSOLUTE_LENGTH_NOISE``, below which
#: lengths count as rounding noise (give its lengths in a smaller unit). A hundred times that noise.
MIN_EXTENT = 1e-4

#: The analysis refuses a mechanism whose coordinates resolve its geometry (``eps (|x| + e) / e`` for a
#: mechanism of extent ``e`` at distance ``|x|`` from the world origin) to worse than this fraction of
#: ``tol``: its rank decisions would be deciding rounding noise. (The computation itself runs about a
#: point near the mechanism; only the rounding of the coordinates as given remains.) With the default
#: ``tol`` a mechanism 0.4 m across is analysed up to ~200 km from the origin.
RESOLUTION_OF_TOL = 0.1

#: The compiled kernel's one-sided Jacobi SVD treats a column below this fraction of ``|A|`` (Frobenius)
#: as zero: rotations shrink the null columns on and on, into subnormal numbers, without it.
SVD_ZERO_COLUMN = 1e-30

# ---- readable bases (storm_core.screws._describe) ----------------------------------------------

#: Relative tolerance of the direction-space decisions of the readable bases on unit screws.
DIRECTION_TOL = 1e-9

#: A described screw's pitch below this times its scale (``1 + |point|``) is zero: a force / rotation.
ZERO_PITCH_TOL = 1e-9

#: Described screws pass through a common point when the least-squares residual of that point is below
#: this times the scale.
COMMON_POINT_TOL = 1e-8

#: Entries of a described screw's numbers below this times their scale print as 0.
PRINT_ZERO = 1e-12

# ---- loop closure --------------------------------------------------------------------------------

#: Largest closure error (radians / metres) accepted by :func:`storm_core.analyze` before it refuses
#: ``q``, and the largest loop gap of a joint graph counted as assembled.
CLOSURE_TOL = 1e-7

#: Default of :meth:`storm_core.Mechanism.is_closed`: the largest residual (radians / metres) of a
#: closed configuration.
CLOSED_TOL = 1e-9

#: The Gauss-Newton target of :meth:`storm_core.Mechanism.close` and ``follow`` (radians / metres): the
#: largest closure residual entry of a solved configuration.
CLOSE_SOLVE_TOL = 1e-12

#: Below this ``|sin θ|`` a rotation's vector is read from its antisymmetric part as is (``θ → 0``:
#: ``θ / sin θ → 1``); above, scaled by ``θ / sin θ``. Near a half turn the axis comes from the symmetric
#: part instead (see ``rotation_log``).
ROTATION_SINE = 1e-12


# ---- cables (storm_core.cables) ------------------------------------------------------------------

#: A positive null vector of a structure matrix counts only when its min/max tension ratio exceeds this
#: (:func:`storm_core.cables.force_closure`).
CLOSURE_MARGIN_TOL = 1e-9

#: Torque shortfall allowed by :func:`storm_core.cables.tensions_for_torque`, relative to ``t_max`` times
#: each row of ``A`` (the rows scaled to unit norm).
TENSION_FEAS_TOL = 1e-8

#: A cable shorter than this times the size of its end points (at least 1) counts as zero length.
CABLE_ZERO_LENGTH = 1e-12

#: The exact vertex solutions of the small cable programs (:mod:`storm_core.cables._vertex`): a candidate
#: is feasible when it violates no bound by more than this (unit null-space rows, tensions in units of
#: the largest upper bound) ...
VERTEX_TOL = 1e-9

#: ... and a basis of unit-row columns (entries within ±1, so ``|det| ≤ n^(n/2)``) counts as singular when
#: ``|det|`` is at most this (a degenerate vertex is also reached through a regular basis, and a basis this
#: close to singular would need tensions beyond any bound).
SINGULAR_DET = 1e-10


# ---- the compiled kernel ------------------------------------------------------------------------


def kernel_rules(tol: float) -> tuple[float, ...]:
    """The tolerances the compiled kernel uses at rank tolerance ``tol``, in the order of ``Rules`` in
    ``_kernel.c`` (its ``rules`` argument): :func:`hat_zero`, LENGTH_NOISE, ABSOLUTE_LENGTH_NOISE,
    FINITE_PITCH_RATIO, SVD_ZERO_COLUMN, ROTATION_SINE."""
    return (hat_zero(tol), LENGTH_NOISE, ABSOLUTE_LENGTH_NOISE, FINITE_PITCH_RATIO, SVD_ZERO_COLUMN,
            ROTATION_SINE)
