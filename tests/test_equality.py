"""Value equality (issue 12): ``==`` on screw systems and analysis results, as on screws: exact values.

A screw system equals another of the same role and tolerance with the same rows (every number; -0.0 equals
0.0), not merely the same subspace (that is ``same_as``). An analysis equals another of an equal mechanism
at the same configuration, method and tolerance: two builds of the 3-RPS analysed at q = 0 are equal, the
same mechanism at another configuration or tolerance is not.
"""

from __future__ import annotations

import numpy as np

import storm_core as sc

Z = np.array([0.0, 0.0, 1.0])


def test_screw_systems_are_equal_by_their_rows_role_and_tolerance() -> None:
    rows = np.array([[0.0, 0.0, 1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0, 1.0]])
    a = sc.ScrewSystem(rows, "twist")
    assert a == sc.ScrewSystem(rows.copy(), "twist") and hash(a) == hash(sc.ScrewSystem(rows.copy(), "twist"))
    assert a == sc.ScrewSystem(np.where(rows == 0.0, -0.0, rows), "twist")  # -0.0 == 0.0, and hashes alike
    assert hash(a) == hash(sc.ScrewSystem(np.where(rows == 0.0, -0.0, rows), "twist"))
    assert a != sc.ScrewSystem(rows, "wrench")
    assert a != sc.ScrewSystem(rows, "twist", tol=1e-6)
    # another basis of the same 2-system (the rotation about z and a screw of pitch 1 on that axis)
    other = sc.ScrewSystem(np.array([rows[0], rows[0] + rows[1]]), "twist")
    assert other != a and other.same_as(a)
    assert a != sc.ScrewSystem(rows[:1], "twist")  # a subsystem
    assert (a == "not a system") is False


def test_analyses_are_equal_for_equal_mechanisms_at_one_configuration() -> None:
    one, two = sc.library.load_mechanism("3-rps"), sc.library.load_mechanism("3-rps")
    a, b = sc.analyze(one), sc.analyze(two)
    assert one == two and a == b
    assert a.legs[0] == b.legs[0] and a.legs[0] != b.legs[1]  # leg 2 is another leg (name, rows)
    assert a.actuation == b.actuation
    assert (a.dof, a.motion_type) == (3, "1T2R")  # Hunt 1983
    q = np.zeros(one.nq)
    q[one.actuated_indices] = 0.01  # all three slides out by 1 cm: the platform rises, still closed
    moved = sc.analyze(one, one.close(q).q)
    assert moved != a and moved.dof == a.dof
    assert sc.analyze(one, tol=1e-6) != a
