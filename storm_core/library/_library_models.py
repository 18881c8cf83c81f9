"""Builders of the registered mechanisms (see :mod:`storm_core.library._library` for the registry and the
literature values). Every builder returns a :class:`Mechanism` whose reference configuration
``q = 0`` closes exactly (the geometry is computed in closed form, not solved for); lengths are
in metres, angles in radians; joint names say where a joint sits (``"leg1.P"``, ``"shoulder"``).

World frame: ``z`` up. Legs of symmetric parallel mechanisms sit at the angles
``θ_i = 2π i / 3`` (``i = 0, 1, 2``) around the ``z`` axis unless said otherwise.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from storm_core._validate import FloatArray
from storm_core.mechanism._joint import Joint
from storm_core.mechanism._mechanism import Mechanism
from storm_core.mechanism._parts import Cable, Element, SubLoop

X = np.array([1.0, 0.0, 0.0])
Y = np.array([0.0, 1.0, 0.0])
Z = np.array([0.0, 0.0, 1.0])


# ---- small geometry helpers -------------------------------------------------------------------
def _unit(v: FloatArray) -> FloatArray:
    out: FloatArray = v / np.linalg.norm(v)
    return out


def _vec(*xs: float) -> FloatArray:
    return np.array(xs, dtype=float)


def _radial(t: float) -> FloatArray:
    return _vec(math.cos(t), math.sin(t), 0.0)


def _tangent(t: float) -> FloatArray:
    return _vec(-math.sin(t), math.cos(t), 0.0)


def _rotation(axis: FloatArray, angle: float) -> FloatArray:
    """Rotation matrix about the unit ``axis`` by ``angle`` (Rodrigues)."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    out: FloatArray = np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)
    return out


def _positive(value: float, name: str) -> float:
    v = float(value)
    if not math.isfinite(v) or v <= 0.0:
        raise ValueError(f"{name}: must be a positive length in metres, got {value!r}")
    return v


def _circle_point(a: FloatArray, ra: float, b: FloatArray, rb: float, left: bool, what: str) -> FloatArray:
    """The point of the plane ``z = a_z`` at distance ``ra`` from ``a`` and ``rb`` from ``b`` (``a_z = b_z``),
    on the left of ``a → b`` (or the right). Tangent circles give their single common point."""
    d = b - a
    dist = float(np.linalg.norm(d))
    if dist == 0.0 or dist > ra + rb + 1e-12 or dist < abs(ra - rb) - 1e-12:
        raise ValueError(f"{what}: links cannot close (distance {dist:.4g}, lengths {ra:.4g}, {rb:.4g} m)")
    e = d / dist
    along = (ra * ra - rb * rb + dist * dist) / (2.0 * dist)
    h = math.sqrt(max(ra * ra - along * along, 0.0))
    side = np.cross(Z, e)
    out: FloatArray = a + along * e + (h if left else -h) * side
    return out


