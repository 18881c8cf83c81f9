"""Textbook parallel and serial mechanisms (Hunt, Tsai, Clavel, Gosselin, Bennett, Sarrus, Gough-Stewart,
a 6R arm), each a literature check of the analysis.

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

import numpy as np

from storm_core.library._library import LIBRARY, Expected, SingularCase
from storm_core.library._shapes import (
    X,
    Y,
    Z,
    circle_point,
    cross,
    positive,
    radial,
    rotation,
    tangent,
    unit_vector,
    vec,
)
from storm_core.mechanism._joint import Joint
from storm_core.mechanism._mechanism import Mechanism
from storm_core.mechanism._parts import Element, SubLoop

# ---- textbook parallel mechanisms ----------------------------------------------------------------
_THETA = (0.0, 2.0 * math.pi / 3.0, 4.0 * math.pi / 3.0)


# RPS leg: 5 freedoms, 1 constraint (force through S parallel to R); 3 of them: 1T2R. 8 links, 9 joints,
# Σf 15 → CGK 3.
@LIBRARY.add(
    "3-rps",
    description="3-RPS in-parallel platform: translation along z and two rotations (1T2R).",
    source="Hunt 1983 (J. Mech. Trans. Autom. Des. 105(4))",
    tags=("textbook", "closed-loop", "parallel"),
    design={"base_radius": (0.15, 0.50), "platform_radius": (0.05, 0.30), "height": (0.20, 0.80)},
    expected=Expected(dof=3, motion_type="1T2R", cgk=3, mobility=3, leg_constraints=(1, 1, 1),
                      platform_constraints=3, redundant_constraints=0))
def three_rps(*, base_radius: float = 0.30, platform_radius: float = 0.15, height: float = 0.40) -> Mechanism:
    """3-RPS (Hunt 1983): R at ``b_i`` (base circle) tangent to the circle, actuated P along the leg, S at
    ``p_i`` on the platform circle at ``height``, all legs in their radial planes (platform centred)."""
    rb, rp = positive(base_radius, "base_radius"), positive(platform_radius, "platform_radius")
    h = positive(height, "height")
    legs: list[list[Element]] = []
    for i, t in enumerate(_THETA):
        b, p = rb * radial(t), rp * radial(t) + h * Z
        n = f"leg{i + 1}"
        legs.append([Joint.revolute(b, tangent(t), name=f"{n}.R"),
                     Joint.prismatic(b, p - b, name=f"{n}.P", actuated=True),
                     Joint.spherical(p, name=f"{n}.S")])
    return Mechanism.parallel(legs, name="3-rps")


@LIBRARY.add(
    "3-prs",
    description="3-PRS platform with vertical actuated slides (1T2R).",
    source="Carretero, Podhorodeski, Nahon & Gosselin 2000 (J. Mech. Des. 122(1)); Tsai 1999",
    tags=("textbook", "closed-loop", "parallel"),
    design={"base_radius": (0.15, 0.50), "platform_radius": (0.05, 0.30), "slider_height": (0.02, 0.30),
            "height": (0.25, 0.80)},
    expected=Expected(dof=3, motion_type="1T2R", cgk=3, mobility=3, leg_constraints=(1, 1, 1),
                      platform_constraints=3, redundant_constraints=0))
def three_prs(*, base_radius: float = 0.30, platform_radius: float = 0.15, slider_height: float = 0.10,
              height: float = 0.45) -> Mechanism:
    """3-PRS: actuated vertical P at ``b_i``, R tangent to the base circle at ``b_i + slider_height · z``,
    S at ``p_i`` on the platform circle at ``height`` (Carretero et al. 2000; Tsai 1999)."""
    rb, rp = positive(base_radius, "base_radius"), positive(platform_radius, "platform_radius")
    s, h = positive(slider_height, "slider_height"), positive(height, "height")
    legs: list[list[Element]] = []
    for i, t in enumerate(_THETA):
        b = rb * radial(t)
        n = f"leg{i + 1}"
        legs.append([Joint.prismatic(b, Z, name=f"{n}.P", actuated=True),
                     Joint.revolute(b + s * Z, tangent(t), name=f"{n}.R"),
                     Joint.spherical(rp * radial(t) + h * Z, name=f"{n}.S")])
    return Mechanism.parallel(legs, name="3-prs")


# UPU leg: 5 freedoms, a constraint couple; three independent couples → 3T. CGK 3. Equal radii: the three
# couples are all vertical → 1 platform constraint, DOF 5 (3T2R), redundant 2.
@LIBRARY.add(
    "3-upu",
    description="Tsai's 3-UPU translational parallel manipulator (3T); equal radii: constraint singular.",
    source="Tsai 1996; Tsai & Joshi 2000 (J. Mech. Des. 122(4)); Zlatanov, Bonev & Gosselin 2002 (ICRA)",
    tags=("textbook", "closed-loop", "parallel"),
    design={"base_radius": (0.15, 0.50), "platform_radius": (0.05, 0.35), "height": (0.20, 0.80)},
    expected=Expected(dof=3, motion_type="3T", cgk=3, mobility=3, leg_constraints=(1, 1, 1),
                      platform_constraints=3, redundant_constraints=0, singular=(
        SingularCase("equal-radii", "platform radius = base radius: parallel vertical legs, the three "
                     "constraint couples coincide", {"platform_radius": 0.30}, dof=5, motion_type="3T2R",
                     platform_constraints=1, redundant_constraints=2, constraint_singular=True),)))
def three_upu(*, base_radius: float = 0.30, platform_radius: float = 0.15, height: float = 0.40) -> Mechanism:
    """Tsai's 3-UPU translational platform (Tsai 1996; Tsai & Joshi 2000).

    Leg ``i``: U at ``b_i`` (first axis ``a_i`` tangent to the base circle, second ``c_i = a_i × d_i``
    normal to the leg direction ``d_i``), actuated P along ``d_i``, U at ``p_i`` with the same two axes in
    reverse order (intermediate axes parallel, outer axes parallel: Tsai's condition for pure translation).
    The constraint of leg ``i`` is a couple along ``a_i × c_i``. With ``platform_radius == base_radius``
    the legs are parallel (vertical), the three couples coincide and the platform gains two rotations: the
    constraint singularity of Zlatanov, Bonev & Gosselin 2002 (DOF 5 instead of 3).
    """
    rb, rp = positive(base_radius, "base_radius"), positive(platform_radius, "platform_radius")
    h = positive(height, "height")
    legs: list[list[Element]] = []
    for i, t in enumerate(_THETA):
        b, p = rb * radial(t), rp * radial(t) + h * Z
        d = unit_vector(p - b)
        a = tangent(t)
        c = unit_vector(cross(a, d))
        n = f"leg{i + 1}"
        legs.append([Joint.universal(b, a, c, name=f"{n}.U1"),
                     Joint.prismatic(b, d, name=f"{n}.P", actuated=True),
                     Joint.universal(p, c, a, name=f"{n}.U2")])
    return Mechanism.parallel(legs, name="3-upu")


# Delta leg R-R-Pa-R: 4 twists (rotation about u_i, two translations, the Pa translation), 2 constraint
# couples normal to u_i; three legs → 3 couples, 3T, redundant 3. 17 links, 21 R → CGK 6(17-1-21)+21 = -9.
@LIBRARY.add(
    "delta",
    description="Clavel's Delta robot with its parallelograms as four-R sub-loops (3T).",
    source="Clavel 1988 (Proc. 18th ISIR)",
    tags=("textbook", "closed-loop", "parallel", "overconstrained"),
    design={"base_radius": (0.10, 0.30), "platform_radius": (0.02, 0.10), "upper_arm": (0.15, 0.35),
            "forearm": (0.35, 0.70), "rod_spacing": (0.03, 0.10), "arm_angle": (0.0, 1.0, "rad")},
    expected=Expected(dof=3, motion_type="3T", cgk=-9, mobility=3, leg_constraints=(2, 2, 2),
                      platform_constraints=3, redundant_constraints=3))
def delta(*, base_radius: float = 0.20, platform_radius: float = 0.05, upper_arm: float = 0.25,
          forearm: float = 0.50, rod_spacing: float = 0.06, arm_angle: float = math.pi / 6) -> Mechanism:
    """Clavel's Delta (Clavel 1988) with its parallelograms as R-R sub-loops.

    Leg ``i``: actuated R at ``A_i = base_radius · r_i`` about the tangent ``u_i``; the upper arm points
    outwards, ``arm_angle`` below the horizontal, to the elbow ``E_i``; R about ``u_i`` at ``E_i``; the
    parallelogram of two rods (length ``forearm``, ``rod_spacing`` apart along ``u_i``) with its four R
    axes normal to its plane; R about ``u_i`` at ``F_i = P + platform_radius · r_i`` on the platform,
    whose centre ``P = (0, 0, −h)`` is placed so that ``|F_i − E_i| = forearm``.
    """
    rb, rp = positive(base_radius, "base_radius"), positive(platform_radius, "platform_radius")
    la, lb = positive(upper_arm, "upper_arm"), positive(forearm, "forearm")
    c = positive(rod_spacing, "rod_spacing")
    alpha = float(arm_angle)
    reach = rb - rp + la * math.cos(alpha)
    if reach >= lb:
        raise ValueError(f"forearm: {lb:.4g} m is too short to reach the platform (needs > {reach:.4g} m)")
    h = la * math.sin(alpha) + math.sqrt(lb * lb - reach * reach)
    legs: list[list[Element]] = []
    for i, t in enumerate(_THETA):
        r, u = radial(t), tangent(t)
        a = rb * r
        e = a + la * (math.cos(alpha) * r - math.sin(alpha) * Z)
        f = rp * r - h * Z
        w = unit_vector(f - e)
        nrm = unit_vector(cross(u, w))
        n = f"leg{i + 1}"
        pa = SubLoop.of([Joint.revolute(e - 0.5 * c * u, nrm, name=f"{n}.Pa.E1"),
                         Joint.revolute(f - 0.5 * c * u, nrm, name=f"{n}.Pa.F1")],
                        [Joint.revolute(e + 0.5 * c * u, nrm, name=f"{n}.Pa.E2"),
                         Joint.revolute(f + 0.5 * c * u, nrm, name=f"{n}.Pa.F2")], name="Pa")
        legs.append([Joint.revolute(a, u, name=f"{n}.hip", actuated=True),
                     Joint.revolute(e, u, name=f"{n}.elbow"), pa, Joint.revolute(f, u, name=f"{n}.wrist")])
    return Mechanism.parallel(legs, name="delta")


# Each RRR leg with concurrent axes: 3 forces through O; all legs the same → 3R, redundant 6.
# CGK 6(8-1-9)+9 = -3 (spherical λ = 3: 3).
@LIBRARY.add(
    "3-rrr-spherical",
    description="Spherical 3-RRR (Agile Eye design): three rotations about the common centre.",
    source="Gosselin & Angeles 1989 (J. Mech. Trans. Autom. Des. 111(2)); Gosselin & Hamel 1994 (ICRA)",
    tags=("textbook", "closed-loop", "parallel", "spherical", "overconstrained"),
    design={"tilt": (0.0, 0.6, "rad"), "radius": (0.10, 0.30), "centre_height": (0.15, 0.40)},
    expected=Expected(dof=3, motion_type="3R", cgk=-3, mobility=3, leg_constraints=(3, 3, 3),
                      platform_constraints=3, redundant_constraints=6, space="spherical", cgk_in_space=3))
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
    rho = positive(radius, "radius")
    o = float(centre_height) * Z
    a = unit_vector(vec(1.0, 1.0, 1.0))
    r0 = rotation(unit_vector(cross(a, -Z)), math.acos(float(a @ -Z)))
    rp = rotation(r0 @ unit_vector(vec(1.0, -1.0, 0.0)), float(tilt))
    legs: list[list[Element]] = []
    for i in range(3):
        u = r0 @ np.eye(3)[i]
        w = rp @ r0 @ np.eye(3)[(i + 1) % 3]
        normal = cross(u, w)
        if np.linalg.norm(normal) < 1e-6:
            raise ValueError(f"tilt: {tilt!r} puts platform axis {i + 1} on a base axis (serial singularity)")
        v = unit_vector(normal)
        n = f"leg{i + 1}"
        legs.append([Joint.revolute(o + rho * u, u, name=f"{n}.base", actuated=True),
                     Joint.revolute(o + rho * v, v, name=f"{n}.middle"),
                     Joint.revolute(o - 0.6 * rho * w, w, name=f"{n}.platform")])
    return Mechanism.parallel(legs, name="3-rrr-spherical")


# Each planar RRR leg: couples x, y and the force along z (3); all the same → 2T1R, redundant 6. CGK -3
# (planar: 3).
@LIBRARY.add(
    "3-rrr-planar",
    description="Planar 3-RRR parallel manipulator (2T1R).",
    source="Gosselin & Angeles 1988 (J. Mech. Trans. Autom. Des. 110(1))",
    tags=("textbook", "closed-loop", "parallel", "planar", "overconstrained"),
    design={"base_radius": (0.30, 0.50), "platform_radius": (0.05, 0.15), "proximal": (0.15, 0.35),
            "distal": (0.15, 0.35), "platform_angle": (-0.5, 0.5, "rad")},
    expected=Expected(dof=3, motion_type="2T1R", cgk=-3, mobility=3, leg_constraints=(3, 3, 3),
                      platform_constraints=3, redundant_constraints=6, space="planar", cgk_in_space=3))
def planar_3rrr(*, base_radius: float = 0.40, platform_radius: float = 0.10, proximal: float = 0.25,
                distal: float = 0.25, platform_angle: float = 0.1) -> Mechanism:
    """Planar 3-RRR (Gosselin & Angeles 1988): actuated R at ``b_i`` (base circle, angles 90° + 120° i), R at
    the elbow, R at ``p_i`` on the platform (circle ``platform_radius`` about ``(0.02, −0.01)``, turned by
    ``platform_angle``); all axes along ``z``, elbows on the left of ``b_i → p_i``."""
    rb, rp = positive(base_radius, "base_radius"), positive(platform_radius, "platform_radius")
    l1, l2 = positive(proximal, "proximal"), positive(distal, "distal")
    centre = vec(0.02, -0.01, 0.0)
    legs: list[list[Element]] = []
    for i in range(3):
        t = math.pi / 2 + 2 * math.pi * i / 3
        b = rb * radial(t)
        p = centre + rp * radial(t + float(platform_angle))
        e = circle_point(b, l1, p, l2, left=True, what=f"3-RRR leg {i + 1}")
        n = f"leg{i + 1}"
        legs.append([Joint.revolute(b, Z, name=f"{n}.base", actuated=True),
                     Joint.revolute(e, Z, name=f"{n}.elbow"), Joint.revolute(p, Z, name=f"{n}.platform")])
    return Mechanism.parallel(legs, name="3-rrr-planar")


# 4 R on skew axes: CGK -2, yet the four axes are linearly dependent → DOF 1 (a screw motion), each 2R leg
# 4 constraints, span 5, redundant 3.
@LIBRARY.add(
    "bennett",
    description="Bennett's spatial 4R linkage (a skew isogram): mobile although CGK gives -2.",
    source="Bennett 1903 (Engineering 76)",
    tags=("textbook", "closed-loop", "loop", "overconstrained"),
    expected=Expected(dof=1, motion_type="1R", cgk=-2, mobility=1, leg_constraints=(4, 4),
                      platform_constraints=5, redundant_constraints=3))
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
        axis = cross(nxt - p, prv - p)
        if np.linalg.norm(axis) < 1e-9:
            raise ValueError(f"a, b: the isogram is flat at {name} (a planar linkage, not a Bennett linkage)")
        joints.append(Joint.revolute(p, unit_vector(axis), name=name, actuated=k == 0))
    return Mechanism.loop(joints, platform_link=2, name="bennett")


# Two 3R chains of parallel axes (x and y): 3 constraints each (force along the axes, couples normal to
# them), span 5 → 1T along z, redundant 1. 6 links, 6 R → CGK 6(6-1-6)+6 = 0.
@LIBRARY.add(
    "sarrus",
    description="Sarrus linkage: two hinged 3R chains give the top plate a straight-line translation.",
    source="Sarrus 1853 (C. R. Acad. Sci. Paris 36)",
    tags=("textbook", "closed-loop", "parallel", "overconstrained"),
    design={"height": (0.10, 0.50), "offset": (0.05, 0.25), "knee": (0.03, 0.20)},
    expected=Expected(dof=1, motion_type="1T", cgk=0, mobility=1, leg_constraints=(3, 3),
                      platform_constraints=5, redundant_constraints=1))
def sarrus(*, height: float = 0.30, offset: float = 0.15, knee: float = 0.10) -> Mechanism:
    """Sarrus linkage (Sarrus 1853): two hinged chains of three parallel R joints from the base
    (``z = 0``) to the top plate (``z = height``); chain 1 has its axes along ``x`` in the plane ``x = 0``
    (knee bulging to ``−y``), chain 2 along ``y`` in the plane ``y = 0`` (knee to ``+x``). The top plate
    translates along ``z``."""
    h, o, k = positive(height, "height"), positive(offset, "offset"), positive(knee, "knee")
    leg1: list[Element] = [Joint.revolute(vec(0, -o, 0), X, name="leg1.base", actuated=True),
                           Joint.revolute(vec(0, -o - k, h / 2), X, name="leg1.knee"),
                           Joint.revolute(vec(0, -o, h), X, name="leg1.top")]
    leg2: list[Element] = [Joint.revolute(vec(o, 0, 0), Y, name="leg2.base"),
                           Joint.revolute(vec(o + k, 0, h / 2), Y, name="leg2.knee"),
                           Joint.revolute(vec(o, 0, h), Y, name="leg2.top")]
    return Mechanism.parallel([leg1, leg2], name="sarrus")


# UPS legs: 6 freedoms, no constraint → 6 DOF. 14 links, 18 joints, Σf 36 → CGK 6.
@LIBRARY.add(
    "gough-stewart",
    description="Gough-Stewart platform, 6-UPS (3T3R).",
    source="Merlet 2006, Parallel Robots (2nd ed.), Springer",
    tags=("textbook", "closed-loop", "parallel"),
    design={"base_radius": (0.30, 0.70), "platform_radius": (0.15, 0.45), "height": (0.30, 0.80)},
    expected=Expected(dof=6, motion_type="3T3R", cgk=6, mobility=6, leg_constraints=(0,) * 6,
                      platform_constraints=0, redundant_constraints=0))
def gough_stewart(*, base_radius: float = 0.50, platform_radius: float = 0.30,
                  height: float = 0.50) -> Mechanism:
    """Gough-Stewart platform, 6-UPS (Merlet 2006): base joints at angles −15°, 15°, 105°, 135°, 225°, 255°,
    platform joints at −45°, 45°, 75°, 165°, 195°, 285° (each leg from base point k to platform point k);
    U axes both normal to the leg, actuated P along it, S on the platform."""
    rb, rp = positive(base_radius, "base_radius"), positive(platform_radius, "platform_radius")
    h = positive(height, "height")
    base_deg = (-15, 15, 105, 135, 225, 255)
    plat_deg = (-45, 45, 75, 165, 195, 285)
    legs: list[list[Element]] = []
    for k, (bd, pd) in enumerate(zip(base_deg, plat_deg, strict=True)):
        b = rb * radial(math.radians(bd))
        p = rp * radial(math.radians(pd)) + h * Z
        d = unit_vector(p - b)
        a1 = unit_vector(cross(Z, d))
        a2 = unit_vector(cross(d, a1))
        n = f"leg{k + 1}"
        legs.append([Joint.universal(b, a1, a2, name=f"{n}.U"),
                     Joint.prismatic(b, d, name=f"{n}.P", actuated=True),
                     Joint.spherical(p, name=f"{n}.S")])
    return Mechanism.parallel(legs, name="gough-stewart")


@LIBRARY.add(
    "6r-arm",
    description="Anthropomorphic 6R arm with a spherical wrist (PUMA-like), non-singular pose (3T3R).",
    source="Siciliano, Sciavicco, Villani & Oriolo 2009, Robotics, Sec. 2.9.7",
    tags=("textbook", "serial"),
    design={"shoulder_height": (0.40, 0.90), "upper_arm": (0.30, 0.60), "forearm": (0.30, 0.60)},
    expected=Expected(dof=6, motion_type="3T3R", cgk=6, mobility=6, leg_constraints=(0,),
                      platform_constraints=0, redundant_constraints=0))
def arm_6r(*, shoulder_height: float = 0.66, upper_arm: float = 0.432, forearm: float = 0.432) -> Mechanism:
    """Anthropomorphic 6R arm with a spherical wrist (PUMA-like; Siciliano et al. 2009, Sec. 2.9.7), in a
    non-singular reference pose: upper arm up, forearm along ``x``, wrist pitched so that the flange axis
    points down. Waist about ``z``; shoulder and elbow about ``y``; wrist roll ``x``, pitch ``y``, flange
    ``−z``, all three through the wrist centre ``W = (forearm, 0, shoulder_height + upper_arm)``."""
    d1, a2, d4 = (positive(v, n) for v, n in ((shoulder_height, "shoulder_height"), (upper_arm, "upper_arm"),
                                               (forearm, "forearm")))
    w = vec(d4, 0.0, d1 + a2)
    joints = [Joint.revolute(vec(0, 0, 0), Z, name="waist", actuated=True),
              Joint.revolute(vec(0, 0, d1), Y, name="shoulder", actuated=True),
              Joint.revolute(vec(0, 0, d1 + a2), Y, name="elbow", actuated=True),
              Joint.revolute(w, X, name="wrist_roll", actuated=True),
              Joint.revolute(w, Y, name="wrist_pitch", actuated=True),
              Joint.revolute(w, -Z, name="flange", actuated=True)]
    return Mechanism.serial(joints, name="6r-arm")
