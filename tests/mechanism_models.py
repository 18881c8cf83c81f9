"""Mechanisms of the literature built by hand for the mechanism, kinematics and analysis tests.

Each builder states its source and the geometry; the expected numbers are derived in the tests.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from hypothesis import strategies as st

from storm_core import Cable, Joint, Leg, Mechanism, SubLoop

Z = np.array([0.0, 0.0, 1.0])


def four_bar(
    o2: tuple[float, float] = (0.0, 0.0),
    a_pt: tuple[float, float] = (1.0, 2.0),
    b_pt: tuple[float, float] = (4.0, 2.5),
    o4: tuple[float, float] = (3.5, 0.0),
) -> Mechanism:
    """Planar four-bar (paper Sec. III-A, Fig. 4): crank pivot O2, coupler joints A, B, rocker pivot O4.

    Loop order J1 = O2 (crank, actuated), J2 = A, J3 = B, J4 = O4; the coupler (link 2) is the platform.
    """
    pts = [o2, a_pt, b_pt, o4]
    names = ["crank", "A", "B", "rocker"]
    joints = [
        Joint.revolute([x, y, 0.0], Z, name=n, actuated=(n == "crank"))
        for (x, y), n in zip(pts, names, strict=True)
    ]
    return Mechanism.loop(joints, platform_link=2, name="four-bar")


def planar_2r(l1: float = 1.0, l2: float = 0.8, cables: bool = False) -> Mechanism:
    """Planar 2R arm, joints about z at the origin and at (l1, 0, 0) (paper Fig. 9a; Fig. 9c with cables)."""
    joints = [
        Joint.revolute([0.0, 0.0, 0.0], Z, name="shoulder", actuated=True),
        Joint.revolute([l1, 0.0, 0.0], Z, name="elbow", actuated=True),
    ]
    cab = []
    if cables:
        cab = [
            Cable([-0.5, 1.0, 0.0], [0.5 * l1, 0.0, 0.0], 1, "c1"),
            Cable([-0.5, -1.0, 0.0], [0.5 * l1, 0.0, 0.0], 1, "c2"),
            Cable([l1 + 0.5, 1.0, 0.0], [l1 + l2, 0.0, 0.0], 2, "c3"),
            Cable([l1 + 0.5, -1.0, 0.0], [l1 + l2, 0.0, 0.0], 2, "c4"),
        ]
    return Mechanism.serial(joints, cables=cab, name="2R")


def three_rps(rb: float = 1.0, rp: float = 0.5, h: float = 1.0) -> Mechanism:
    """3-RPS (Hunt 1983): R axes tangent to the base circle, P along the leg (actuated), S on the platform."""
    legs = []
    for k in range(3):
        t = 2 * np.pi * k / 3
        r = np.array([np.cos(t), np.sin(t), 0.0])
        b, p = rb * r, rp * r + h * Z
        legs.append(
            [
                Joint.revolute(b, [-np.sin(t), np.cos(t), 0.0]),
                Joint.prismatic(b, p - b, actuated=True),
                Joint.spherical(p),
            ]
        )
    return Mechanism.parallel(legs, name="3-RPS")


def three_upu(rb: float = 1.0, rp: float = 0.5, h: float = 1.0) -> Mechanism:
    """3-UPU translational (Tsai 1996): base U = R(a_i) R(b_i), P along the leg, platform U = R(b_i) R(a_i),
    with a_i tangent to the base circle and b_i normal to a_i and to the leg."""
    legs = []
    for k in range(3):
        t = 2 * np.pi * k / 3
        r = np.array([np.cos(t), np.sin(t), 0.0])
        a = np.array([-np.sin(t), np.cos(t), 0.0])
        b_pt, p_pt = rb * r, rp * r + h * Z
        d = (p_pt - b_pt) / np.linalg.norm(p_pt - b_pt)
        bb = np.cross(d, a)
        legs.append(
            [
                Joint.universal(b_pt, a, bb),
                Joint.prismatic(b_pt, d, actuated=True),
                Joint.universal(p_pt, bb, a),
            ]
        )
    return Mechanism.parallel(legs, name="3-UPU")


def delta_geometry(
    rb: float = 0.4, rp: float = 0.1, la: float = 0.5, arm: float = 0.6, h: float = 0.8, w: float = 0.1
) -> list[dict[str, np.ndarray]]:
    """Delta (Clavel 1988) at a symmetric pose: per leg the base point A, actuated axis u, elbow E,
    platform point F (platform centre at (0, 0, -h)), half-width offsets ±w/2 u of the parallelogram."""
    out = []
    for k in range(3):
        t = 2 * np.pi * k / 3
        r = np.array([np.cos(t), np.sin(t), 0.0])
        u = np.array([-np.sin(t), np.cos(t), 0.0])
        a = rb * r
        e = a + la * (np.cos(arm) * r - np.sin(arm) * Z)
        f = rp * r - h * Z
        d = f - e
        n = np.cross(u, d)
        out.append({"A": a, "u": u, "E": e, "F": f, "n": n / np.linalg.norm(n), "o": 0.5 * w * u})
    return out


def delta(spherical: bool = False) -> Mechanism:
    """Delta with parallelogram sub-loops. ``spherical=False``: 3-R(Pa)… legs R(u, actuated) - R(u) at the
    elbow - Pa (two R-R branches about the parallelogram normal) - R(u) at the platform; ``True``: the
    Clavel build, R(u, actuated) - Pa of two S-S rods."""
    legs = []
    for g in delta_geometry():
        e1, e2, f1, f2 = g["E"] + g["o"], g["E"] - g["o"], g["F"] + g["o"], g["F"] - g["o"]
        if spherical:
            pa = SubLoop.of(
                [Joint.spherical(e1), Joint.spherical(f1)],
                [Joint.spherical(e2), Joint.spherical(f2)],
                name="Pa",
            )
            legs.append([Joint.revolute(g["A"], g["u"], actuated=True), pa])
        else:
            n = g["n"]
            pa = SubLoop.of(
                [Joint.revolute(e1, n), Joint.revolute(f1, n)],
                [Joint.revolute(e2, n), Joint.revolute(f2, n)],
                name="Pa",
            )
            legs.append(
                [
                    Joint.revolute(g["A"], g["u"], actuated=True),
                    Joint.revolute(g["E"], g["u"]),
                    pa,
                    Joint.revolute(g["F"], g["u"]),
                ]
            )
    return Mechanism.parallel(legs, name="Delta-4S" if spherical else "Delta-RRPaR")


def three_rrr_spherical() -> Mechanism:
    """Spherical 3-RRR (Gosselin & Angeles 1989): all nine axes through the centre O = (0.1, 0.2, 0.3)."""
    o = np.array([0.1, 0.2, 0.3])
    axes = [
        ([1, 0, 0], [0.3, 1, 0], [0, 0.2, 1]),
        ([0, 1, 0], [0, 0.4, 1], [1, 0, 0.5]),
        ([0, 0, 1], [1, 0.1, 0], [0.2, 1, 0.3]),
    ]
    legs = [[Joint.revolute(o, ax, actuated=(i == 0)) for i, ax in enumerate(leg)] for leg in axes]
    return Mechanism.parallel(legs, name="3-RRR spherical")


def dh(theta: float, a: float, alpha: float) -> np.ndarray:
    """Denavit-Hartenberg transform Rz(θ) Tx(a) Rx(α) (offsets d = 0)."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array(
        [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, 0], [0, 0, 0, 1.0]]
    )


