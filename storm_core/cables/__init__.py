"""Cable-driven chains: cable wrenches, structure matrix, force closure, tensions (STORM Sec. III-D;
Mustafa & Agrawal, "On the force-closure analysis of n-DOF cable-driven open chains based on reciprocal
screw theory", IEEE T-RO 28(1), 2012).

Conventions (screws as in :mod:`storm_core.screws`), one numbering for the whole package and for
:class:`storm_core.Cable` and :class:`storm_core.Mechanism`:

* **Links** are numbered from the base: link ``0`` is the base, link ``k`` the body moved by joint ``k``
  (``Mechanism.link_names[k]``); **joints** ``1..n`` from the base, joint ``k`` joins link ``k − 1`` to
  link ``k``, so link ``L`` is moved by joints ``1..L``. Arrays are 0-based as always: joint ``k``'s twist
  is row ``k − 1`` of ``joint_twists (n, 6)`` and of the structure matrix.
* Cable ``i`` runs from its anchor on link ``anchor_links[i]`` (``0``, the base, by default) to its
  attachment point on link ``links[i] > anchor_links[i]``. Under unit tension it pulls its attachment
  link with the zero-pitch unit wrench ``w_i`` along the cable, from the attachment point toward the
  anchor (:func:`cable_wrench`), and its anchor link with ``−w_i``.
* Joint torques are generalized forces: the torque a wrench ``w`` on link ``L`` applies about joint
  ``j ≤ L`` is ``$_j ∘ w`` (eq. 3, the power on the unit joint twist); a revolute joint feels
  ``((p − c_j) × f) · z_j`` of a force ``f`` through ``p``, a prismatic one the force along the slide.
  A cable therefore acts on the joints between its two links, ``anchor_links[i] < j ≤ links[i]``.
* The structure matrix ``A (n, m)`` maps tensions ``t (m,)`` to the joint torques the cables apply,
  ``τ = A t`` (:func:`structure_matrix`); static equilibrium under an external wrench on link ``L``
  needs ``A t = τ_req`` (:func:`torques_for_wrench`).

On a mechanism: :meth:`storm_core.Mechanism.cable_statics`, :meth:`~storm_core.Mechanism.force_closure`,
:meth:`~storm_core.Mechanism.force_closure_batch` and :meth:`~storm_core.Mechanism.tensions`.
"""

from storm_core.cables._chain import (
    CableLayout,
    CableStatics,
    cable_layout,
    cable_statics,
    chain_force_closure,
    chain_force_closure_batch,
    chain_tensions,
)
from storm_core.cables._closure import (
    CLOSURE_MARGIN_TOL,
    BatchForceClosure,
    ClosureMethod,
    ForceClosure,
    batch_force_closure,
    force_closure,
)
from storm_core.cables._statics import cable_wrench, structure_matrix, torques_for_wrench
from storm_core.cables._tensions import (
    TENSION_FEAS_TOL,
    TensionDistribution,
    TensionMethod,
    tensions_for_torque,
    tensions_for_wrench,
)

__all__ = [
    # wrenches and the structure matrix
    "cable_wrench", "structure_matrix", "torques_for_wrench",
    # force closure
    "CLOSURE_MARGIN_TOL", "BatchForceClosure", "ClosureMethod", "ForceClosure", "batch_force_closure",
    "force_closure",
    # tension distribution
    "TENSION_FEAS_TOL", "TensionDistribution", "TensionMethod", "tensions_for_torque", "tensions_for_wrench",
    # on a mechanism
    "CableLayout", "CableStatics", "cable_layout", "cable_statics", "chain_force_closure",
    "chain_force_closure_batch", "chain_tensions",
]
