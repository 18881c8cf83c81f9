"""Cable statics, force closure and tensions called on a Mechanism (issue 12), with cables anchored on any
link, and the one link numbering of storm_core.cables (link 0 the base, link k moved by joint k).

Planar moment arms by hand: the torque about joint j (axis z through c_j) of a unit force u through p is
((p − c_j) × u) · z = (p − c_j)_x u_y − (p − c_j)_y u_x.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from storm_core import Cable, Joint, Mechanism, Screw, force_closure, structure_matrix, tensions_for_torque
from storm_core.cables import torques_for_wrench
from storm_core.library import load_mechanism

pytestmark = pytest.mark.numerics

Z = (0.0, 0.0, 1.0)


def planar_3r(cables: list[Cable]) -> Mechanism:
    """Joints 1, 2, 3 about z at (0, 0), (1, 0), (2, 0): link 1 from joint 1 to joint 2, link 2 to joint 3."""
    joints = [Joint.revolute((float(x), 0.0, 0.0), Z) for x in (0, 1, 2)]
    return Mechanism.serial(joints, cables=cables, name="planar-3r")


# The cable between links 1 and 2: anchor (0.7, 0.8) on link 1, attachment (1.3, 0) on link 2 (both at the
# reference); d = (−0.6, 0.8), |d| = 1, u = (−0.6, 0.8).
BETWEEN = Cable((0.7, 0.8, 0.0), (1.3, 0.0, 0.0), link=2, name="between", anchor_link=1)


def test_a_cable_between_links_1_and_2_loads_only_joint_2_by_hand() -> None:
    """At the reference: on link 2 the cable pulls with u through (1.3, 0), on link 1 with −u through
    (0.7, 0.8). Joint 1 moves both links: (1.3·0.8) − (0.7·0.8 − 0.8·(−0.6)) = 1.04 − 1.04 = 0. Joint 2 moves
    link 2 only: (1.3 − 1)·0.8 = 0.24. Joint 3 moves neither: 0."""
    mech = planar_3r([BETWEEN])
    statics = mech.cable_statics()
    np.testing.assert_allclose(statics.structure[:, 0], [0.0, 0.24, 0.0], atol=1e-15)
    np.testing.assert_allclose(statics.wrenches[0, :3], [-0.6, 0.8, 0.0], atol=1e-15)
    np.testing.assert_array_equal(statics.links, [2])
    np.testing.assert_array_equal(statics.anchor_links, [1])
    # the same column from the free functions: the wrench on link 2 and −wrench on link 1, summed by hand
    twists = Screw.revolute(np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]]), Z)
    on_2 = -torques_for_wrench(twists, statics.wrenches[0], 2)  # the torques the pull applies
    on_1 = torques_for_wrench(twists, statics.wrenches[0], 1)  # ... and its reaction on link 1
    np.testing.assert_allclose(on_2 + on_1, [0.0, 0.24, 0.0], atol=1e-15)
    np.testing.assert_allclose(structure_matrix(twists, statics.wrenches, [2], [1])[:, 0], [0.0, 0.24, 0.0],
                               atol=1e-15)


def test_a_cable_between_links_moves_with_both_links_by_hand() -> None:
    """q = (π/2, −π/2, 0.3): link 1 turned by 90° about the origin, so joint 2 is at (0, 1) and the anchor
    at R(90°)(0.7, 0.8) = (−0.8, 0.7); link 2 turned by 0 in all, so the attachment is at (0, 1) + (0.3, 0)
    = (0.3, 1). d = (−1.1, −0.3), |d| = √1.3: joint 2 feels 0.3·(−0.3)/√1.3, joints 1 and 3 nothing."""
    mech = planar_3r([BETWEEN])
    q = np.array([math.pi / 2, -math.pi / 2, 0.3])
    statics = mech.cable_statics(q)
    np.testing.assert_allclose(statics.anchors[0], [-0.8, 0.7, 0.0], atol=1e-15)
    np.testing.assert_allclose(statics.attachments[0], [0.3, 1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(statics.structure[:, 0], [0.0, -0.09 / math.sqrt(1.3), 0.0], atol=1e-15)


def test_link_anchored_cables_make_a_force_closed_chain_with_hand_tensions() -> None:
    """A 2R chain (joints at (0, 0) and (1, 0)) with two base cables on link 1 and two cables from link 1 to
    link 2. Link 1: (0.5, 0) → (0.2, 0.4), u = (−0.6, 0.8): τ1 = 0.4; (0.8, 0) → (0.8, −1): τ1 = −0.8.
    Link 1 → link 2: (1.5, 0) → (1.2, 0.4) on link 1, u = (−0.6, 0.8): τ2 = 0.5·0.8 = 0.4; (1.5, 0) →
    (1.2, −0.4), u = (−0.6, −0.8): τ2 = −0.4; neither loads joint 1. A = [[0.4, −0.8, 0, 0], [0, 0, 0.4,
    −0.4]]: null vectors (2a, a, b, b), whose min/max is at most 1/2 (reached for a ≤ b ≤ 2a)."""
    joints = [Joint.revolute((0.0, 0.0, 0.0), Z), Joint.revolute((1.0, 0.0, 0.0), Z)]
    cables = [Cable((0.2, 0.4, 0.0), (0.5, 0.0, 0.0), link=1),
              Cable((0.8, -1.0, 0.0), (0.8, 0.0, 0.0), link=1),
              Cable((1.2, 0.4, 0.0), (1.5, 0.0, 0.0), link=2, anchor_link=1),
              Cable((1.2, -0.4, 0.0), (1.5, 0.0, 0.0), link=2, anchor_link=1)]
    mech = Mechanism.serial(joints, cables=cables)
    a = mech.cable_statics().structure
    np.testing.assert_allclose(a, [[0.4, -0.8, 0.0, 0.0], [0.0, 0.0, 0.4, -0.4]], atol=1e-15)
    fc = mech.force_closure()
    assert fc.force_closed and fc.margin == pytest.approx(0.5, abs=1e-12)
    v = fc.null_vector
    assert v.max() == pytest.approx(1.0) and v.min() == pytest.approx(0.5, abs=1e-12)
    assert v[0] == pytest.approx(2 * v[1], abs=1e-12) and v[2] == pytest.approx(v[3], abs=1e-12)
    # a couple of 0.2 N m about z on link 2 needs τ = (−0.2, −0.2): with t ≥ 1, row 2 gives t3 = t2 + 0.5
    # and row 1 t0 = 2 t1 − 0.5; the least total (t1 = t2 = 1) is t = (1.5, 1, 1, 1.5)
    dist = mech.tensions([0, 0, 0, 0, 0, 0.2], 2, t_min=1.0, t_max=10.0)
    np.testing.assert_allclose(dist.require(), [1.5, 1.0, 1.0, 1.5], atol=1e-12)


def test_one_link_numbering_across_cable_structure_matrix_torques_and_tensions() -> None:
    """Link k is ``link_names[k]`` (0 the base) and the body joint k moves: a cable on ``link=k``, the
    ``links`` of structure_matrix, the ``link`` of torques_for_wrench and of Mechanism.tensions all say k.
    cable-2r: the elbow (joint 2) sits at (0.4, 0); a downward 1 N force at (0.6, 0) on link 2 needs the
    torques (0.6, 0.2) about joints 1 and 2; the same force on link 1 needs (0.6, 0)."""
    mech = load_mechanism("cable-2r")
    assert [c.link for c in mech.cables] == [1, 1, 2, 2]
    assert len(mech.link_names) == 3  # the base, link 1, link 2
    statics = mech.cable_statics()
    np.testing.assert_array_equal(statics.links, [1, 1, 2, 2])
    np.testing.assert_array_equal(statics.coordinate_links, [1, 2])
    by_links = structure_matrix(statics.twists, statics.wrenches, [1, 1, 2, 2])
    np.testing.assert_allclose(statics.structure, by_links, atol=1e-15)
    load = Screw.force([0.6, 0.0, 0.0], [0.0, -1.0, 0.0]).coords
    np.testing.assert_allclose(torques_for_wrench(statics.twists, load, 2), [0.6, 0.2], atol=1e-15)
    np.testing.assert_allclose(statics.torques_for_wrench(load, 2), [0.6, 0.2], atol=1e-15)
    np.testing.assert_allclose(statics.torques_for_wrench(load, 1), [0.6, 0.0], atol=1e-15)
    dist = mech.tensions(load, 2, t_min=0.5, t_max=50.0)
    np.testing.assert_allclose(statics.structure @ dist.require(), [0.6, 0.2], atol=1e-9)


@pytest.mark.parametrize("name", ["cable-2r", "cable-3r"])
def test_mechanism_methods_agree_with_the_free_functions(name: str) -> None:
    mech = load_mechanism(name)
    q = 0.1 * np.arange(1, mech.nq + 1)
    statics = mech.cable_statics(q)
    fc = mech.force_closure(q)
    ref = force_closure(statics.structure, method="lp")
    assert fc.force_closed == ref.force_closed and fc.margin == pytest.approx(ref.margin, abs=1e-9)
    wrench = np.array([0.3, -0.2, 0.0, 0.0, 0.0, 0.05])
    dist = mech.tensions(wrench, mech.nq, q, t_min=0.5, t_max=50.0)
    tau = statics.torques_for_wrench(wrench, mech.nq)
    lp = tensions_for_torque(statics.structure, tau, 0.5, 50.0, method="lp")
    assert bool(dist.feasible) and bool(lp.feasible)
    assert float(dist.tensions.sum()) == pytest.approx(float(lp.tensions.sum()), abs=1e-7)


@pytest.mark.parametrize("name", ["cable-2r", "cable-3r"])
def test_batched_over_configurations(name: str) -> None:
    """force_closure_batch and tensions over K configurations equal the one-configuration calls."""
    mech = load_mechanism(name)
    rng = np.random.default_rng(5)
    qs = rng.uniform(-0.8, 0.8, (7, mech.nq))
    batch = mech.force_closure_batch(qs)
    assert len(batch) == 7
    wrenches = 0.2 * rng.standard_normal((7, 6))
    links = rng.integers(1, mech.nq + 1, 7)
    dist = mech.tensions(wrenches, links, qs, t_min=0.1, t_max=50.0)
    assert dist.tensions.shape == (7, len(mech.cables))
    for k in range(7):
        one = mech.force_closure(qs[k])
        assert batch.result(k).force_closed == one.force_closed
        assert batch.margins[k] == pytest.approx(one.margin, abs=1e-12)
        single = mech.tensions(wrenches[k], int(links[k]), qs[k], t_min=0.1, t_max=50.0)
        assert bool(dist.feasible[k]) == bool(single.feasible)
        np.testing.assert_allclose(dist.tensions[k], single.tensions, atol=1e-9)


def test_bad_input_is_a_one_line_error() -> None:
    with pytest.raises(ValueError, match="^cable 'c': anchor_link: must be in 0..1 .* got 2$"):
        Cable((0.0, 1.0, 0.0), (1.0, 0.0, 0.0), link=2, name="c", anchor_link=2)
    with pytest.raises(ValueError, match="^cable: anchor_link: expected a link index"):
        Cable((0.0, 1.0, 0.0), (1.0, 0.0, 0.0), link=2, anchor_link=0.5)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="expected a serial chain with cables"):
        load_mechanism("four-bar").force_closure()
    mech = load_mechanism("cable-2r")
    with pytest.raises(ValueError, match=r"^qs: expected shape \(N, 2\)"):
        mech.force_closure_batch(np.zeros(2))
    with pytest.raises(ValueError, match="use force_closure_batch for a batch"):
        mech.force_closure(np.zeros((3, 2)))
    with pytest.raises(ValueError, match=r"^link: expected link indices in 1..2, got 3"):
        mech.tensions(np.zeros(6), 3, t_max=10.0)
    with pytest.raises(ValueError, match=r"^link: expected link indices in 1..2, got 0"):
        mech.tensions(np.zeros(6), 0, t_max=10.0)


def test_a_link_anchored_cable_round_trips_through_the_mechanism_xml() -> None:
    from storm_core.io import mechanism_from_xml, mechanism_to_xml

    mech = planar_3r([BETWEEN, Cable((0.5, -1.0, 0.0), (0.5, 0.0, 0.0), link=1, name="base")])
    text = mechanism_to_xml(mech)
    assert 'anchor_link="1"' in text and text.count("anchor_link") == 1  # the base default is not written
    back = mechanism_from_xml(text)
    assert back.cables == mech.cables
    with pytest.raises(ValueError, match="anchor_link: expected a link index, got 'one'"):
        mechanism_from_xml(text.replace('anchor_link="1"', 'anchor_link="one"'))


def test_a_cable_of_zero_length_at_q_is_a_one_line_error() -> None:
    """Anchor and attachment at the same point of the elbow (joint 2 at (1, 0)): no cable direction."""
    mech = planar_3r([Cable((1.0, 0.0, 0.0), (1.0, 0.0, 0.0), link=2, name="z", anchor_link=1)])
    with pytest.raises(ValueError, match="^mechanism 'planar-3r': cable 'z' has zero length at q$"):
        mech.cable_statics(np.array([0.3, -0.2, 0.0]))


@pytest.mark.parametrize("name", ["cable-2r", "cable-3r"])
def test_one_configuration_statics_by_the_kernel_equal_the_batched_path(name: str) -> None:
    """One configuration runs the compiled kernel (storm_core/analysis/_kernel_kin.c), a batch the numpy
    path: the same statics, also for the chain moved 3 km away (a program frame off the world origin) and
    with a cable anchored on a link."""
    import mechanism_models as models
    from scipy.spatial.transform import Rotation

    from storm_core.analysis._single import kernel_available

    base = load_mechanism(name)
    far = models.moved(base, Rotation.random(random_state=2).as_matrix(), np.array([2400.0, 1800.0, -600.0]))
    anchored = planar_3r([BETWEEN, Cable((0.5, -1.0, 0.0), (0.5, 0.0, 0.0), link=1, name="base")])
    assert far.program.origin.any()  # the moved chain computes in a frame off the world origin
    rng = np.random.default_rng(3)
    for mech in (base, far, anchored):
        for q in rng.uniform(-1.0, 1.0, (5, mech.nq)):
            one, batch = mech.cable_statics(q), mech.cable_statics(q[None])
            # end points to rounding of their size L; a cable direction from two of them (length ~1) to
            # L eps, so a moment p x u (and a structure entry) to L^2 eps
            scale = max(1.0, float(np.abs(batch.attachments).max()))
            for field, atol in (("twists", 1e-12 * scale), ("anchors", 1e-12 * scale),
                                ("attachments", 1e-12 * scale), ("wrenches", 1e-14 * scale**2),
                                ("structure", 1e-14 * scale**2)):
                np.testing.assert_allclose(getattr(one, field), getattr(batch, field)[0], rtol=1e-12,
                                           atol=atol, err_msg=field)
    assert kernel_available()  # (else both ran the numpy path: test_the_compiled_kernel_is_installed fails)


@pytest.mark.parametrize("name", ["cable-2r", "cable-3r"])
def test_one_system_force_closure_and_tensions_by_the_kernel_equal_the_batched_path(name: str) -> None:
    """One structure matrix runs the compiled kernel (_kernel_cables.c: unit rows, rank, null space, the
    closed-form positive null vector; the exact least-tension vertex), a batch the numpy path: the same
    decisions, margins and tensions at random configurations (where the best null vector is not unique
    the two may pick different ones of the same margin)."""
    from storm_core import batch_force_closure
    from storm_core.analysis._single import kernel_available

    mech = load_mechanism(name)
    rng = np.random.default_rng(11)
    closed = feasible = 0
    for q in rng.uniform(-1.5, 1.5, (150, mech.nq)):
        statics = mech.cable_statics(q)
        one, batch = force_closure(statics.structure), batch_force_closure(statics.structure[None]).result(0)
        assert (one.force_closed, one.rank, one.reason) == (batch.force_closed, batch.rank, batch.reason)
        assert one.margin == pytest.approx(batch.margin, abs=1e-12)
        assert one.rank_decision.smallest_kept == pytest.approx(batch.rank_decision.smallest_kept, abs=1e-12)
        np.testing.assert_allclose(statics.structure @ one.null_vector, 0.0, atol=1e-9)
        closed += one.force_closed
        tau = statics.torques_for_wrench(0.3 * rng.standard_normal(6), int(rng.integers(1, mech.nq + 1)))
        single = tensions_for_torque(statics.structure, tau, 0.1, 50.0)
        stacked = tensions_for_torque(statics.structure[None], tau[None], 0.1, 50.0)
        assert bool(single.feasible) == bool(stacked.feasible[0])
        if bool(single.feasible):
            np.testing.assert_allclose(single.tensions, stacked.tensions[0], atol=1e-9)
            assert float(single.residual) <= 1e-9
            feasible += 1
    assert closed > 10 and feasible > 10  # both outcomes are exercised
    assert kernel_available()


@pytest.mark.parametrize("name", ["cable-2r", "cable-3r"])
def test_without_the_kernel_one_configuration_takes_the_numpy_path(name: str, monkeypatch: pytest.MonkeyPatch
                                                                   ) -> None:
    """An install without a C compiler: the statics, force closure and tensions of one configuration by the
    numpy code, the same as the kernel's."""
    from storm_core.analysis import _single

    mech = load_mechanism(name)
    q = 0.1 * np.arange(1, mech.nq + 1)
    wrench = np.array([0.3, -0.2, 0.0, 0.0, 0.0, 0.05])
    fc, statics = mech.force_closure(q), mech.cable_statics(q)
    dist = mech.tensions(wrench, mech.nq, q, t_min=0.5, t_max=50.0)
    monkeypatch.setattr(_single, "_HAVE_KERNEL", False)
    mech = load_mechanism(name)  # a fresh program: nothing remembered from the kernel's run
    np.testing.assert_allclose(mech.cable_statics(q).structure, statics.structure, atol=1e-12)
    plain = mech.force_closure(q)
    assert (plain.force_closed, plain.rank) == (fc.force_closed, fc.rank)
    assert plain.margin == pytest.approx(fc.margin, abs=1e-12)
    plain_dist = mech.tensions(wrench, mech.nq, q, t_min=0.5, t_max=50.0)
    np.testing.assert_allclose(plain_dist.tensions, dist.tensions, atol=1e-9)
