"""The library of mechanisms against the literature (one test case per registered model).

Every value below is derived here, from the source cited beside it, not read from the registry:
the screw analysis (:func:`storm_core.analyze`, by the SVD and by the cofactor method of
Algorithm 1) must reproduce it, and so must the registry's own ``Expected`` record (which the XML
and MuJoCo tests reuse).

Counting conventions: DOF = order of the platform twist system; ``legs`` = orders of the leg
constraint wrench systems (6 − rank of the leg twists); ``platform`` = order of their span
(6 − DOF); ``redundant`` = Σ legs − platform; CGK = λ (n − 1 − j) + Σ f with n links (base and
platform included), j joints, λ = 6 (or 3 in the plane / on the sphere).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
import pytest

from storm_core import Mechanism, analyze_batch, force_closure, library_names, structure_matrix
from storm_core import analyze as _analyze
from storm_core.cables import cable_wrench
from storm_core.library import DEPLOY_DEPLOYED, DEPLOY_FOLDED, LIBRARY, Expected, Library, load_mechanism

pytestmark = pytest.mark.numerics

Method = Literal["svd", "cofactor"]
METHODS: tuple[Method, ...] = ("svd", "cofactor")


def kutzbach(links: int, joints: int, freedoms: int, lam: int = 6) -> int:
    """Chebychev-Grübler-Kutzbach count (links include the base)."""
    return lam * (links - 1 - joints) + freedoms


@dataclass(frozen=True)
class Lit:
    """Literature values of one model (see the module docstring for the counts)."""

    dof: int
    motion: str
    cgk: int
    mobility: int
    legs: tuple[int, ...]
    platform: int
    redundant: int
    space: str = "spatial"
    cgk_space: int | None = None
    ee_dof: int | None = None
    ee_motion: str | None = None


LITERATURE: dict[str, Lit] = {
    # STORM Sec. III-A, Fig. 4: "two constraint couples and two constraint forces for each leg" (4 per 2R
    # leg); the coupler's only motion is "an instantaneous rotation about an axis passing through the
    # intersection of the constraint wrenches": DOF 1, 1R. Span 6 − 1 = 5, redundant 8 − 5 = 3.
    # CGK: 4 links, 4 R → 6(4−1−4)+4 = −2 (wrong: the spatial count ignores that all axes are parallel);
    # the planar count 3(4−1−4)+4 = 1 is right.
    "four-bar": Lit(1, "1R", kutzbach(4, 4, 4), 1, (4, 4), 5, 3, "planar", kutzbach(4, 4, 4, 3)),
    # STORM Sec. III-B, the deploying design (docstring of
    # storm_core.library._models_paper.deployable_four_bar).
    # Unit 1 (crank 1 pivots on axes along y; coupler point B_1; the coupler translates along t_1 =
    # sin φ x − cos φ z) then R about z at B_1 then C along y at B_1: freedoms {t_1, rot z @B_1, rot y @B_1,
    # y}. Reciprocal: the couple about x (no rotation about x; couples do no work on translations) and the
    # force through B_1 along k_1 = cos φ x + sin φ z (⊥ t_1, ⊥ y, through both rotation axes): a 2-system.
    # Leg 2 likewise (x ↔ y). Leg 3: unit along d = (x + y)/√2 plus a vertical slide: the translations of the
    # vertical plane of d, constrained by the three couples and the force along z × d: a 4-system. With the
    # couples the span is 3 + rank{k_1, k_2, z × d} = 5 (the determinant sin(φ_1 − φ_2)/√2 vanishes): DOF 1,
    # the translation ⊥ k_1, k_2, z × d: 1T; redundant 8 − 5 = 3. Links: base, bar, 3 × (2 cranks + coupler),
    # the two swivels of the R joints = 13; joints: 12 R + 2 R + 2 C + 1 P = 17, Σf = 12 + 2 + 4 + 1 = 19.
    "deployable-four-bar": Lit(1, "1T", kutzbach(13, 17, 19), 1, (2, 2, 4), 5, 3),
    # STORM Sec. III-B read literally: the bar is "a mobile platform with two 2-system and one 4-system"
    # systems, "the two 2-system of the leg-freedoms" must meet: leg freedoms (2, 2, 4), leg constraints
    # (4, 4, 2). Equal elevations: the screw on the intersection line is common, DOF 1 (a screw motion about
    # the vertical line: 1R), span 5, redundant 10 − 5 = 5. Links: base, bar, 3 × (two cranks + coupler) =
    # 11; joints: 3 × 4 R (parallelograms) + 2 R + 1 S = 15, Σf = 12 + 2 + 3 = 17.
    "deployable-four-bar-first-order": Lit(1, "1R", kutzbach(11, 15, 17), 1, (4, 4, 2), 5, 5),
    # STORM Sec. III-C, Fig. 8; Zoppi, Zlatanov & Molfino 2006: each RRPR (UPR) leg is constrained by a force
    # through the U centre parallel to the R axes and a couple normal to the U axes (2), the SPR leg by a
    # force through the S centre parallel to its R axis (1); the two UPR systems share both screws (the legs
    # are coplanar), so the span is 3: DOF 3, "mixed motion of rotation and translation" = 1T2R; redundant
    # 5 − 3 = 2. Parallel module: links 2 + 3 + 3 + 2 = 10, joints 11, Σf 4 + 4 + 5 = 13 → CGK 1 (wrong by
    # the 2 redundant constraints). The S-R wrist adds 2 links, 2 joints, 4 freedoms: CGK 5, mobility 3 + 4
    # = 7; the end effector spans the 3 wrist rotations and the platform's translation: 6 (3T3R).
    "exechon": Lit(3, "1T2R", kutzbach(10 + 2, 11 + 2, 13 + 4), 7, (2, 2, 1), 3, 2,
                   ee_dof=6, ee_motion="3T3R"),
    # STORM Sec. III-D, Fig. 9a: "one independent reciprocal screw in the direction of the line joining the
    # centre of two joints" in the plane, plus the three wrenches normal to the plane of motion (force along
    # z, couples about x, y) reciprocal to every planar twist: 4. Two parallel R: a rotation and a translation
    # (1T1R). Serial: CGK = Σf = 2 (planar count the same).
    "cable-2r": Lit(2, "1T1R", kutzbach(3, 2, 2), 2, (4,), 4, 0, "planar", kutzbach(3, 2, 2, 3)),
    # Fig. 9b: three parallel R not on one line span the planar motions (2T1R); reciprocal: the 3 wrenches
    # normal to the plane.
    "cable-3r": Lit(3, "2T1R", kutzbach(4, 3, 3), 3, (3,), 3, 0, "planar", kutzbach(4, 3, 3, 3)),
    # Hunt 1983: each RPS leg (5 freedoms) transmits one force, through the S centre parallel to the R axis;
    # the platform translates along z and turns about two horizontal axes (1T2R). Links 2 + 3 × 2 = 8,
    # joints 9, Σf 3 × 5 = 15 → CGK 3 (right).
    "3-rps": Lit(3, "1T2R", kutzbach(8, 9, 15), 3, (1, 1, 1), 3, 0),
    # Carretero et al. 2000: the PRS leg's constraint is again a force through the S centre parallel to the R
    # axis: 1T2R, CGK 3.
    "3-prs": Lit(3, "1T2R", kutzbach(8, 9, 15), 3, (1, 1, 1), 3, 0),
    # Tsai 1996, Tsai & Joshi 2000, Zlatanov, Bonev & Gosselin 2002: each UPU leg (5 freedoms) exerts one
    # constraint couple, normal to both U axes; three independent couples leave the three translations (3T).
    # Links 8, joints 9 (U counts once), Σf 3 × 5 = 15 → CGK 3.
    "3-upu": Lit(3, "3T", kutzbach(8, 9, 15), 3, (1, 1, 1), 3, 0),
    # Clavel 1988: the leg R–R–Pa–R has the rotation about u_i, two translations normal to u_i (the three
    # parallel R) and the parallelogram's translation: 4 twists, so 2 constraint couples normal to u_i; the
    # three legs' couples span all couples: 3T, redundant 6 − 3 = 3. Links per leg: upper arm, elbow bar,
    # two rods, lower bar (5) → 2 + 15 = 17; joints 3 × 7 = 21 R → CGK 6(17−1−21)+21 = −9 (wrong).
    "delta": Lit(3, "3T", kutzbach(17, 21, 21), 3, (2, 2, 2), 3, 3),
    # Gosselin & Angeles 1989: all axes through one centre: each RRR leg transmits the three forces through
    # it, the same for all legs; 3R about the centre, redundant 9 − 3 = 6. Spatial CGK 6(8−1−9)+9 = −3
    # (wrong), spherical 3(8−1−9)+9 = 3 (right).
    "3-rrr-spherical": Lit(3, "3R", kutzbach(8, 9, 9), 3, (3, 3, 3), 3, 6, "spherical", kutzbach(8, 9, 9, 3)),
    # Gosselin & Angeles 1988: each planar RRR leg transmits the force normal to the plane and the couples in
    # it (3), the same for all legs: 2T1R, redundant 6; spatial CGK −3 (wrong), planar 3 (right).
    "3-rrr-planar": Lit(3, "2T1R", kutzbach(8, 9, 9), 3, (3, 3, 3), 3, 6, "planar", kutzbach(8, 9, 9, 3)),
    # Bennett 1903: four R on skew axes are linearly dependent (rank 3) for the skew isogram: DOF 1, a screw
    # motion of the coupler (one rotation part: 1R). Each 2R leg 4 constraints, span 5, redundant 3.
    # CGK 6(4−1−4)+4 = −2 (wrong).
    "bennett": Lit(1, "1R", kutzbach(4, 4, 4), 1, (4, 4), 5, 3),
    # Sarrus 1853: a chain of three parallel R (axes x) allows the rotation about x and the translations
    # normal to x; it transmits the force along x and the couples about y and z (3). The other chain (axes
    # y): force along y, couples about x and z. Span: both forces, all couples = 5, so the top plate only
    # translates along z (1T); redundant 6 − 5 = 1. 6 links, 6 R → CGK 6(6−1−6)+6 = 0 (wrong).
    "sarrus": Lit(1, "1T", kutzbach(6, 6, 6), 1, (3, 3), 5, 1),
    # Merlet 2006: each UPS leg has 6 freedoms, no constraint: 3T3R. Links 2 + 6 × 2 = 14, joints 18,
    # Σf 6 × 6 = 36 → CGK 6.
    "gough-stewart": Lit(6, "3T3R", kutzbach(14, 18, 36), 6, (0,) * 6, 0, 0),
    # Siciliano et al. 2009: a non-singular 6R arm spans all twists (3T3R); serial CGK = 6.
    "6r-arm": Lit(6, "3T3R", kutzbach(7, 6, 6), 6, (0,), 0, 0),
}

# The CGK count is wrong (cgk != mobility) exactly for these, for these reasons.
CGK_WRONG = {
    "four-bar": "the spatial count assumes 6 constraints per loop; all axes are parallel (planar subgroup)",
    "deployable-four-bar": "the parallelograms and the couples that all three legs transmit are redundant",
    "deployable-four-bar-first-order": "the parallelograms and the bar's coplanar screw systems are "
                                       "overconstrained",
    "exechon": "the coplanar RRPR legs share both constraint screws (2 redundant constraints)",
    "delta": "each parallelogram loop and the legs' parallel axes add redundant constraints",
    "3-rrr-spherical": "all axes concurrent: every leg transmits the same three forces",
    "3-rrr-planar": "all axes parallel: every leg transmits the same three wrenches",
    "bennett": "the special geometry (skew isogram) makes the four axes linearly dependent",
    "sarrus": "the two chains' constraint systems share the couple about z",
}


@dataclass(frozen=True)
class SingularLit:
    dof: int
    motion: str
    platform: int
    redundant: int
    constraint_singular: bool


SINGULAR_LITERATURE: dict[tuple[str, str], SingularLit] = {
    # Four-bar with crank + ground = coupler + rocker at crank angle π: all joints on the x axis. A 2R leg
    # with both axes ∥ z through (x_i, 0, 0) spans [z; −x_i y]: the rotation about z through the origin and
    # the translation along y, the same for both legs → DOF 2 (1T1R), legs 4 + 4 identical → span 4,
    # redundant 4. Nearby configurations have DOF 1: a singular configuration.
    ("four-bar", "flat"): SingularLit(2, "1T1R", 4, 4, True),
    # The deploying design with φ_2 ≠ φ_1: det [k_1; k_2; z × d] = sin(φ_1 − φ_2)/√2 ≠ 0, the three forces and
    # three couples span all wrenches: DOF 0, span 6, redundant 8 − 6 = 2.
    ("deployable-four-bar", "unequal-elevations"): SingularLit(0, "0", 6, 2, False),
    # STORM Sec. III-B: with unequal elevations the pitches on the intersection line differ, the two
    # 2-systems share no screw: DOF 0, span 6, redundant 10 − 6 = 4.
    ("deployable-four-bar-first-order", "unequal-elevations"): SingularLit(0, "0", 6, 4, False),
    # The third crank's 4-system contains the common screw of legs 1, 2 only at the same elevation.
    ("deployable-four-bar-first-order", "unequal-third-elevation"): SingularLit(0, "0", 6, 4, False),
    # Zlatanov, Bonev & Gosselin 2002: with equal radii the legs are parallel (vertical) and each couple
    # a_i × c_i = tangent × radial is vertical: the three couples span 1, the platform gains the two
    # rotations about horizontal axes (reciprocal to a vertical couple: ω_z = 0): DOF 5 (3T2R), redundant 2.
    # Tilting the parallel legs separates the couples again (DOF 3 nearby): a constraint singularity.
    ("3-upu", "equal-radii"): SingularLit(5, "3T2R", 1, 2, True),
}

SINGULAR_IDS = [f"{name}/{case.name}" for name in library_names() for case in LIBRARY.get(name).singular]


def _observed(mech: Mechanism, method: Method, space: str) -> dict[str, object]:
    a = _analyze(mech, method=method)
    out: dict[str, object] = {
        "closure": a.closure_error < 1e-12,
        "dof": a.dof, "motion": a.motion_type, "cgk": a.cgk, "cgk_disagrees": a.cgk_disagrees,
        "mobility": a.mobility, "legs": tuple(leg.constraint_rows.shape[0] for leg in a.legs),
        "platform": a.platform_decision.rank, "redundant": a.redundant_constraints,
        "ee_dof": a.end_effector_dof, "ee_motion": a.end_effector_motion_type,
        "clear_rank": not a.platform_decision.near_singular,
    }
    if space == "planar":
        out["cgk_space"] = _analyze(mech, method=method, space="planar").cgk
    elif space == "spherical":
        out["cgk_space"] = _analyze(mech, method=method, space="spherical").cgk
    return out


def _wanted(name: str, lit: Lit) -> dict[str, object]:
    out: dict[str, object] = {
        "closure": True, "dof": lit.dof, "motion": lit.motion, "cgk": lit.cgk,
        "cgk_disagrees": name in CGK_WRONG,
        "mobility": lit.mobility, "legs": lit.legs, "platform": lit.platform, "redundant": lit.redundant,
        "ee_dof": lit.dof if lit.ee_dof is None else lit.ee_dof,
        "ee_motion": lit.motion if lit.ee_motion is None else lit.ee_motion, "clear_rank": True,
    }
    if lit.space != "spatial":
        out["cgk_space"] = lit.cgk_space
    return out


def test_every_model_has_a_literature_record() -> None:
    assert set(library_names()) == set(LITERATURE)
    assert {n for n, _ in SINGULAR_LITERATURE} <= set(library_names())
    assert len(library_names()) == len(set(library_names())) >= 15


@pytest.mark.parametrize("name", library_names(), ids=library_names())
def test_model_matches_literature(name: str) -> None:
    """DOF, motion type, CGK (and whether it is wrong), constraint orders: by both reciprocal methods."""
    lit = LITERATURE[name]
    assert (lit.cgk != lit.mobility) == (name in CGK_WRONG), "the table contradicts CGK_WRONG"
    entry = LIBRARY.get(name)
    mech = entry.build()
    assert isinstance(mech, Mechanism) and mech.name == name
    want = _wanted(name, lit)
    failures = []
    for method in METHODS:
        got = _observed(mech, method, lit.space)
        failures += [f"{method}: {k} = {got[k]!r}, literature {v!r}" for k, v in want.items() if got[k] != v]
        if name in CGK_WRONG:
            why = CGK_WRONG[name]
            assert got["cgk_disagrees"], f"{name}: CGK {lit.cgk} is wrong (mobility {lit.mobility}): {why}"
    assert not failures, f"{name}: " + "; ".join(failures)
    # the registry's record (used by the XML and MuJoCo tests) says the same
    exp = entry.expected
    recorded = {"dof": exp.dof, "motion": exp.motion_type, "cgk": exp.cgk, "cgk_disagrees": exp.cgk_disagrees,
                "mobility": exp.mobility, "legs": exp.leg_constraints, "platform": exp.platform_constraints,
                "redundant": exp.redundant_constraints, "ee_dof": exp.end_effector_dof,
                "ee_motion": exp.end_effector_motion_type}
    if lit.space != "spatial":
        assert (exp.space, exp.cgk_in_space) == (lit.space, lit.cgk_space)
    else:
        assert exp.space == "spatial" and exp.cgk_in_space is None
    assert recorded == {k: want[k] for k in recorded}


@pytest.mark.parametrize("name_case", SINGULAR_IDS, ids=SINGULAR_IDS)
def test_singular_configuration_changes_dof(name_case: str) -> None:
    """Named geometries where the DOF changes: reported with the new DOF and a clear rank margin."""
    name, case_name = name_case.split("/")
    lit = SINGULAR_LITERATURE[(name, case_name)]
    entry = LIBRARY.get(name)
    case = entry.singular_case(case_name)
    recorded = (case.dof, case.motion_type, case.platform_constraints, case.redundant_constraints,
                case.constraint_singular)
    assert recorded == (lit.dof, lit.motion, lit.platform, lit.redundant, lit.constraint_singular)
    assert lit.dof != LITERATURE[name].dof
    mech = entry.build(**case.params)
    for method in METHODS:
        a = _analyze(mech, method=method)
        got = (a.dof, a.motion_type, a.platform_decision.rank, a.redundant_constraints)
        assert got == (lit.dof, lit.motion, lit.platform, lit.redundant), f"{method}: {got}"
        d = a.platform_decision
        # the order decision has a margin of many orders of magnitude on either side of tol
        assert d.smallest_kept > 1e6 * d.tol and d.largest_dropped < 1e-6 * d.tol, f"{method}: {d}"
    assert a.constraint_singular == lit.constraint_singular
    if lit.constraint_singular:
        # nearby closed configurations have the model's usual DOF, and the locked actuators no longer
        # hold the platform (Zlatanov, Bonev & Gosselin 2002)
        assert a.generic_dof == LITERATURE[name].dof
        assert not a.actuation.rigid and a.actuation.locked_dof == lit.dof - LITERATURE[name].dof


def test_at_least_two_models_have_dof_changing_configurations() -> None:
    with_cases = {n for n in library_names() if LIBRARY.get(n).singular}
    assert {"3-upu", "deployable-four-bar", "four-bar"} <= with_cases


@pytest.mark.parametrize("phi2", [5 * math.pi / 6, 2 * math.pi / 3, math.pi / 2, math.pi / 4],
                         ids=["150deg", "120deg", "90deg", "45deg"])
def test_deployable_mobility_needs_equal_crank_elevations(phi2: float) -> None:
    """The deploying design (docstring of deployable_four_bar): crank 1 at 150°, crank 2 at ``phi2``. The
    platform constraint span is 3 couples + rank {k_1, k_2, z × d} with k_i = cos φ_i x_i + sin φ_i z:
    DOF 1 exactly when φ_2 = φ_1, and then the freedom is the pure translation ⊥ k_1, k_2, z × d,
    ∝ (sin φ, sin φ, −cos φ); otherwise DOF 0. Crank 3's elevation (a slide follows it) does not enter."""
    phi1 = 5 * math.pi / 6
    for phi3 in (phi1, math.pi / 3):
        mech = load_mechanism("deployable-four-bar", elevations=(phi1, phi2, phi3))
        k1 = np.array([math.cos(phi1), 0.0, math.sin(phi1)])
        k2 = np.array([0.0, math.cos(phi2), math.sin(phi2)])
        n3 = np.array([-1.0, 1.0, 0.0]) / math.sqrt(2.0)
        det = float(np.linalg.det(np.array([k1, k2, n3])))
        assert det == pytest.approx(math.sin(phi1 - phi2) / math.sqrt(2.0), abs=1e-12)
        for method in METHODS:
            a = _analyze(mech, method=method)
            assert a.dof == (1 if phi2 == phi1 else 0), (method, phi2, phi3)
            if a.dof:
                t = a.platform_twists.basis[0]
                assert np.allclose(t[:3], 0.0, atol=1e-12)  # a pure translation
                expect = np.array([math.sin(phi1), math.sin(phi1), -math.cos(phi1)])
                expect /= np.linalg.norm(expect)
                v = t[3:] / np.linalg.norm(t[3:])
                assert abs(float(v @ expect)) == pytest.approx(1.0, abs=1e-12)


