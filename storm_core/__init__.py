"""storm_core: screw theory for robot mechanisms (the math; no MuJoCo).

Convention (stated once, in :mod:`storm_core._convention`): a screw is ``[s; r × s + h s]``
(STORM eq. 1); twists ``[ω; v]``, wrenches ``[f; m]``; infinite pitch ``[0; s]``; the
reciprocal product is ``a ∘ b = a[:3]·b[3:] + a[3:]·b[:3]`` (eq. 3).
"""

from ._convention import DELTA as DELTA
from ._convention import SWAP as SWAP
from ._exact import ExactReciprocal as ExactReciprocal
from ._exact import exact_reciprocal as exact_reciprocal
from ._examples import WorkedExample as WorkedExample
from ._examples import worked_examples as worked_examples
from ._examples import worked_examples_report as worked_examples_report
from ._geometry import Reciprocity as Reciprocity
from ._geometry import ScrewPairGeometry as ScrewPairGeometry
from ._geometry import geometric_reciprocity as geometric_reciprocity
from ._geometry import pair_geometry as pair_geometry
from ._rank import DEFAULT_RTOL as DEFAULT_RTOL
from ._rank import RankDecision as RankDecision
from ._screw import SCREW_RTOL as SCREW_RTOL
from ._screw import Screw as Screw
from ._screw import ScrewKind as ScrewKind
from ._screw import Twist as Twist
from ._screw import Wrench as Wrench
from ._screw import adjoint as adjoint
from ._screw import is_reciprocal as is_reciprocal
from ._screw import reciprocal_product as reciprocal_product
from ._screw import skew as skew
from ._system import BatchReciprocal as BatchReciprocal
from ._system import ScrewSystem as ScrewSystem
from ._system import batch_reciprocal as batch_reciprocal

__all__ = [
    "DELTA", "SWAP", "DEFAULT_RTOL", "SCREW_RTOL",
    "Screw", "Twist", "Wrench", "ScrewKind", "ScrewSystem", "BatchReciprocal", "RankDecision",
    "ExactReciprocal", "Reciprocity", "ScrewPairGeometry", "WorkedExample",
    "adjoint", "skew", "reciprocal_product", "is_reciprocal", "batch_reciprocal", "exact_reciprocal",
    "geometric_reciprocity", "pair_geometry", "worked_examples", "worked_examples_report",
]