# ---- Sec. III-A: planar four-bar ----------------------------------------------------------------
def four_bar(*, ground: float = 0.40, crank: float = 0.12, coupler: float = 0.35, rocker: float = 0.28,
             crank_angle: float = 1.0) -> Mechanism:
    """Planar four-bar (Fig. 4): pivots ``A = 0`` and ``D = (ground, 0, 0)``, crank ``AB`` at ``crank_angle``
    from ``AD``, coupler ``BC``, rocker ``CD``; all axes along ``z``, ``C`` on the upper assembly branch.
    Analysed as two 2R legs to the coupler (``platform_link=2``); the crank ``A`` is actuated.

    Default lengths are a Grashof crank-rocker (0.12 + 0.40 < 0.35 + 0.28). With
    ``crank + ground = coupler + rocker`` (a change-point linkage) and ``crank_angle = π`` all four
    joints lie on one line: the flat configuration where the DOF rises from 1 to 2.
    """
    g, a, b, c = (_positive(v, n) for v, n in ((ground, "ground"), (crank, "crank"), (coupler, "coupler"),
                                                (rocker, "rocker")))
    pa = _vec(0.0, 0.0, 0.0)
    pd = _vec(g, 0.0, 0.0)
    pb = a * _radial(float(crank_angle))
    pc = _circle_point(pb, b, pd, c, left=True, what="four-bar")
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
    axis = np.cross(Z, deploy)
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
    r = _positive(reach, "reach")
    c = _positive(crank, "crank")
    w = _positive(width, "width")
    h = _positive(height, "height")
    bisector = _unit(X + Y)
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
                         Joint.cylindrical(b_i, np.cross(Z, x_i), name=f"crank{i + 1}.C")])
        else:
            legs.append([unit, Joint.prismatic(Z, point=b_i, name=f"crank{i + 1}.P")])
    return Mechanism.parallel(legs, name="deployable-four-bar", leg_names=["crank1", "crank2", "crank3"])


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
    r = _positive(radius, "radius")
    c = _positive(crank, "crank")
    w = _positive(width, "width")
    h = _positive(height, "height")
    deploy = (X, Y, -X)
    legs: list[list[Element]] = []
    for i, (x_i, phi) in enumerate(zip(deploy, phis, strict=True)):
        b_i = h * Z - r * np.cross(Z, x_i)
        centre = b_i - c * (math.cos(phi) * x_i + math.sin(phi) * Z)
        pa, _ = _crank_unit(f"crank{i + 1}", centre, x_i, phi, c, w, actuated=i == 0)
        last = (Joint.spherical(b_i, name=f"crank{i + 1}.S") if i == 2
                else Joint.revolute(b_i, Z, name=f"crank{i + 1}.R"))
        legs.append([pa, last])
    return Mechanism.parallel(legs, name="deployable-four-bar-first-order",
                              leg_names=["crank1", "crank2", "crank3"])


# ---- Sec. III-C: Exechon with a spherical-revolute wrist -------------------------------------------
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
    hb = _positive(base_half_width, "base_half_width")
    hp = _positive(platform_half_width, "platform_half_width")
    h = _positive(height, "height")
    b3 = _positive(third_leg_base, "third_leg_base")
    p3 = float(third_leg_platform)
    legs: list[list[Element]] = []
    for i, s in enumerate((-1.0, 1.0)):
        a = _vec(s * hb, 0.0, 0.0)
        c = _vec(s * hp, 0.0, h)
        n = f"leg{i + 1}"
        legs.append([Joint.revolute(a, X, name=f"{n}.R1"), Joint.revolute(a, Y, name=f"{n}.R2"),
                     Joint.prismatic(c - a, point=a, name=f"{n}.P", actuated=True),
                     Joint.revolute(c, Y, name=f"{n}.R3")])
    pb, pc = _vec(0.0, b3, 0.0), _vec(0.0, p3, h)
    legs.append([Joint.spherical(pb, name="leg3.S"),
                 Joint.prismatic(pc - pb, point=pb, name="leg3.P", actuated=True),
                 Joint.revolute(pc, X, name="leg3.R")])
    names = ["leg1", "leg2", "leg3"]
    if not wrist:
        return Mechanism.parallel(legs, name="exechon", leg_names=names)
    w = _vec(0.0, 0.0, h + 0.1)
    carried = [Joint.spherical(w, name="wrist.S", actuated=True),
               Joint.revolute(w - 0.1 * Z, Z, name="wrist.spindle", actuated=True)]
    return Mechanism.hybrid(legs, carried, name="exechon", leg_names=names)


# ---- Sec. III-D: planar multi-link cable-driven chains ----------------------------------------------
def cable_2r() -> Mechanism:
    """Planar 2R chain driven by four cables (Fig. 9a, c): joints about ``z`` at ``(0, 0)`` and
    ``(0.4, 0)``, links 0.4 m and 0.3 m along ``x``. Two cables on each link, anchored on the base above
    and below it (force-closed: ``m = 4 ≥ n + 1 = 3`` cables, structure matrix of rank 2 with a positive
    null vector; Mustafa & Agrawal 2012)."""
    joints = [Joint.revolute(_vec(0, 0, 0), Z, name="shoulder"),
              Joint.revolute(_vec(0.4, 0, 0), Z, name="elbow")]
    cables = [Cable(_vec(-0.1, 0.3, 0), _vec(0.25, 0, 0), link=1, name="c1"),
              Cable(_vec(-0.1, -0.3, 0), _vec(0.25, 0, 0), link=1, name="c2"),
              Cable(_vec(0.8, 0.35, 0), _vec(0.6, 0, 0), link=2, name="c3"),
              Cable(_vec(0.8, -0.35, 0), _vec(0.6, 0, 0), link=2, name="c4")]
    return Mechanism.serial(joints, cables=cables, name="cable-2r")


