"""Screws, twists and wrenches; screw systems, their reciprocals and rank decisions (STORM Sec. II-B..D).

Convention (:mod:`storm_core.screws._convention`): a screw is ``[s; r × s + h s]`` (eq. 1), twists
``[ω; v]``, wrenches ``[f; m]``, infinite pitch ``[0; s]``; reciprocal product ``a ∘ b`` of eq. 3.
"""

from storm_core._tolerances import ANALYSIS_RTOL_RANGE, DEFAULT_RTOL, NEAR_SINGULAR_FACTOR
from storm_core.screws._classify import KINDS, SystemType, TypeMargin, classify_batch, classify_system
from storm_core.screws._convention import CROSS9, DELTA, SWAP, cross, reciprocal_product_array
from storm_core.screws._describe import ScrewDescription, describe_screw, describe_system
from storm_core.screws._exact import ExactReciprocal, exact_reciprocal
from storm_core.screws._geometry import Reciprocity, ScrewPairGeometry, geometric_reciprocity, pair_geometry
from storm_core.screws._principal import PrincipalScrews, principal_screws
from storm_core.screws._rank import RankDecision, unit_screws, written_precision
from storm_core.screws._screw import (
    SCREW_RTOL,
    Screw,
    ScrewKind,
    Twist,
    Wrench,
    adjoint,
    is_reciprocal,
    reciprocal_product,
    skew,
)
from storm_core.screws._system import BatchReciprocal, ScrewSystem, batch_reciprocal

__all__ = [
    # the convention
    "CROSS9", "DELTA", "SWAP", "cross", "reciprocal_product_array",
    # screws and their products
    "SCREW_RTOL", "Screw", "ScrewKind", "Twist", "Wrench", "adjoint", "is_reciprocal", "reciprocal_product",
    "skew",
    # pairs of screws
    "Reciprocity", "ScrewPairGeometry", "geometric_reciprocity", "pair_geometry",
    # screw systems, reciprocals and rank decisions
    "ANALYSIS_RTOL_RANGE", "DEFAULT_RTOL", "NEAR_SINGULAR_FACTOR", "RankDecision", "unit_screws",
    "written_precision", "BatchReciprocal", "ScrewSystem", "batch_reciprocal", "ExactReciprocal",
    "exact_reciprocal",
    # described screws
    "ScrewDescription", "describe_screw", "describe_system",
    # screw-system geometry: principal screws and named types (Sec. II-D, Table III)
    "PrincipalScrews", "principal_screws", "KINDS", "SystemType", "TypeMargin", "classify_system",
    "classify_batch",
]