def test_deployable_deploys_with_all_cranks_turning_together() -> None:
    """Along the whole deployment (crank 1 from 150° to 30°) the loops close, units 1 and 2 (equal
    circles; leg 3 keeps the bar's x and y displacements equal) turn by the same angle, so the elevations
    stay equal and the DOF stays 1 (1T); unit 3 (cranks √2 c, its coupler moving √2 Δu along d) turns with
    them; the bar translates by Δu = c (cos 30° − cos 150°) along x and y and returns to its height."""
    mech = load_mechanism("deployable-four-bar")
    c = 0.20
    travel = DEPLOY_FOLDED - DEPLOY_DEPLOYED
    qs = mech.follow(np.linspace(0.0, travel, 25)[:, None])
    assert float(np.max(mech.closure_error(qs))) < 1e-10
    for unit in ("crank2", "crank3"):
        np.testing.assert_allclose(qs[:, mech.index(f"{unit}.crank1")], qs[:, mech.index("crank1.crank1")],
                                   atol=1e-9)
    batch = analyze_batch(mech, qs, actuation=False)
    assert np.all(batch.dof == 1) and set(batch.motion_types) == {"1T"}
    end = mech.end_displacement(qs[-1])  # the platform's displacement from the folded state
    du = c * (math.cos(DEPLOY_DEPLOYED) - math.cos(DEPLOY_FOLDED))
    np.testing.assert_allclose(end[:3, 3], [du, du, 0.0], atol=1e-9)
    np.testing.assert_allclose(end[:3, :3], np.eye(3), atol=1e-9)