def cable_3r() -> Mechanism:
    """Planar 3R chain driven by five cables (Fig. 9b): joints about ``z`` at ``(0, 0)``, ``(0.4, 0)`` and
    ``(0.65, 0.2)`` (not on one line: a straight planar 3R is singular), last link to ``(0.85, 0.3)``.
    Five base-anchored cables (``m = 5 ≥ n + 1 = 4``), a force-closed layout."""
    j = [Joint.revolute(_vec(0, 0, 0), Z, name="shoulder"), Joint.revolute(_vec(0.4, 0, 0), Z, name="elbow"),
         Joint.revolute(_vec(0.65, 0.2, 0), Z, name="wrist")]
    cables = [Cable(_vec(0.1, 0.35, 0), _vec(0.25, 0, 0), link=1, name="c1"),
              Cable(_vec(0.1, -0.35, 0), _vec(0.25, 0, 0), link=1, name="c2"),
              Cable(_vec(0.35, 0.5, 0), _vec(0.55, 0.12, 0), link=2, name="c3"),
              Cable(_vec(1.1, 0.6, 0), _vec(0.8, 0.275, 0), link=3, name="c4"),
              Cable(_vec(1.0, -0.2, 0), _vec(0.8, 0.275, 0), link=3, name="c5")]
    return Mechanism.serial(j, cables=cables, name="cable-3r")


# ---- textbook parallel mechanisms ----------------------------------------------------------------
_THETA = (0.0, 2.0 * math.pi / 3.0, 4.0 * math.pi / 3.0)


def three_rps(*, base_radius: float = 0.30, platform_radius: float = 0.15, height: float = 0.40) -> Mechanism:
    """3-RPS (Hunt 1983): R at ``b_i`` (base circle) tangent to the circle, actuated P along the leg, S at
    ``p_i`` on the platform circle at ``height``, all legs in their radial planes (platform centred)."""
    rb, rp = _positive(base_radius, "base_radius"), _positive(platform_radius, "platform_radius")
    h = _positive(height, "height")
    legs: list[list[Element]] = []
    for i, t in enumerate(_THETA):
        b, p = rb * _radial(t), rp * _radial(t) + h * Z
        n = f"leg{i + 1}"
        legs.append([Joint.revolute(b, _tangent(t), name=f"{n}.R"),
                     Joint.prismatic(p - b, point=b, name=f"{n}.P", actuated=True),
                     Joint.spherical(p, name=f"{n}.S")])
    return Mechanism.parallel(legs, name="3-rps")


def three_prs(*, base_radius: float = 0.30, platform_radius: float = 0.15, slider_height: float = 0.10,
              height: float = 0.45) -> Mechanism:
    """3-PRS: actuated vertical P at ``b_i``, R tangent to the base circle at ``b_i + slider_height · z``,
    S at ``p_i`` on the platform circle at ``height`` (Carretero et al. 2000; Tsai 1999)."""
    rb, rp = _positive(base_radius, "base_radius"), _positive(platform_radius, "platform_radius")
    s, h = _positive(slider_height, "slider_height"), _positive(height, "height")
    legs: list[list[Element]] = []
    for i, t in enumerate(_THETA):
        b = rb * _radial(t)
        n = f"leg{i + 1}"
        legs.append([Joint.prismatic(Z, point=b, name=f"{n}.P", actuated=True),
                     Joint.revolute(b + s * Z, _tangent(t), name=f"{n}.R"),
                     Joint.spherical(rp * _radial(t) + h * Z, name=f"{n}.S")])
    return Mechanism.parallel(legs, name="3-prs")


