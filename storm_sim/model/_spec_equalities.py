"""The loop closures and joint couplings of a model as ``mujoco.MjSpec`` equalities.

A leg (or sub-loop branch) that ends in an unactuated S closes with a ``connect`` at the joint centre;
any other closes with a ``weld`` of its closing body onto the link it ends on. MuJoCo's weld puts body1's
point ``relpose.pos`` on body2's point ``anchor`` and body2's frame on body1's frame turned by
``relpose.quat``: both points are the closure point and the frames are aligned at the reference. A helical
joint's slide follows its hinge through a joint equality ``slide = pitch · hinge`` (STORM Table I).
"""

from __future__ import annotations

import mujoco

from storm_sim.model._plan import _Plan


def equalities(spec: mujoco.MjSpec, plan: _Plan) -> None:
    """Add the closures and helical couplings of ``plan`` to ``spec`` (solver settings: the defaults)."""
    body = mujoco.mjtObj.mjOBJ_BODY
    for cl in plan.closures:
        eq = spec.add_equality(name=cl.name, name1=cl.body1, name2=cl.body2, objtype=body)
        data = list(eq.data)
        if cl.kind == "connect":
            eq.type = mujoco.mjtEq.mjEQ_CONNECT
            data[0:3] = cl.point - plan.origin(cl.body1)
        else:
            eq.type = mujoco.mjtEq.mjEQ_WELD
            data[0:3] = cl.point - plan.origin(cl.body2)
            data[3:10] = [*(cl.point - plan.origin(cl.body1)), 1.0, 0.0, 0.0, 0.0]
        eq.data = data
    for name, slide, hinge, pitch in plan.couplings:
        eq = spec.add_equality(name=name, type=mujoco.mjtEq.mjEQ_JOINT, name1=slide, name2=hinge,
                               objtype=mujoco.mjtObj.mjOBJ_JOINT)
        data = list(eq.data)
        data[0:5] = [0.0, float(pitch), 0.0, 0.0, 0.0]
        eq.data = data