@pytest.mark.parametrize("phi", [math.pi / 4, math.pi / 3, math.pi / 2], ids=["45deg", "60deg", "90deg"])
def test_deployable_first_order_screw_pitch_follows_the_paper(phi: float) -> None:
    """STORM Sec. III-B: the common screw lies on the vertical line equidistant (radius r) from the R joints;
    on it the leg-1 2-system (vertical screws in the plane x = 0, crank translation sin φ x − cos φ z) has
    pitch −r cot φ: zero for vertical cranks ("all screws of the same (zero) pitch")."""
    r = 0.25
    mech = load_mechanism("deployable-four-bar-first-order", elevations=(phi, phi, phi), radius=r)
    for method in METHODS:
        a = _analyze(mech, method=method)
        assert a.dof == 1
        t = a.platform_twists.basis[0]
        w, v = t[:3], t[3:]
        pitch = float(w @ v / (w @ w))  # eq. 2
        point = np.cross(w, v) / (w @ w)
        assert np.allclose(np.cross(w, [0, 0, 1]), 0, atol=1e-12)
        assert point[:2] == pytest.approx([0.0, 0.0], abs=1e-12)
        assert pitch == pytest.approx(-r / math.tan(phi), abs=1e-12)


@pytest.mark.parametrize("name", library_names("cable"), ids=library_names("cable"))
def test_cable_layout_is_force_closed(name: str) -> None:
    """Mustafa & Agrawal 2012: more cables than joints (m ≥ n + 1), structure matrix of rank n with a
    positive null vector."""
    mech = load_mechanism(name)
    n, m = mech.nq, len(mech.cables)
    assert m >= n + 1
    wrenches = np.array([cable_wrench(c.anchor, c.attachment).coords for c in mech.cables])
    a = structure_matrix(mech.joint_screws(), wrenches, [c.link for c in mech.cables])
    fc = force_closure(a)
    assert fc.force_closed and fc.rank == n and fc.margin > 0.05, str(fc)
    on_the_mechanism = mech.force_closure()  # the same analysis in one call
    assert on_the_mechanism.force_closed and on_the_mechanism.margin == pytest.approx(fc.margin, abs=1e-12)