def three_upu(*, base_radius: float = 0.30, platform_radius: float = 0.15, height: float = 0.40) -> Mechanism:
    """Tsai's 3-UPU translational platform (Tsai 1996; Tsai & Joshi 2000).

    Leg ``i``: U at ``b_i`` (first axis ``a_i`` tangent to the base circle, second ``c_i = a_i × d_i``
    normal to the leg direction ``d_i``), actuated P along ``d_i``, U at ``p_i`` with the same two axes in
    reverse order (intermediate axes parallel, outer axes parallel: Tsai's condition for pure translation).
    The constraint of leg ``i`` is a couple along ``a_i × c_i``. With ``platform_radius == base_radius``
    the legs are parallel (vertical), the three couples coincide and the platform gains two rotations: the
    constraint singularity of Zlatanov, Bonev & Gosselin 2002 (DOF 5 instead of 3).
    """
    rb, rp = _positive(base_radius, "base_radius"), _positive(platform_radius, "platform_radius")
    h = _positive(height, "height")
    legs: list[list[Element]] = []
    for i, t in enumerate(_THETA):
        b, p = rb * _radial(t), rp * _radial(t) + h * Z
        d = _unit(p - b)
        a = _tangent(t)
        c = _unit(np.cross(a, d))
        n = f"leg{i + 1}"
        legs.append([Joint.universal(b, a, c, name=f"{n}.U1"),
                     Joint.prismatic(d, point=b, name=f"{n}.P", actuated=True),
                     Joint.universal(p, c, a, name=f"{n}.U2")])
    return Mechanism.parallel(legs, name="3-upu")


def delta(*, base_radius: float = 0.20, platform_radius: float = 0.05, upper_arm: float = 0.25,
          forearm: float = 0.50, rod_spacing: float = 0.06, arm_angle: float = math.pi / 6) -> Mechanism:
    """Clavel's Delta (Clavel 1988) with its parallelograms as R-R sub-loops.

    Leg ``i``: actuated R at ``A_i = base_radius · r_i`` about the tangent ``u_i``; the upper arm points
    outwards, ``arm_angle`` below the horizontal, to the elbow ``E_i``; R about ``u_i`` at ``E_i``; the
    parallelogram of two rods (length ``forearm``, ``rod_spacing`` apart along ``u_i``) with its four R
    axes normal to its plane; R about ``u_i`` at ``F_i = P + platform_radius · r_i`` on the platform,
    whose centre ``P = (0, 0, −h)`` is placed so that ``|F_i − E_i| = forearm``.
    """
    rb, rp = _positive(base_radius, "base_radius"), _positive(platform_radius, "platform_radius")
    la, lb = _positive(upper_arm, "upper_arm"), _positive(forearm, "forearm")
    c = _positive(rod_spacing, "rod_spacing")
    alpha = float(arm_angle)
    reach = rb - rp + la * math.cos(alpha)
    if reach >= lb:
        raise ValueError(f"forearm: {lb:.4g} m is too short to reach the platform (needs > {reach:.4g} m)")
    h = la * math.sin(alpha) + math.sqrt(lb * lb - reach * reach)
    legs: list[list[Element]] = []
    for i, t in enumerate(_THETA):
        r, u = _radial(t), _tangent(t)
        a = rb * r
        e = a + la * (math.cos(alpha) * r - math.sin(alpha) * Z)
        f = rp * r - h * Z
        w = _unit(f - e)
        nrm = _unit(np.cross(u, w))
        n = f"leg{i + 1}"
        pa = SubLoop.of([Joint.revolute(e - 0.5 * c * u, nrm, name=f"{n}.Pa.E1"),
                         Joint.revolute(f - 0.5 * c * u, nrm, name=f"{n}.Pa.F1")],
                        [Joint.revolute(e + 0.5 * c * u, nrm, name=f"{n}.Pa.E2"),
                         Joint.revolute(f + 0.5 * c * u, nrm, name=f"{n}.Pa.F2")], name="Pa")
        legs.append([Joint.revolute(a, u, name=f"{n}.hip", actuated=True),
                     Joint.revolute(e, u, name=f"{n}.elbow"), pa, Joint.revolute(f, u, name=f"{n}.wrist")])
    return Mechanism.parallel(legs, name="delta")