def bennett_angles(alpha: float, beta: float, theta1: float) -> tuple[float, float, float, float]:
    """Joint angles of the Bennett linkage (Bennett 1903; Baker 1979): θ3 = 2π − θ1, θ4 = 2π − θ2 and
    tan(θ1/2) tan(θ2/2) = sin((β + α)/2) / sin((β − α)/2)."""
    t2 = 2 * np.arctan(np.sin((beta + alpha) / 2) / np.sin((beta - alpha) / 2) / np.tan(theta1 / 2))
    return theta1, t2, -theta1, -t2


def bennett(
    alpha: float = np.radians(40),
    beta: float = np.radians(70),
    a: float = 1.0,
    theta1: float = np.radians(50),
) -> tuple[Mechanism, list[np.ndarray]]:
    """Bennett 4R linkage: link lengths a, b, a, b with a / sin α = b / sin β, twists α, β, α, β (DH).

    Joint i turns about the z axis of DH frame i − 1; returns the mechanism and the four frames.
    """
    b = a * np.sin(beta) / np.sin(alpha)
    th = bennett_angles(alpha, beta, theta1)
    frames = [np.eye(4)]
    for t, length, tw in zip(th, (a, b, a, b), (alpha, beta, alpha, beta), strict=True):
        frames.append(frames[-1] @ dh(t, length, tw))
    joints = [
        Joint.revolute(f[:3, 3], f[:3, 2], name=f"J{i + 1}", actuated=(i == 0))
        for i, f in enumerate(frames[:4])
    ]
    return Mechanism.loop(joints, platform_link=2, name="Bennett"), frames


def sarrus(h: float = 1.0) -> Mechanism:
    """Sarrus linkage: two hinged limbs of three parallel R (axes x, then y) between base and top (link 3)."""
    x, y = [1.0, 0, 0], [0, 1.0, 0]
    joints = [
        Joint.revolute([0, -1, 0], x, actuated=True),
        Joint.revolute([0, -1.5, 0.5 * h], x),
        Joint.revolute([0, -1, h], x),
        Joint.revolute([1, 0, h], y),
        Joint.revolute([1.5, 0, 0.5 * h], y),
        Joint.revolute([1, 0, 0], y),
    ]
    return Mechanism.loop(joints, platform_link=3, name="Sarrus")


