"""Where a mechanism sits must not change any answer (issue 10): the analysis runs about a reference point
near the mechanism (storm_core.mechanism._kinematics.reference_point), and reports screws in world
coordinates.

Every library model, translated 1 km and 3 km along a generic direction and turned by a random rotation,
keeps its literature values (DOF, motion type, mobility, CGK, redundant constraints, end effector,
actuation) by every path; its world screws are the displaced screws of the model as built; and so for a
mechanism scaled to millimetres and to kilometres (the length normalization claims unit invariance
above ``MIN_EXTENT``). Beyond what the coordinates resolve, the analysis refuses.
"""

from __future__ import annotations

import mechanism_models as models
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import storm_core as sc
from storm_core.mechanism._poses import reference_point
from storm_core.screws._rank import MIN_EXTENT, unit_screws

ROTATION = Rotation.random(random_state=20261218).as_matrix()
DIRECTION = np.array([0.6, -0.48, 0.64])  # unit, generic
PLACEMENTS = {  # name: (rotation, translation, scale)
    "1 km": (np.eye(3), 1000.0 * DIRECTION, 1.0),
    "3 km turned": (ROTATION, 3000.0 * DIRECTION, 1.0),
    "mm, 1 m away": (ROTATION, DIRECTION, 1e-3),
    "km": (ROTATION, -5.0 * DIRECTION, 1e3),
}


def _answers(a: sc.Analysis) -> tuple[object, ...]:
    return (a.dof, a.motion_type, a.mobility, a.cgk, a.redundant_constraints, a.idle_dof, a.end_effector_dof,
            a.end_effector_motion_type, a.actuation.locked_dof, a.actuation.singular,
            tuple(leg.decision.rank for leg in a.legs))


def _batch_answers(b: sc.BatchAnalysis) -> tuple[object, ...]:
    return (b.dof.tolist(), b.motion_types, b.mobility.tolist(), b.redundant_constraints.tolist(),
            b.leg_orders.tolist(), b.end_effector_dof.tolist(), b.locked_dof.tolist())


def _closed(m: sc.Mechanism) -> np.ndarray:
    """The reference configuration and one closed configuration nearby (actuated values 0.03)."""
    q = np.zeros((2, m.nq))
    q[1, m.actuated_indices] = 0.03
    res = m.close(q)
    return res.q[res.converged]


def _placed_q(m: sc.Mechanism, q: np.ndarray, scale: float) -> np.ndarray:
    """``q`` of ``m`` as coordinates of ``m`` scaled by ``scale``: angles stay, slides scale."""
    slide = np.array([c.kind == "P" for c in m.coordinates])
    out: np.ndarray = q * np.where(slide, scale, 1.0)
    return out


@pytest.mark.parametrize("placement", list(PLACEMENTS))
@pytest.mark.parametrize("name", sc.library_names())
def test_a_placed_model_keeps_every_answer(name: str, placement: str) -> None:
    entry = sc.library.LIBRARY.get(name)
    m = entry.build()
    rot, shift, scale = PLACEMENTS[placement]
    placed = models.moved(m, rot, shift, scale)
    exp = entry.expected
    qs = _closed(m)
    pqs = _placed_q(m, qs, scale)
    # joint angles (and slides, scaled) are the same in both: the loops of the placed model close there
    assert np.all(np.asarray(placed.closure_error(pqs)) <= 1e-9 * max(scale, 1.0))
    for method in ("svd", "cofactor"):
        built, there = sc.analyze(m, method=method), sc.analyze(placed, method=method)
        assert (there.dof, there.motion_type, there.cgk, there.mobility, there.redundant_constraints) == (
            exp.dof, exp.motion_type, exp.cgk, exp.mobility, exp.redundant_constraints)
        assert _answers(there) == _answers(built)
        for q, pq in zip(qs[1:], pqs[1:], strict=True):
            here = sc.analyze(placed, pq, method=method)
            assert _answers(here) == _answers(sc.analyze(m, q, method=method))
        b = sc.analyze_batch(placed, pqs, method=method)  # type: ignore[arg-type]
        assert _batch_answers(b) == _batch_answers(sc.analyze_batch(m, qs, method=method))  # type: ignore[arg-type]


def _displaced(rows: np.ndarray, rot: np.ndarray, shift: np.ndarray, scale: float) -> np.ndarray:
    """Screws ``rows (k, 6)`` of the model as built, as screws of the placed model:
    ``[R s; scale R s0 + t × R s]`` (a twist or a wrench alike: the moment part transforms as a moment)."""
    s, s0 = rows[:, :3] @ rot.T, scale * (rows[:, 3:] @ rot.T)
    return np.concatenate([s, s0 + np.cross(shift, s)], axis=1)