def spherical_3rrr(*, tilt: float = 0.3, radius: float = 0.20, centre_height: float = 0.25) -> Mechanism:
    """Spherical 3-RRR (Gosselin & Angeles 1989) in the orthogonal design of the Agile Eye (Gosselin &
    Hamel 1994): all nine axes through the centre ``O = (0, 0, centre_height)``, arcs of 90° between
    consecutive axes of a leg.

    Base axes ``u_i = R_0 e_i`` (``R_0`` turns ``(1, 1, 1)/√3`` to ``−z``, so the three motors point down
    and out symmetrically); platform axes ``w_i = R_p R_0 e_{i+1}`` with the platform turned by ``tilt``
    about ``R_0 (1, −1, 0)/√2`` (away from the home pose, where ``w_i`` would lie on the base axes);
    middle axes ``v_i ∥ u_i × w_i`` (90° from both). Joint points on the axes: ``O + radius · u_i``,
    ``O + radius · v_i``, ``O − 0.6 radius · w_i``.
    """
    rho = _positive(radius, "radius")
    o = float(centre_height) * Z
    a = _unit(_vec(1.0, 1.0, 1.0))
    r0 = _rotation(_unit(np.cross(a, -Z)), math.acos(float(a @ -Z)))
    rp = _rotation(r0 @ _unit(_vec(1.0, -1.0, 0.0)), float(tilt))
    legs: list[list[Element]] = []
    for i in range(3):
        u = r0 @ np.eye(3)[i]
        w = rp @ r0 @ np.eye(3)[(i + 1) % 3]
        cross = np.cross(u, w)
        if np.linalg.norm(cross) < 1e-6:
            raise ValueError(f"tilt: {tilt!r} puts platform axis {i + 1} on a base axis (serial singularity)")
        v = _unit(cross)
        n = f"leg{i + 1}"
        legs.append([Joint.revolute(o + rho * u, u, name=f"{n}.base", actuated=True),
                     Joint.revolute(o + rho * v, v, name=f"{n}.middle"),
                     Joint.revolute(o - 0.6 * rho * w, w, name=f"{n}.platform")])
    return Mechanism.parallel(legs, name="3-rrr-spherical")


def planar_3rrr(*, base_radius: float = 0.40, platform_radius: float = 0.10, proximal: float = 0.25,
                distal: float = 0.25, platform_angle: float = 0.1) -> Mechanism:
    """Planar 3-RRR (Gosselin & Angeles 1988): actuated R at ``b_i`` (base circle, angles 90° + 120° i), R at
    the elbow, R at ``p_i`` on the platform (circle ``platform_radius`` about ``(0.02, −0.01)``, turned by
    ``platform_angle``); all axes along ``z``, elbows on the left of ``b_i → p_i``."""
    rb, rp = _positive(base_radius, "base_radius"), _positive(platform_radius, "platform_radius")
    l1, l2 = _positive(proximal, "proximal"), _positive(distal, "distal")
    centre = _vec(0.02, -0.01, 0.0)
    legs: list[list[Element]] = []
    for i in range(3):
        t = math.pi / 2 + 2 * math.pi * i / 3
        b = rb * _radial(t)
        p = centre + rp * _radial(t + float(platform_angle))
        e = _circle_point(b, l1, p, l2, left=True, what=f"3-RRR leg {i + 1}")
        n = f"leg{i + 1}"
        legs.append([Joint.revolute(b, Z, name=f"{n}.base", actuated=True),
                     Joint.revolute(e, Z, name=f"{n}.elbow"), Joint.revolute(p, Z, name=f"{n}.platform")])
    return Mechanism.parallel(legs, name="3-rrr-planar")


def bennett(*, a: Sequence[float] = (0.20, 0.0, 0.10), b: Sequence[float] = (0.05, 0.25, -0.10)) -> Mechanism:
    """Bennett linkage (Bennett 1903) as a skew isogram ``ABCD``: ``C``, ``D`` are ``A``, ``B`` turned by π
    about ``z`` (so ``AB = CD`` and ``BC = DA``); the joint axis at each vertex is normal to its two
    sides (``z_A ∥ AB × AD``, ...), so the sides are the common normals of consecutive axes.
    Loop ``A, B, C, D``; the base is link ``DA``, the analysed link ``BC`` (``platform_link=2``)."""
    pa, pb = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    half = np.diag([-1.0, -1.0, 1.0])
    pc, pd = half @ pa, half @ pb
    pts = [pa, pb, pc, pd]
    joints = []
    for k, name in enumerate(("A", "B", "C", "D")):
        p, nxt, prv = pts[k], pts[(k + 1) % 4], pts[(k - 1) % 4]
        axis = np.cross(nxt - p, prv - p)
        if np.linalg.norm(axis) < 1e-9:
            raise ValueError(f"a, b: the isogram is flat at {name} (a planar linkage, not a Bennett linkage)")
        joints.append(Joint.revolute(p, _unit(axis), name=name, actuated=k == 0))
    return Mechanism.loop(joints, platform_link=2, name="bennett")