def arm_6r() -> Mechanism:
    """A 6R arm (PUMA-like): waist z, shoulder y, elbow y, then a spherical wrist x-y-z about (0.6, 0, 1)."""
    x, y = [1.0, 0, 0], [0, 1.0, 0]
    joints = [
        Joint.revolute([0, 0, 0], Z),
        Joint.revolute([0, 0, 0.5], y),
        Joint.revolute([0.3, 0, 0.5], y),
        Joint.revolute([0.6, 0, 1.0], x),
        Joint.revolute([0.6, 0, 1.0], y),
        Joint.revolute([0.6, 0, 1.0], Z),
    ]
    return Mechanism.serial([j.renamed(f"q{i + 1}") for i, j in enumerate(joints)], name="6R")


def exechon(h: float = 1.0) -> Mechanism:
    """Exechon (paper Sec. III-C, Fig. 7; Zoppi, Zlatanov & Molfino 2010): two RRPR legs in a common plane
    turning about the base axis x, one SPR leg, and a spherical-revolute wrist carried by the platform."""
    x, y = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    a1, a2, b3 = np.array([-0.6, 0, 0]), np.array([0.6, 0, 0]), np.array([0, 0.8, 0])
    c1, c2, c3 = np.array([-0.3, 0, h]), np.array([0.3, 0, h]), np.array([0, 0.4, h])

    def rrpr(a: np.ndarray, c: np.ndarray) -> list[Joint]:
        return [
            Joint.revolute(a, x),
            Joint.revolute(a, y),
            Joint.prismatic(a, c - a, actuated=True),
            Joint.revolute(c, y),
        ]

    spr = [Joint.spherical(b3), Joint.prismatic(b3, c3 - b3, actuated=True), Joint.revolute(c3, x)]
    w = np.array([0, 0.1, h - 0.2])
    wrist = [
        Joint.spherical(w, name="wrist.S", actuated=True),
        Joint.revolute(w + [0.1, 0, -0.1], Z, name="wrist.R", actuated=True),
    ]
    return Mechanism.hybrid([rrpr(a1, c1), rrpr(a2, c2), spr], wrist, name="Exechon")


def moved(mech: Mechanism, rotation: np.ndarray, translation: np.ndarray, scale: float = 1.0) -> Mechanism:
    """``mech`` displaced rigidly (``x ↦ scale · R x + t``; ``scale`` 1: a rigid motion, else also scaled):
    every joint's point and axes, the cables' anchors and attachments; names, order and flags kept."""
    r = np.asarray(rotation, float)
    t = np.asarray(translation, float)

    def joint(j: Joint) -> Joint:
        return dataclasses.replace(j, point=place(j.point), axes=j.axes @ r.T, pitch=scale * j.pitch)

    def place(p: np.ndarray) -> np.ndarray:
        out: np.ndarray = scale * (r @ p) + t
        return out

    def element(e: Joint | SubLoop) -> Joint | SubLoop:
        if isinstance(e, Joint):
            return joint(e)
        return SubLoop(tuple(tuple(joint(j) for j in b) for b in e.branches), e.name)

    legs = tuple(Leg(tuple(element(e) for e in leg.elements), leg.name) for leg in mech.legs)
    cables = tuple(dataclasses.replace(c, anchor=place(c.anchor), attachment=place(c.attachment))
                   for c in mech.cables)
    return dataclasses.replace(mech, legs=legs, carried=tuple(joint(j) for j in mech.carried), cables=cables)


# ---- random mechanisms (hypothesis): degenerate legs come up often -----------------------------------

_AXES = [np.array(a, float) for a in ((1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0), (0, 1, 1), (1, -1, 2))]


@st.composite
def random_joints(draw: st.DrawFn, points: list[np.ndarray]) -> Joint:
    """A random joint; axes and points drawn from small sets, so that parallel axes, common points and
    axes through the origin (degenerate legs) come up often; pitches zero, finite or (P) infinite."""
    kind = draw(st.sampled_from("RPHCUS"))
    p = points[draw(st.integers(0, len(points) - 1))]
    a = _AXES[draw(st.integers(0, len(_AXES) - 1))]
    if kind == "R":
        return Joint.revolute(p, a)
    if kind == "P":
        return Joint.prismatic([0.0, 0.0, 0.0], a)
    if kind == "H":
        return Joint.helical(p, a, draw(st.sampled_from([0.05, -0.2, 1.0])))
    if kind == "C":
        return Joint.cylindrical(p, a)
    if kind == "U":
        b = _AXES[draw(st.integers(0, len(_AXES) - 1).filter(lambda i: abs(_AXES[i] @ a) < 0.99 *
                                                               np.linalg.norm(_AXES[i]) * np.linalg.norm(a)))]
        return Joint.universal(p, a, b)
    return Joint.spherical(p)


@st.composite
def random_parallel(draw: st.DrawFn) -> Mechanism:
    """2 to 4 legs of 1 to 4 joints each (rank-deficient legs, redundant and missing constraints)."""
    points = [np.zeros(3), np.array([0.5, 0.0, 0.0]), np.array([0.0, 0.4, 0.3]), np.array([-0.2, 0.1, 0.8])]
    n_legs = draw(st.integers(2, 4))
    legs = [draw(st.lists(random_joints(points), min_size=1, max_size=4)) for _ in range(n_legs)]
    return Mechanism.parallel(legs=legs)
