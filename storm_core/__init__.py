"""storm_core: screw theory for robot mechanisms (the math; no MuJoCo).

Convention (stated once, in :mod:`storm_core._convention`): a screw is ``[s; r × s + h s]``
(STORM eq. 1); twists ``[ω; v]``, wrenches ``[f; m]``; infinite pitch ``[0; s]``; the
reciprocal product is ``a ∘ b = a[:3]·b[3:] + a[3:]·b[:3]`` (eq. 3).
"""

from ._analysis import ActuationAnalysis as ActuationAnalysis
from ._analysis import Analysis as Analysis
from ._analysis import BatchAnalysis as BatchAnalysis
from ._analysis import LegAnalysis as LegAnalysis
from ._analysis import analyze as analyze
from ._analysis import analyze_batch as analyze_batch
from ._analysis import cgk_count as cgk_count
from ._analysis import motion_type as motion_type
from ._cables import CLOSURE_MARGIN_TOL as CLOSURE_MARGIN_TOL
from ._cables import TENSION_FEAS_TOL as TENSION_FEAS_TOL
from ._cables import BatchForceClosure as BatchForceClosure
from ._cables import ForceClosure as ForceClosure
from ._cables import TensionDistribution as TensionDistribution
from ._cables import batch_force_closure as batch_force_closure
from ._cables import cable_wrench as cable_wrench
from ._cables import force_closure as force_closure
from ._cables import structure_matrix as structure_matrix
from ._cables import tensions_for_torque as tensions_for_torque
from ._cables import tensions_for_wrench as tensions_for_wrench
from ._cables import torques_for_wrench as torques_for_wrench
from ._convention import DELTA as DELTA
from ._convention import SWAP as SWAP
from ._describe import ScrewDescription as ScrewDescription
from ._describe import describe_screw as describe_screw
from ._describe import describe_system as describe_system
from ._exact import ExactReciprocal as ExactReciprocal
from ._exact import exact_reciprocal as exact_reciprocal
from ._examples import WorkedExample as WorkedExample
from ._examples import worked_examples as worked_examples
from ._examples import worked_examples_report as worked_examples_report
from ._export import CSV_COLUMNS as CSV_COLUMNS
from ._export import SYSTEMS as EXPORTED_SYSTEMS
from ._export import ExportedSystem as ExportedSystem
from ._export import analysis_csv as analysis_csv
from ._export import analysis_dict as analysis_dict
from ._export import analysis_json as analysis_json
from ._export import csv_rows as csv_rows
from ._export import exported_systems as exported_systems
from ._export import write_csv as write_csv
from ._export import write_json as write_json
from ._files import open_mechanism as open_mechanism
from ._files import read_mechanism as read_mechanism
from ._geometry import Reciprocity as Reciprocity
from ._geometry import ScrewPairGeometry as ScrewPairGeometry
from ._geometry import geometric_reciprocity as geometric_reciprocity
from ._geometry import pair_geometry as pair_geometry
from ._graph import GraphAnalysis as GraphAnalysis
from ._graph import GraphEdge as GraphEdge
from ._graph import JointGraph as JointGraph
from ._graph import LoopGap as LoopGap
from ._graph import analyze_graph as analyze_graph
from ._graph import load_graph as load_graph
from ._joint import Joint as Joint
from ._library import LIBRARY as LIBRARY
from ._library import Expected as Expected
from ._library import Library as Library
from ._library import MechanismEntry as MechanismEntry
from ._library import SingularCase as SingularCase
from ._library import library_names as library_names
from ._library import load_mechanism as load_mechanism
from ._library_models import DEPLOY_DEPLOYED as DEPLOY_DEPLOYED
from ._library_models import DEPLOY_FOLDED as DEPLOY_FOLDED
from ._load import load as load
from ._mechanism import Cable as Cable
from ._mechanism import Closure as Closure
from ._mechanism import Coordinate as Coordinate
from ._mechanism import Coupling as Coupling
from ._mechanism import Leg as Leg
from ._mechanism import Mechanism as Mechanism
from ._mechanism import SubLoop as SubLoop
from ._model import FileJoint as FileJoint
from ._model import ImportedModel as ImportedModel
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
from ._sdf import load_sdf as load_sdf
from ._system import BatchReciprocal as BatchReciprocal
from ._system import ScrewSystem as ScrewSystem
from ._system import batch_reciprocal as batch_reciprocal
from ._urdf import load_urdf as load_urdf
from ._visuals import LinkVisuals as LinkVisuals
from ._visuals import Visual as Visual
from ._xml import FORMAT_VERSION as MECHANISM_XML_VERSION
from ._xml import MechanismDocument as MechanismDocument
from ._xml import load_mechanism_xml as load_mechanism_xml
from ._xml import mechanism_from_xml as mechanism_from_xml
from ._xml import mechanism_to_xml as mechanism_to_xml
from ._xml import read_mechanism_document as read_mechanism_document
from ._xml import save_mechanism as save_mechanism
from ._xml import write_library as write_library

__all__ = [
    "DELTA", "SWAP", "DEFAULT_RTOL", "SCREW_RTOL",
    "Screw", "Twist", "Wrench", "ScrewKind", "ScrewSystem", "BatchReciprocal", "RankDecision",
    "ExactReciprocal", "Reciprocity", "ScrewPairGeometry", "WorkedExample",
    "adjoint", "skew", "reciprocal_product", "is_reciprocal", "batch_reciprocal", "exact_reciprocal",
    "geometric_reciprocity", "pair_geometry", "worked_examples", "worked_examples_report",
    "CLOSURE_MARGIN_TOL", "TENSION_FEAS_TOL", "ForceClosure", "BatchForceClosure", "TensionDistribution",
    "cable_wrench", "structure_matrix", "torques_for_wrench", "force_closure", "batch_force_closure",
    "tensions_for_torque", "tensions_for_wrench",
    "Joint", "SubLoop", "Leg", "Cable", "Coordinate", "Closure", "Coupling", "Mechanism", "Analysis",
    "LegAnalysis", "ActuationAnalysis", "BatchAnalysis", "ScrewDescription", "analyze", "analyze_batch",
    "cgk_count", "JointGraph", "GraphEdge", "GraphAnalysis", "LoopGap", "analyze_graph", "load_graph",
    "motion_type", "describe_screw", "describe_system",
    # mechanism files (XML, URDF, SDF), visuals, analysis export
    "MECHANISM_XML_VERSION", "MechanismDocument", "save_mechanism", "load_mechanism_xml", "mechanism_to_xml",
    "mechanism_from_xml", "read_mechanism_document", "write_library", "read_mechanism", "open_mechanism",
    "load", "load_urdf", "load_sdf", "ImportedModel", "FileJoint", "Visual", "LinkVisuals",
    "CSV_COLUMNS", "EXPORTED_SYSTEMS", "ExportedSystem", "analysis_csv", "analysis_dict", "analysis_json",
    "csv_rows", "exported_systems", "write_csv", "write_json",
    # the library of mechanisms
    "LIBRARY", "Library", "MechanismEntry", "Expected", "SingularCase", "library_names", "load_mechanism",
    "DEPLOY_FOLDED", "DEPLOY_DEPLOYED",
]