@pytest.mark.parametrize("placement", ["3 km turned", "mm, 1 m away"])
@pytest.mark.parametrize("name", ["delta", "exechon", "deployable-four-bar", "3-rps", "cable-3r"])
def test_world_screws_and_points_are_the_displaced_ones(name: str, placement: str) -> None:
    m = sc.library.LIBRARY.build(name)
    rot, shift, scale = PLACEMENTS[placement]
    placed = models.moved(m, rot, shift, scale)
    q = _closed(m)[-1]
    pq = _placed_q(m, q, scale)
    assert np.any(placed.program.origin != 0.0) and not np.any(m.program.origin)
    reach = 3000.0  # the moments of the placed model are ~3000 long: compare to their own rounding
    want_screws = unit_screws(_displaced(m.joint_screws(q), rot, shift, scale))
    np.testing.assert_allclose(placed.joint_screws(pq), want_screws, rtol=0, atol=1e-12 * reach)
    np.testing.assert_allclose(placed.joint_points(pq), scale * m.joint_points(q) @ rot.T + shift, rtol=0,
                               atol=1e-12 * reach)
    g, g0 = placed.link_displacements(pq), m.link_displacements(q)
    np.testing.assert_allclose(g[..., :3, :3], rot @ g0[..., :3, :3] @ rot.T, rtol=0, atol=1e-12)
    # T g T⁻¹ with T = (R, t) after the scaling: translation t + R (s p0) − (R g0 R^T) t
    turned = rot @ g0[..., :3, :3] @ rot.T
    want = shift + scale * g0[..., :3, 3] @ rot.T - np.einsum("lij,j->li", turned, shift)
    np.testing.assert_allclose(g[..., :3, 3], want, rtol=0, atol=1e-12 * reach)
    for method in ("svd", "cofactor"):
        a, a0 = sc.analyze(placed, pq, method=method), sc.analyze(m, q, method=method)
        np.testing.assert_allclose(a.points, scale * a0.points @ rot.T + shift, rtol=0, atol=1e-12 * reach)
        pairs = [(a.platform_twists, a0.plat_rows, "twist"),
                 (a.platform_constraints, a0.plat_con_rows, "wrench"),
                 (a.end_effector_twists, a0.ee_rows, "twist"),
                 (a.actuation.locked_twists, a0.actuation.locked_rows, "twist")]
        pairs += [(x.constraints, y.constraint_rows, "wrench") for x, y in zip(a.legs, a0.legs, strict=True)]
        pairs += [(sc.ScrewSystem(x.actuation_rows, "wrench"), y.actuation_rows, "wrench")
                  for x, y in zip(a.legs, a0.legs, strict=True)]
        for system, rows0, role in pairs:
            want_sys = sc.ScrewSystem(_displaced(rows0, rot, shift, scale), role, 1e-7)  # type: ignore[arg-type]
            assert sc.ScrewSystem(system.coords, role, 1e-7).same_as(want_sys)  # type: ignore[arg-type]


def test_the_reference_point_is_the_world_origin_near_it_and_the_rounded_centroid_far_away() -> None:
    pts = np.array([[0.0, 0.0, 0.0], [0.4, 0.0, 0.0], [0.2, 0.3, 0.1]])
    # centroid (0.2, 0.1, 0.033), extent 0.23: grid 1 (the smallest power of two >= 4 x 0.23)
    np.testing.assert_array_equal(reference_point(pts), np.zeros(3))
    np.testing.assert_array_equal(reference_point(pts + [3000.3, -7.6, 2.2]), [3000.0, -8.0, 2.0])
    np.testing.assert_array_equal(reference_point(np.array([[5.0, 6.0, 7.0]])), [5.0, 6.0, 7.0])
    for e in sc.library.LIBRARY:  # every model is built around the world origin: computed there, as before
        assert not np.any(e.build().program.origin), e.name


def test_the_frame_of_the_computation_is_local() -> None:
    placed = models.moved(sc.library.LIBRARY.build("delta"), ROTATION, 3000.0 * DIRECTION)
    prog = placed.program
    # the program's points and moments are of the mechanism's size, not 3 km
    assert np.abs(prog.points).max() < 1.0 and np.abs(prog.screws[:, 3:]).max() < 1.0
    np.testing.assert_allclose(prog.world_points(prog.points), placed.joint_points(), rtol=0, atol=1e-12)


@pytest.mark.parametrize("method", ["svd", "cofactor"])
def test_too_far_for_its_size_is_refused(method: str) -> None:
    # 0.44 across: eps 1e6 / 0.44 = 5e-10 of its size, above tol/10 = 1e-10
    m = sc.library.LIBRARY.build("delta")
    far = models.moved(m, ROTATION, 1e6 * DIRECTION)
    with pytest.raises(ValueError) as info:
        sc.analyze(far, method=method)  # type: ignore[arg-type]
    msg = str(info.value)
    assert msg.startswith("mechanism 'delta': 1e+06 from the origin") and "move it nearer" in msg
    assert "\n" not in msg
    with pytest.raises(ValueError, match="move it nearer"):
        sc.analyze_batch(far, np.zeros((1, far.nq)))
    # a looser tolerance resolves it: the answer is then the literature's
    assert sc.analyze(far, method=method, tol=1e-6).dof == 3  # type: ignore[arg-type]


def test_too_small_for_the_length_rule_is_refused() -> None:
    tiny = models.moved(sc.library.LIBRARY.build("delta"), np.eye(3), np.zeros(3), 1e-5)  # 4.4e-6 across
    with pytest.raises(ValueError) as info:
        sc.analyze(tiny)
    msg = str(info.value)
    assert msg.startswith("mechanism 'delta': it is 4.37e-06 across, below 1e-04") and "smaller unit" in msg
    assert MIN_EXTENT == 1e-4
    # one point is no length: a lone spherical joint anywhere is analysed (3R)
    lone = sc.Mechanism.serial([sc.Joint.spherical([2000.0, 0.0, 0.0])])
    assert sc.analyze(lone).motion_type == "3R"


def test_loop_gaps_are_the_same_wherever_the_mechanism_is() -> None:
    m = sc.library.LIBRARY.build("delta")
    placed = models.moved(m, ROTATION, 3000.0 * DIRECTION)
    q = np.zeros(m.nq)
    q[m.actuated_indices] = 0.02  # the hips turned, the rest not: the loops open
    gaps, there = m.loop_gaps(q), placed.loop_gaps(q)
    assert max(g.distance for g in gaps) > 1e-3
    for a, b in zip(gaps, there, strict=True):
        assert a.joint == b.joint
        assert abs(a.distance - b.distance) < 1e-9 and abs(a.angle - b.angle) < 1e-12
