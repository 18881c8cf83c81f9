"""storm_core: screw theory for robot mechanisms (the math; no MuJoCo).

Convention (stated once, in :mod:`storm_core.screws._convention`): a screw is ``[s; r × s + h s]``
(STORM eq. 1); twists ``[ω; v]``, wrenches ``[f; m]``; infinite pitch ``[0; s]``; the
reciprocal product is ``a ∘ b = a[:3]·b[3:] + a[3:]·b[:3]`` (eq. 3).

The names a user needs are here: screws, joints and mechanisms, :func:`load` (a registered model by name
or a file of any format), the analyses and the cable computations. Everything else is in the
subpackages: :mod:`storm_core.screws` (screw systems, reciprocals, descriptions),
:mod:`storm_core.mechanism` (kinematics, graphs), :mod:`storm_core.analysis`, :mod:`storm_core.cables`,
:mod:`storm_core.io` (the format-specific readers and writers, export) and :mod:`storm_core.library`
(the registry of models and the paper's worked examples).
"""

from storm_core import analysis, cables, io, library, mechanism, screws
from storm_core._load import load
from storm_core.analysis import Analysis, BatchAnalysis, LegAnalysis, analyze, analyze_batch
from storm_core.cables import (
    ForceClosure,
    TensionDistribution,
    batch_force_closure,
    force_closure,
    structure_matrix,
    tensions_for_torque,
    tensions_for_wrench,
)
from storm_core.io import save_mechanism
from storm_core.library import library_names
from storm_core.mechanism import (
    Cable,
    Coupling,
    GraphAnalysis,
    Joint,
    JointGraph,
    Leg,
    Mechanism,
    SubLoop,
    analyze_graph,
)
from storm_core.screws import (
    DEFAULT_RTOL,
    Screw,
    ScrewKind,
    ScrewSystem,
    Twist,
    Wrench,
    is_reciprocal,
    reciprocal_product,
)

__all__ = [
    # screws (STORM Sec. II-B..D)
    "DEFAULT_RTOL", "Screw", "ScrewKind", "ScrewSystem", "Twist", "Wrench", "is_reciprocal",
    "reciprocal_product",
    # mechanisms, and the one way to get one
    "Cable", "Coupling", "Joint", "Leg", "Mechanism", "SubLoop", "library_names", "load", "save_mechanism",
    # analysis (Sec. II-E, III)
    "Analysis", "BatchAnalysis", "LegAnalysis", "analyze", "analyze_batch",
    "GraphAnalysis", "JointGraph", "analyze_graph",
    # cables (Sec. III-D)
    "ForceClosure", "TensionDistribution", "batch_force_closure", "force_closure", "structure_matrix",
    "tensions_for_torque", "tensions_for_wrench",
    # the subpackages
    "analysis", "cables", "io", "library", "mechanism", "screws",
]