def sarrus(*, height: float = 0.30, offset: float = 0.15, knee: float = 0.10) -> Mechanism:
    """Sarrus linkage (Sarrus 1853): two hinged chains of three parallel R joints from the base
    (``z = 0``) to the top plate (``z = height``); chain 1 has its axes along ``x`` in the plane ``x = 0``
    (knee bulging to ``−y``), chain 2 along ``y`` in the plane ``y = 0`` (knee to ``+x``). The top plate
    translates along ``z``."""
    h, o, k = _positive(height, "height"), _positive(offset, "offset"), _positive(knee, "knee")
    leg1: list[Element] = [Joint.revolute(_vec(0, -o, 0), X, name="leg1.base", actuated=True),
                           Joint.revolute(_vec(0, -o - k, h / 2), X, name="leg1.knee"),
                           Joint.revolute(_vec(0, -o, h), X, name="leg1.top")]
    leg2: list[Element] = [Joint.revolute(_vec(o, 0, 0), Y, name="leg2.base"),
                           Joint.revolute(_vec(o + k, 0, h / 2), Y, name="leg2.knee"),
                           Joint.revolute(_vec(o, 0, h), Y, name="leg2.top")]
    return Mechanism.parallel([leg1, leg2], name="sarrus")


def gough_stewart(*, base_radius: float = 0.50, platform_radius: float = 0.30,
                  height: float = 0.50) -> Mechanism:
    """Gough-Stewart platform, 6-UPS (Merlet 2006): base joints at angles −15°, 15°, 105°, 135°, 225°, 255°,
    platform joints at −45°, 45°, 75°, 165°, 195°, 285° (each leg from base point k to platform point k);
    U axes both normal to the leg, actuated P along it, S on the platform."""
    rb, rp = _positive(base_radius, "base_radius"), _positive(platform_radius, "platform_radius")
    h = _positive(height, "height")
    base_deg = (-15, 15, 105, 135, 225, 255)
    plat_deg = (-45, 45, 75, 165, 195, 285)
    legs: list[list[Element]] = []
    for k, (bd, pd) in enumerate(zip(base_deg, plat_deg, strict=True)):
        b = rb * _radial(math.radians(bd))
        p = rp * _radial(math.radians(pd)) + h * Z
        d = _unit(p - b)
        a1 = _unit(np.cross(Z, d))
        a2 = _unit(np.cross(d, a1))
        n = f"leg{k + 1}"
        legs.append([Joint.universal(b, a1, a2, name=f"{n}.U"),
                     Joint.prismatic(d, point=b, name=f"{n}.P", actuated=True),
                     Joint.spherical(p, name=f"{n}.S")])
    return Mechanism.parallel(legs, name="gough-stewart")


def arm_6r(*, shoulder_height: float = 0.66, upper_arm: float = 0.432, forearm: float = 0.432) -> Mechanism:
    """Anthropomorphic 6R arm with a spherical wrist (PUMA-like; Siciliano et al. 2009, Sec. 2.9.7), in a
    non-singular reference pose: upper arm up, forearm along ``x``, wrist pitched so that the flange axis
    points down. Waist about ``z``; shoulder and elbow about ``y``; wrist roll ``x``, pitch ``y``, flange
    ``−z``, all three through the wrist centre ``W = (forearm, 0, shoulder_height + upper_arm)``."""
    d1, a2, d4 = (_positive(v, n) for v, n in ((shoulder_height, "shoulder_height"), (upper_arm, "upper_arm"),
                                               (forearm, "forearm")))
    w = _vec(d4, 0.0, d1 + a2)
    joints = [Joint.revolute(_vec(0, 0, 0), Z, name="waist", actuated=True),
              Joint.revolute(_vec(0, 0, d1), Y, name="shoulder", actuated=True),
              Joint.revolute(_vec(0, 0, d1 + a2), Y, name="elbow", actuated=True),
              Joint.revolute(w, X, name="wrist_roll", actuated=True),
              Joint.revolute(w, Y, name="wrist_pitch", actuated=True),
              Joint.revolute(w, -Z, name="flange", actuated=True)]
    return Mechanism.serial(joints, name="6r-arm")
