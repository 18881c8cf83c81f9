"""Cable force closure in simulation (issue 4; STORM Sec. III-D, Mustafa & Agrawal 2012).

Tensions from storm_core (``tensions_for_wrench``) hold the library's 2R and 3R cable chains against
random external wrenches in MuJoCo (gravity off: it acts along the joint axes of these planar chains);
a layout with a cable removed gives way the way the analysis says. Moment arms by hand: the torque about
joint j (axis z through c_j) of a unit force u through p is ((p − c_j) × u) · z.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from storm_core import force_closure
from storm_core.library import load_mechanism
from storm_sim import SimMechanism, build_sim
from storm_sim.validation import cable_checks, give_way, hold_wrench, random_wrenches
from storm_sim.validation import unresisted_direction as unresisted


@pytest.fixture(scope="module", params=["cable-2r", "cable-3r"])
def chain(request: pytest.FixtureRequest) -> SimMechanism:
    return build_sim(load_mechanism(request.param))


def test_structure_matrix_of_cable_2r_by_hand() -> None:
    """cable-2r at q = 0: joints at (0,0) and (0.4,0); cables (anchor → attachment) c1 (−0.1,0.3)→(0.25,0)
    and c2 (−0.1,−0.3)→(0.25,0) on link 1, c3 (0.8,0.35)→(0.6,0) and c4 (0.8,−0.35)→(0.6,0) on link 2."""
    a = load_mechanism("cable-2r").cable_statics().structure
    s1 = 0.3 / math.hypot(0.35, 0.3)  # c1: u = (−0.35, 0.3)/0.461; τ0 = 0.25 · u_y
    s3 = 0.35 / math.hypot(0.2, 0.35)  # c3: u = (0.2, 0.35)/0.403; τ0 = 0.6 u_y, τ1 = 0.2 u_y
    hand = np.array([[0.25 * s1, -0.25 * s1, 0.6 * s3, -0.6 * s3],
                     [0.0, 0.0, 0.2 * s3, -0.2 * s3]])
    np.testing.assert_allclose(a, hand, atol=1e-12)
    assert force_closure(a).force_closed


def test_random_wrenches_are_held_with_positive_bounded_tensions(chain: SimMechanism) -> None:
    sim = chain
    mech = sim.mechanism
    top = float(sim.model.actuator_ctrlrange[:, 1].min())
    loads, links = random_wrenches(mech, 5, seed=11, force=0.05 * top)
    for w, link in zip(loads, links, strict=True):
        hold = hold_wrench(sim, w, int(link), t_min=0.5, t_max=top, seconds=0.5)
        assert hold.feasible
        assert np.all(hold.tensions >= 0.5 - 1e-9) and np.all(hold.tensions <= top + 1e-9)
        # the motors pull with exactly the commanded tensions (actuatorfrc sensors)
        np.testing.assert_allclose(hold.sensed, hold.tensions, rtol=1e-9, atol=1e-9)
        # the chain stays put, while the same wrench alone swings it
        assert hold.free_speed > 0.01 and hold.free_drift > 1e-3
        assert hold.max_speed < 1e-9 and hold.drift < 1e-9
        assert hold.held


def test_cable_2r_without_c4_gives_way_counter_clockwise_at_the_elbow() -> None:
    """Without c4 the only cable on link 2 is c3, whose elbow moment is 0.2 · 0.35/|(0.2, 0.35)| > 0
    (counter-clockwise): no tension gives a clockwise elbow torque, so a counter-clockwise load on link 2
    cannot be resisted and the elbow gives way counter-clockwise (+)."""
    sim = build_sim(load_mechanism("cable-2r"))
    way = give_way(sim, "c4")
    assert not way.force_closed and way.reason is not None
    np.testing.assert_allclose(way.direction, [0.0, 1.0], atol=1e-9)
    assert way.link == 2
    assert way.observed[1] > 0 and way.torque_cosine > 0.999
    assert way.displacement[1] > 0.1  # the elbow turns counter-clockwise
    assert way.held_drift < 1e-9  # with all four cables the same load is held
    assert way.agrees


def test_every_single_cable_removal_agrees(chain: SimMechanism) -> None:
    sim = chain
    mech = sim.mechanism
    for i in range(len(mech.cables)):
        way = give_way(sim, i)
        assert way.agrees, (way.removed, way.direction, way.displacement)
        if not way.force_closed:
            a = mech.cable_statics().structure
            keep = [k for k in range(len(mech.cables)) if k != i]
            # y = −direction: no cable of the reduced layout has a positive torque component along it
            assert np.all((-way.direction) @ a[:, keep] <= 1e-12)


def test_cable_3r_without_c1_is_still_force_closed_and_holds() -> None:
    """Four cables on a planar 3R chain (m = 4 = n + 1) can still be force-closed: the analysis says so and
    the simulation holds the load."""
    sim = build_sim(load_mechanism("cable-3r"))
    way = give_way(sim, "c1")
    assert way.force_closed and np.all(way.direction == 0)
    assert float(np.abs(way.displacement).max()) < 1e-9


def test_unresisted_direction_of_a_full_layout_is_none() -> None:
    a = load_mechanism("cable-3r").cable_statics().structure
    assert unresisted(a) is None
    assert unresisted(a[:, :3]) is not None  # three cables for three joints can never be force-closed


def test_cable_checks_for_storm_validate(chain: SimMechanism) -> None:
    hold, way = cable_checks(chain, seed=2, wrenches=2, seconds=0.3)
    assert hold.name == "hold" and hold.passed, hold.observed
    assert way.name == "give-way" and way.passed, way.observed


def test_bad_input_is_a_value_error() -> None:
    sim = build_sim(load_mechanism("cable-2r"))
    with pytest.raises(ValueError, match="removed: no cable 'c9'"):
        give_way(sim, "c9")
    with pytest.raises(ValueError, match="link: must be in 1..2"):
        hold_wrench(sim, np.zeros(6), 3)
    with pytest.raises(ValueError, match="expected a serial chain with cables"):
        load_mechanism("four-bar").cable_statics()


def test_cables_between_links_are_anchored_on_the_link_in_simulation() -> None:
    """A 2R chain held by two base cables on link 1 and two cables from link 1 to link 2 (the layout of
    tests/test_cable_chain.py, force-closed with margin 1/2). In the MuJoCo model the anchor sites of the
    link-to-link cables ride on link 1's body, so their tendons move with it; storm_core's tensions hold a
    load on link 2 while the same load alone swings the chain."""
    from storm_core import Cable, Joint, Mechanism

    z = (0.0, 0.0, 1.0)
    joints = [Joint.revolute((0.0, 0.0, 0.0), z), Joint.revolute((1.0, 0.0, 0.0), z)]
    cables = [Cable((0.2, 0.4, 0.0), (0.5, 0.0, 0.0), link=1, name="b1"),
              Cable((0.8, -1.0, 0.0), (0.8, 0.0, 0.0), link=1, name="b2"),
              Cable((1.2, 0.4, 0.0), (1.5, 0.0, 0.0), link=2, name="l1", anchor_link=1),
              Cable((1.2, -0.4, 0.0), (1.5, 0.0, 0.0), link=2, name="l2", anchor_link=1)]
    mech = Mechanism.serial(joints, cables=cables, name="linked-2r")
    assert mech.force_closure().force_closed
    sim = build_sim(mech)
    model = sim.model
    link1 = mech.link_names[1]
    for name in ("l1", "l2"):
        site = model.site(f"{name}:anchor")
        assert model.body(int(site.bodyid[0])).name == link1
    assert model.body(int(model.site("b1:anchor").bodyid[0])).name == "world"
    # the anchors move with link 1: the tendon of l1 at q = (0.5, 0) runs between the moved points
    q = np.array([0.5, 0.0])
    data = sim.make_data(q)
    statics = mech.cable_statics(q)
    np.testing.assert_allclose(data.site("l1:anchor").xpos, statics.anchors[2], atol=1e-9)
    np.testing.assert_allclose(data.site("l1:attachment").xpos, statics.attachments[2], atol=1e-9)
    hold = hold_wrench(sim, [0.0, 0.0, 0.0, 0.0, 0.0, 0.2], 2, t_min=0.5, seconds=0.5)
    assert hold.feasible and hold.held
    assert hold.free_speed > 0.01 and hold.max_speed < 1e-9
    # read back from the MuJoCo model: the tendons between two links are cables anchored on the lower one
    from storm_sim.model import mechanism_from_mujoco

    back = mechanism_from_mujoco(sim.model, sim.make_data())
    assert [(c.name, c.link, c.anchor_link) for c in back.cables] == [
        ("b1", 1, 0), ("b2", 1, 0), ("l1", 2, 1), ("l2", 2, 1)]
    for c, original in zip(back.cables, mech.cables, strict=True):
        np.testing.assert_allclose(c.anchor, original.anchor, atol=1e-9)
        np.testing.assert_allclose(c.attachment, original.attachment, atol=1e-9)
    np.testing.assert_allclose(back.cable_statics().structure, mech.cable_statics().structure, atol=1e-9)
