"""The mechanisms of the STORM paper's case studies (Sec. III-A to III-D, Figs. 4-9).

Every builder returns a :class:`~storm_core.mechanism.Mechanism` whose reference configuration ``q = 0``
closes exactly (the geometry is computed in closed form, not solved for); lengths are in metres, angles in
radians; joint names say where a joint sits (``"leg1.P"``, ``"shoulder"``). Above each builder, its
registration in :data:`~storm_core.library._library.LIBRARY`, with the literature values the analysis must
reproduce, each count derived in the comment above it (and again, from the literature, in
tests/test_library.py). World frame: ``z`` up.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from storm_core._validate import FloatArray
from storm_core.library._library import LIBRARY, Expected, SingularCase
from storm_core.library._shapes import X, Y, Z, circle_point, cross, positive, radial, unit_vector, vec
from storm_core.mechanism._joint import Joint
from storm_core.mechanism._mechanism import Mechanism
from storm_core.mechanism._parts import Cable, Element, SubLoop


# ---- Sec. III-A: planar four-bar ----------------------------------------------------------------
# Fig. 4: 4 links, 4 R: spatial CGK 6(4-1-4)+4 = -2, planar 3(4-1-4)+4 = 1. Each 2R leg: 2 twists,
# 4 constraints; their span: couples x, y, force z and the forces along AB and DC = 5 → DOF 1 (the
# rotation about the instant centre AB ∩ DC), redundant 4 + 4 − 5 = 3.
@LIBRARY.add(
    "four-bar",
    description="Planar four-bar crank-rocker analysed as two 2R legs to the coupler (Fig. 4).",
    source="STORM paper, Sec. III-A, Fig. 4",
    tags=("paper", "closed-loop", "loop", "planar", "overconstrained"),
    design={"ground": (0.25, 0.60), "crank": (0.05, 0.20), "coupler": (0.20, 0.50), "rocker": (0.15, 0.45),
            "crank_angle": (-3.1416, 3.1416, "rad")},
    expected=Expected(dof=1, motion_type="1R", cgk=-2, mobility=1, leg_constraints=(4, 4),
                      platform_constraints=5, redundant_constraints=3, space="planar", cgk_in_space=1,
                      singular=(
        # change-point lengths (0.12 + 0.40 = 0.36 + 0.16) at crank angle π: A, B, C, D on the x axis;
        # both legs span {rotation z, translation y} → platform twists 2 (1T1R), constraints 4,
        # redundant 4.
        SingularCase("flat", "change-point four-bar at crank angle π: all four joints on one line",
                     {"ground": 0.40, "crank": 0.12, "coupler": 0.36, "rocker": 0.16, "crank_angle": math.pi},
                     dof=2, motion_type="1T1R", platform_constraints=4, redundant_constraints=4,
                     constraint_singular=True),)))
def four_bar(*, ground: float = 0.40, crank: float = 0.12, coupler: float = 0.35, rocker: float = 0.28,
             crank_angle: float = 1.0) -> Mechanism:
    """Planar four-bar (Fig. 4): pivots ``A = 0`` and ``D = (ground, 0, 0)``, crank ``AB`` at ``crank_angle``
    from ``AD``, coupler ``BC``, rocker ``CD``; all axes along ``z``, ``C`` on the upper assembly branch.
    Analysed as two 2R legs to the coupler (``platform_link=2``); the crank ``A`` is actuated.

    Default lengths are a Grashof crank-rocker (0.12 + 0.40 < 0.35 + 0.28). With
    ``crank + ground = coupler + rocker`` (a change-point linkage) and ``crank_angle = π`` all four
    joints lie on one line: the flat configuration where the DOF rises from 1 to 2.
    """
    g, a, b, c = (positive(v, n) for v, n in ((ground, "ground"), (crank, "crank"), (coupler, "coupler"),
                                                (rocker, "rocker")))
    pa = vec(0.0, 0.0, 0.0)
    pd = vec(g, 0.0, 0.0)
    pb = a * radial(float(crank_angle))
    pc = circle_point(pb, b, pd, c, left=True, what="four-bar")
    return Mechanism.loop([
        Joint.revolute(pa, Z, name="crank", actuated=True),
        Joint.revolute(pb, Z, name="crank_coupler"),
        Joint.revolute(pc, Z, name="coupler_rocker"),
        Joint.revolute(pd, Z, name="rocker"),
    ], platform_link=2, name="four-bar")


# ---- Sec. III-B: threefold deployable four-bar ----------------------------------------------------
def _crank_unit(prefix: str, centre: FloatArray, deploy: FloatArray, elevation: float, crank: float,
                width: float, actuated: bool, limits: tuple[float, float] | None = None
                ) -> tuple[SubLoop, FloatArray]:
    """A four-bar parallelogram crank unit in the vertical plane spanned by ``deploy`` and ``z``.

    Base pivots ``centre ∓ width/2 · deploy``, both cranks of length ``crank`` at ``elevation`` above
    the horizontal, crank axes along ``y_i = z × deploy``. Returns the sub-loop (the coupler translates:
    instantaneously along ``sin φ · deploy − cos φ · z``) and the coupler midpoint.
    """
    axis = cross(Z, deploy)
    arm = crank * (math.cos(elevation) * deploy + math.sin(elevation) * Z)
    e1, e2 = centre - 0.5 * width * deploy, centre + 0.5 * width * deploy
    pa = SubLoop.of(
        [Joint.revolute(e1, axis, name=f"{prefix}.crank1", actuated=actuated, limits=limits),
         Joint.revolute(e1 + arm, axis, name=f"{prefix}.coupler1")],
        [Joint.revolute(e2, axis, name=f"{prefix}.crank2"),
         Joint.revolute(e2 + arm, axis, name=f"{prefix}.coupler2")],
        name="Pa")
    return pa, centre + arm


def _elevations(elevations: Sequence[float]) -> tuple[float, ...]:
    """Three crank elevation angles in (0, π) (radians above the horizontal)."""
    phis = tuple(float(e) for e in elevations)
    if len(phis) != 3 or not all(0.0 < p < math.pi for p in phis):
        raise ValueError(f"elevations: expected three crank elevation angles in (0, π), got {elevations!r}")
    return phis


DEPLOY_FOLDED = 5.0 * math.pi / 6.0
"""Crank elevation of the folded deployable four-bar (radians above the horizontal, leaning inwards)."""
DEPLOY_DEPLOYED = math.pi / 6.0
"""Crank elevation of the deployed deployable four-bar (cranks leaning outwards)."""


# Figs. 5-6, the deploying design (its docstring): 13 links (base, bar, 3 × (2 cranks + coupler), 2
# swivels of the vertical R joints), 17 joints (12 R in the parallelograms, 2 R, 2 C, 1 P), Σf = 19: CGK
# 6(13-1-17)+19 = -11. Legs 1, 2: 2-systems of constraints (couple about x_i, force along the crank),
# leg 3: a 4-system (three couples, force along z × d); equal elevations: platform constraints 5,
# redundant 3; the crank-2 elevation changed: the three force directions independent, DOF 0.
@LIBRARY.add(
    "deployable-four-bar",
    description="Threefold deployable four-bar: three parallelogram crank units carrying a horizontal "
                "bar, one actuator; deploys (1T) with equal crank elevations, locks with unequal ones "
                "(Figs. 5-6).",
    source="STORM paper, Sec. III-B, Figs. 5-6 (ref. [33]); geometry designed from the text",
    tags=("paper", "closed-loop", "parallel", "overconstrained"),
    design={"reach": (0.15, 0.40), "crank": (0.10, 0.30), "width": (0.05, 0.20), "height": (0.25, 0.50)},
    expected=Expected(dof=1, motion_type="1T", cgk=-11, mobility=1, leg_constraints=(2, 2, 4),
                      platform_constraints=5, redundant_constraints=3, singular=(
        SingularCase("unequal-elevations", "crank 2 at 120° (cranks 1, 3 at 150°): the crank forces of "
                     "legs 1, 2 and leg 3's force along z × d are independent",
                     {"elevations": (5 * math.pi / 6, 2 * math.pi / 3, 5 * math.pi / 6)},
                     dof=0, motion_type="0", platform_constraints=6, redundant_constraints=2,
                     constraint_singular=False),)))
def deployable_four_bar(*, elevations: Sequence[float] = (DEPLOY_FOLDED,) * 3, reach: float = 0.25,
                        crank: float = 0.20, width: float = 0.10, height: float = 0.35) -> Mechanism:
    """Threefold deployable four-bar (Sec. III-B, Figs. 5-6, ref. [33]): a horizontal bar carried by three
    four-bar parallelogram crank units, one actuator (crank 1), full-cycle mobility with equal elevations.

    Ref. [33] is not available; this geometry is designed from the paper's text so that its claims hold
    for finite motion, not only instantaneously (:func:`deployable_four_bar_first_order` is the literal
    reading, whose mobility is of first order only). Unit ``i`` is a parallelogram in the vertical plane of
    its deploy direction ``x_i`` (``x``, ``y`` and the bisector ``d = (x + y)/√2``), crank axes along
    ``z × x_i``, both cranks of length ``crank`` at the elevation ``φ_i`` above the horizontal; its coupler
    translates on a circle. The bar (the platform) meets the couplers at ``B_1 = (reach, 0, height)``,
    ``B_2 = (0, reach, height)``, ``B_3 = height z − reach d``: units 1 and 2 through the paper's vertical
    R joint followed by a bushing (C) on the bar's round arm along ``z × x_i`` (the arm slides and turns in
    it), unit 3 (cranks ``√2 · crank`` long) through a vertical keyed post (P) hanging from the bar.

    Screws (derived in tests/test_library.py): legs 1, 2 have 2-systems of constraint wrenches, a couple
    about ``x_i`` and a force through ``B_i`` along the crank ``k_i = cos φ_i x_i + sin φ_i z``; leg 3 (its
    coupler translation ``sin φ_3 d − cos φ_3 z`` and the vertical slide span the translations of the
    vertical plane of ``d``) a 4-system, the three couples and a force along ``z × d``. With the couples, the
    platform constraint order is ``3 + rank {k_1, k_2, z × d}``, and
    ``det [k_1; k_2; z × d] = sin(φ_1 − φ_2)/√2``: with ``φ_1 = φ_2`` the platform has one freedom, the
    translation ``(sin φ, sin φ, −cos φ)`` (1T), along which both cranks turn by the same angle, so the
    elevations stay equal and the bar deploys from folded (:data:`DEPLOY_FOLDED`) to deployed
    (:data:`DEPLOY_DEPLOYED`); with ``φ_1 ≠ φ_2`` it locks (DOF 0).
    Unit 3's post slides, so its elevation does not enter the condition; the paper asks all three to be
    equal, which the motion keeps: the bar moves ``√2`` times as far along ``d`` as along ``x``, so unit 3's
    ``√2`` times longer cranks turn by the same angle as the others.
    """
    phis = _elevations(elevations)
    r = positive(reach, "reach")
    c = positive(crank, "crank")
    w = positive(width, "width")
    h = positive(height, "height")
    bisector = unit_vector(X + Y)
    legs: list[list[Element]] = []
    for i, (x_i, phi) in enumerate(zip((X, Y, bisector), phis, strict=True)):
        b_i = h * Z + (r * x_i if i < 2 else -r * bisector)
        c_i = c if i < 2 else math.sqrt(2.0) * c
        centre = b_i - c_i * (math.cos(phi) * x_i + math.sin(phi) * Z)
        # the crank turns by −q_i (about z × x_i): elevations from π/12 to 11π/12 (the deployment and more)
        limits = (phi - 11.0 * math.pi / 12.0, phi - math.pi / 12.0)
        unit, _ = _crank_unit(f"crank{i + 1}", centre, x_i, phi, c_i, w, actuated=i == 0, limits=limits)
        if i < 2:
            legs.append([unit, Joint.revolute(b_i, Z, name=f"crank{i + 1}.R"),
                         Joint.cylindrical(b_i, cross(Z, x_i), name=f"crank{i + 1}.C")])
        else:
            legs.append([unit, Joint.prismatic(b_i, Z, name=f"crank{i + 1}.P")])
    return Mechanism.parallel(legs, name="deployable-four-bar", leg_names=["crank1", "crank2", "crank3"])


# Fig. 5 read literally: 11 links (base, bar, 3 × (2 cranks + coupler)), 15 joints (3 × 4 R in the
# parallelograms, 2 R, 1 S), Σf = 17: CGK 6(11-1-15)+17 = -13. Legs 1, 2: 2-systems of freedoms (4
# constraints), leg 3: a 4-system (2 constraints); equal elevations: one common screw → platform
# constraints 5, redundant 5. Mobile to first order only.
@LIBRARY.add(
    "deployable-four-bar-first-order",
    description="The deployable four-bar read literally from Sec. III-B (vertical R joints on the "
                "couplers, S on the third): mobile only with equal crank elevations, and then to first "
                "order only.",
    source="STORM paper, Sec. III-B, Fig. 5 (ref. [33]), reconstructed from the text",
    tags=("paper-variant", "closed-loop", "parallel", "overconstrained", "first-order"),
    design={"radius": (0.15, 0.40), "crank": (0.10, 0.30), "width": (0.05, 0.20),
            "height": (0.25, 0.50)},
    expected=Expected(dof=1, motion_type="1R", cgk=-13, mobility=1, leg_constraints=(4, 4, 2),
                      platform_constraints=5, redundant_constraints=5, singular=(
        SingularCase("unequal-elevations", "crank 2 raised to 60° (cranks 1, 3 at 45°): the two "
                     "2-systems of legs 1 and 2 no longer meet",
                 {"elevations": (math.pi / 4, math.pi / 3, math.pi / 4)},
                     dof=0, motion_type="0", platform_constraints=6, redundant_constraints=4,
                     constraint_singular=False),
        SingularCase("unequal-third-elevation", "crank 3 raised to 60° (cranks 1, 2 at 45°): leg 3 "
                     "misses the screw common to legs 1 and 2",
                 {"elevations": (math.pi / 4, math.pi / 4, math.pi / 3)},
                     dof=0, motion_type="0", platform_constraints=6, redundant_constraints=4,
                     constraint_singular=False))))
def deployable_four_bar_first_order(*, elevations: Sequence[float] = (math.pi / 4, math.pi / 4, math.pi / 4),
                        radius: float = 0.25, crank: float = 0.20, width: float = 0.10,
                        height: float = 0.35) -> Mechanism:
    """Threefold deployable four-bar read literally from the paper's text (Sec. III-B, Fig. 5): mobile to
    first order only; :func:`deployable_four_bar` is the variant that deploys.

    Three four-bar parallelogram crank units, driven by one actuator (crank 1), carry a horizontal
    T-shaped bar (the platform) at ``height``. Crank unit ``i`` lies in a vertical plane and deploys along
    ``x_i`` = ``+x``, ``+y``, ``−x``; its coupler midpoint ``B_i`` sits on the bar at distance ``radius``
    from the vertical line ``L`` through the origin, ``B_i = L − radius · (z × x_i)``:
    ``B_1 = (0, −r)``, ``B_2 = (r, 0)``, ``B_3 = (0, r)`` (the bar ``B_1 B_3`` with the arm to ``B_2``).
    Units 1 and 2 join the bar by a vertical R joint, unit 3 by a spherical joint. ``elevations``:
    the three crank elevation angles ``φ_i`` above the horizontal (equivalently crank pivots at the heights
    ``height − crank · sin φ_i`` above the base).

    Screw geometry (the paper's argument): the coupler translates along ``t_i = sin φ_i x_i − cos φ_i z``,
    so legs 1 and 2 have 2-systems of freedoms — vertical screws in the plane through ``B_i`` normal to
    ``x_i``, the one at offset ``s`` from ``B_i`` of pitch ``−s cot φ_i``. Both planes contain ``L`` at
    ``s = radius``: the two 2-systems meet (the platform is mobile) only when ``φ_1 = φ_2``, and leg 3
    (a 4-system: the translation and the rotations about ``B_3``) contains that screw only when
    ``φ_3 = φ_1``. Equal elevations: DOF 1 (a screw about ``L`` of pitch ``−radius · cot φ``);
    unequal: DOF 0. The paper's "two 2-system and one 4-system" are read as the legs' *freedom* systems
    (its next sentence: "the two 2-system of the leg-freedoms"), i.e. leg constraint orders (4, 4, 2).

    The mobility is instantaneous (the paper's screw analysis, ref. [24]) and, with these lower pairs, of
    first order only: along the screw the loops close to first order, not to second (a crank step of
    1e-3 rad leaves a closure error of about 1e-7), so :meth:`Mechanism.follow` cannot drive the deployment
    of Fig. 6 on this reconstruction (tag ``"first-order"`` in the library).
    """
    phis = _elevations(elevations)
    r = positive(radius, "radius")
    c = positive(crank, "crank")
    w = positive(width, "width")
    h = positive(height, "height")
    deploy = (X, Y, -X)
    legs: list[list[Element]] = []
    for i, (x_i, phi) in enumerate(zip(deploy, phis, strict=True)):
        b_i = h * Z - r * cross(Z, x_i)
        centre = b_i - c * (math.cos(phi) * x_i + math.sin(phi) * Z)
        pa, _ = _crank_unit(f"crank{i + 1}", centre, x_i, phi, c, w, actuated=i == 0)
        last = (Joint.spherical(b_i, name=f"crank{i + 1}.S") if i == 2
                else Joint.revolute(b_i, Z, name=f"crank{i + 1}.R"))
        legs.append([pa, last])
    return Mechanism.parallel(legs, name="deployable-four-bar-first-order",
                              leg_names=["crank1", "crank2", "crank3"])


# ---- Sec. III-C: Exechon with a spherical-revolute wrist -------------------------------------------
# Figs. 7-8: RRPR legs: force along y through A_i and couple about z (2 each), the SPR leg: force through
# B_3 along x (1). The two RRPR systems coincide: platform constraints 3, DOF 3 (1T2R), redundant 2.
# Parallel module: 10 links, 11 joints, Σf 13 → CGK 1 (2 below its mobility 3); the S-R wrist adds 2
# links, 2 joints, 4 freedoms: CGK 5, mobility 7, end effector 6 (3T3R).
@LIBRARY.add(
    "exechon",
    description="Exechon parallel module (2 RRPR + 1 SPR legs, 1T2R) carrying a spherical-revolute "
                "wrist.",
    source="STORM paper, Sec. III-C, Figs. 7-8; Zoppi, Zlatanov & Molfino 2006 (MMT 41(11))",
    tags=("paper", "closed-loop", "hybrid", "overconstrained"),
    design={"base_half_width": (0.25, 0.60), "platform_half_width": (0.08, 0.25), "height": (0.40, 0.90),
            "third_leg_base": (0.25, 0.65), "third_leg_platform": (0.05, 0.25)},
    expected=Expected(dof=3, motion_type="1T2R", cgk=5, mobility=7, leg_constraints=(2, 2, 1),
                      platform_constraints=3, redundant_constraints=2, end_effector_dof=6,
                      end_effector_motion_type="3T3R"))
def exechon(*, wrist: bool = True, base_half_width: float = 0.40, platform_half_width: float = 0.15,
            height: float = 0.60, third_leg_base: float = 0.45,
            third_leg_platform: float = 0.15) -> Mechanism:
    """Exechon parallel module (Figs. 7-8): two RRPR legs and one SPR leg, 1T2R; with ``wrist`` a
    spherical-revolute serial chain on the platform (the hybrid of Fig. 7).

    Legs 1 and 2 start at ``A_{1,2} = (∓base_half_width, 0, 0)`` with a universal joint (R about ``x``, the
    common line ``A_1 A_2``, then R about ``y``), slide (actuated P) to ``C_{1,2} = (∓platform_half_width,
    0, height)`` and join the platform by an R about ``y``: both stay in one plane that turns about
    ``A_1 A_2``. Leg 3: S at ``B_3 = (0, third_leg_base, 0)``, actuated P to ``C_3 = (0, third_leg_platform,
    height)``, R about ``x``. Wrist: S at ``W = (0, 0, height + 0.1)``, then the spindle R about ``z``
    through ``W`` (wrist freedoms actuated; the spindle axis passes through ``W``, so the wrist has one idle
    freedom: 4 wrist freedoms add 3 to the end-effector twist system).
    """
    hb = positive(base_half_width, "base_half_width")
    hp = positive(platform_half_width, "platform_half_width")
    h = positive(height, "height")
    b3 = positive(third_leg_base, "third_leg_base")
    p3 = float(third_leg_platform)
    legs: list[list[Element]] = []
    for i, s in enumerate((-1.0, 1.0)):
        a = vec(s * hb, 0.0, 0.0)
        c = vec(s * hp, 0.0, h)
        n = f"leg{i + 1}"
        legs.append([Joint.revolute(a, X, name=f"{n}.R1"), Joint.revolute(a, Y, name=f"{n}.R2"),
                     Joint.prismatic(a, c - a, name=f"{n}.P", actuated=True),
                     Joint.revolute(c, Y, name=f"{n}.R3")])
    pb, pc = vec(0.0, b3, 0.0), vec(0.0, p3, h)
    legs.append([Joint.spherical(pb, name="leg3.S"),
                 Joint.prismatic(pb, pc - pb, name="leg3.P", actuated=True),
                 Joint.revolute(pc, X, name="leg3.R")])
    names = ["leg1", "leg2", "leg3"]
    if not wrist:
        return Mechanism.parallel(legs, name="exechon", leg_names=names)
    w = vec(0.0, 0.0, h + 0.1)
    carried = [Joint.spherical(w, name="wrist.S", actuated=True),
               Joint.revolute(w - 0.1 * Z, Z, name="wrist.spindle", actuated=True)]
    return Mechanism.hybrid(legs, carried, name="exechon", leg_names=names)


# ---- Sec. III-D: planar multi-link cable-driven chains ----------------------------------------------
# Fig. 9a, c: two parallel R: twists rank 2 (1T1R), constraints 4; serial CGK = Σf = 2 (planar too).
@LIBRARY.add(
    "cable-2r",
    description="Planar 2R multi-link cable-driven chain with four cables (Fig. 9a, c).",
    source="STORM paper, Sec. III-D, Fig. 9a, c; Mustafa & Agrawal 2012 (T-RO 28(1))",
    tags=("paper", "cable", "serial", "planar"),
    expected=Expected(dof=2, motion_type="1T1R", cgk=2, mobility=2, leg_constraints=(4,),
                      platform_constraints=4, redundant_constraints=0, space="planar", cgk_in_space=2))
def cable_2r() -> Mechanism:
    """Planar 2R chain driven by four cables (Fig. 9a, c): joints about ``z`` at ``(0, 0)`` and
    ``(0.4, 0)``, links 0.4 m and 0.3 m along ``x``. Two cables on each link, anchored on the base above
    and below it (force-closed: ``m = 4 ≥ n + 1 = 3`` cables, structure matrix of rank 2 with a positive
    null vector; Mustafa & Agrawal 2012)."""
    joints = [Joint.revolute(vec(0, 0, 0), Z, name="shoulder"),
              Joint.revolute(vec(0.4, 0, 0), Z, name="elbow")]
    cables = [Cable(vec(-0.1, 0.3, 0), vec(0.25, 0, 0), link=1, name="c1"),
              Cable(vec(-0.1, -0.3, 0), vec(0.25, 0, 0), link=1, name="c2"),
              Cable(vec(0.8, 0.35, 0), vec(0.6, 0, 0), link=2, name="c3"),
              Cable(vec(0.8, -0.35, 0), vec(0.6, 0, 0), link=2, name="c4")]
    return Mechanism.serial(joints, cables=cables, name="cable-2r")


# Fig. 9b: three parallel R, not collinear: twists rank 3 (2T1R), constraints 3 (couples x, y, force z).
@LIBRARY.add(
    "cable-3r",
    description="Planar 3R multi-link cable-driven chain with five cables (Fig. 9b).",
    source="STORM paper, Sec. III-D, Fig. 9b; Mustafa & Agrawal 2012 (T-RO 28(1))",
    tags=("paper", "cable", "serial", "planar"),
    expected=Expected(dof=3, motion_type="2T1R", cgk=3, mobility=3, leg_constraints=(3,),
                      platform_constraints=3, redundant_constraints=0, space="planar", cgk_in_space=3))
def cable_3r() -> Mechanism:
    """Planar 3R chain driven by five cables (Fig. 9b): joints about ``z`` at ``(0, 0)``, ``(0.4, 0)`` and
    ``(0.65, 0.2)`` (not on one line: a straight planar 3R is singular), last link to ``(0.85, 0.3)``.
    Five base-anchored cables (``m = 5 ≥ n + 1 = 4``), a force-closed layout."""
    j = [Joint.revolute(vec(0, 0, 0), Z, name="shoulder"), Joint.revolute(vec(0.4, 0, 0), Z, name="elbow"),
         Joint.revolute(vec(0.65, 0.2, 0), Z, name="wrist")]
    cables = [Cable(vec(0.1, 0.35, 0), vec(0.25, 0, 0), link=1, name="c1"),
              Cable(vec(0.1, -0.35, 0), vec(0.25, 0, 0), link=1, name="c2"),
              Cable(vec(0.35, 0.5, 0), vec(0.55, 0.12, 0), link=2, name="c3"),
              Cable(vec(1.1, 0.6, 0), vec(0.8, 0.275, 0), link=3, name="c4"),
              Cable(vec(1.0, -0.2, 0), vec(0.8, 0.275, 0), link=3, name="c5")]
    return Mechanism.serial(j, cables=cables, name="cable-3r")