@pytest.mark.parametrize("name", library_names(), ids=library_names())
def test_model_is_well_formed(name: str) -> None:
    """Named joints, actuators marked (cable chains: the cables drive), the reference closes, tags fit."""
    entry = LIBRARY.get(name)
    mech = entry.build()
    assert mech.topology in entry.tags
    assert ("cable" in entry.tags) == bool(mech.cables)
    names = [j.name for j in mech.joints]
    assert len(set(names)) == len(names) and all(names)
    assert mech.is_closed()
    if mech.cables:
        assert mech.actuated_indices.size == 0
    else:
        a = _analyze(mech)
        assert mech.actuated_indices.size >= a.end_effector_dof
        assert a.actuation.rigid, f"{name}: not rigid with the actuators locked"
    assert entry.description and entry.source


def test_registry_rejects_duplicates_and_bad_input() -> None:
    lib = Library()
    exp = Expected(dof=1, motion_type="1R", cgk=-2, mobility=1, leg_constraints=(4, 4),
                   platform_constraints=5, redundant_constraints=3, space="planar", cgk_in_space=1)
    entry = lib.register("bar", LIBRARY.get("four-bar").builder, description="a four-bar", source="test",
                         tags=("paper",), expected=exp)
    assert lib.names() == ("bar",) and lib.get("bar") is entry and "bar" in lib and len(lib) == 1
    with pytest.raises(ValueError, match="already registered"):
        lib.register("bar", LIBRARY.get("four-bar").builder, description="again", source="test", expected=exp)
    with pytest.raises(ValueError, match="already registered"):
        LIBRARY.register("four-bar", LIBRARY.get("four-bar").builder, description="x", source="y",
                         expected=LIBRARY.get("four-bar").expected)
    with pytest.raises(ValueError, match="name"):
        lib.register("Bad Name", LIBRARY.get("four-bar").builder, description="x", source="y", expected=exp)
    with pytest.raises(ValueError, match="redundant_constraints"):
        Expected(dof=1, motion_type="1R", cgk=-2, mobility=1, leg_constraints=(4, 4), platform_constraints=5,
                 redundant_constraints=2)
    with pytest.raises(ValueError, match="motion_type"):
        Expected(dof=1, motion_type="1T1R", cgk=-2, mobility=1, leg_constraints=(4, 4),
                 platform_constraints=5, redundant_constraints=3)


def test_unknown_names_and_parameters_are_named() -> None:
    with pytest.raises(ValueError, match="unknown mechanism 'tripod'.*four-bar.*6r-arm"):
        load_mechanism("tripod")
    with pytest.raises(ValueError, match="unknown parameter.*radius_typo.*platform_radius"):
        load_mechanism("3-upu", radius_typo=0.3)
    with pytest.raises(ValueError, match="no singular case"):
        LIBRARY.get("3-upu").singular_case("nowhere")
    assert LIBRARY["3-upu"].parameters["platform_radius"] == 0.15
    assert library_names("cable") == ("cable-2r", "cable-3r")
    paper = {"four-bar", "deployable-four-bar", "exechon", "cable-2r", "cable-3r"}
    assert set(library_names("paper")) == paper
