"""storm_core: screw theory for robot mechanisms (the math; no MuJoCo).

Convention (stated once, in :mod:`storm_core.screws._convention`): a screw is ``[s; r × s + h s]``
(STORM eq. 1); twists ``[ω; v]``, wrenches ``[f; m]``; infinite pitch ``[0; s]``; the
reciprocal product is ``a ∘ b = a[:3]·b[3:] + a[3:]·b[:3]`` (eq. 3).
"""

from storm_core.analysis._analysis import ActuationAnalysis as ActuationAnalysis
from storm_core.analysis._analysis import Analysis as Analysis
from storm_core.analysis._analysis import BatchAnalysis as BatchAnalysis
from storm_core.analysis._analysis import LegAnalysis as LegAnalysis
from storm_core.analysis._analysis import analyze as analyze
from storm_core.analysis._analysis import analyze_batch as analyze_batch
from storm_core.analysis._analysis import cgk_count as cgk_count
from storm_core.analysis._analysis import motion_type as motion_type
from storm_core.cables._cables import CLOSURE_MARGIN_TOL as CLOSURE_MARGIN_TOL
from storm_core.cables._cables import TENSION_FEAS_TOL as TENSION_FEAS_TOL
from storm_core.cables._cables import BatchForceClosure as BatchForceClosure
from storm_core.cables._cables import ForceClosure as ForceClosure
from storm_core.cables._cables import TensionDistribution as TensionDistribution
from storm_core.cables._cables import batch_force_closure as batch_force_closure
from storm_core.cables._cables import cable_wrench as cable_wrench
from storm_core.cables._cables import force_closure as force_closure
from storm_core.cables._cables import structure_matrix as structure_matrix
from storm_core.cables._cables import tensions_for_torque as tensions_for_torque
from storm_core.cables._cables import tensions_for_wrench as tensions_for_wrench
from storm_core.cables._cables import torques_for_wrench as torques_for_wrench
from storm_core.io._export import CSV_COLUMNS as CSV_COLUMNS
from storm_core.io._export import SYSTEMS as EXPORTED_SYSTEMS
from storm_core.io._export import ExportedSystem as ExportedSystem
from storm_core.io._export import analysis_csv as analysis_csv
from storm_core.io._export import analysis_dict as analysis_dict
from storm_core.io._export import analysis_json as analysis_json
from storm_core.io._export import csv_rows as csv_rows
from storm_core.io._export import exported_systems as exported_systems
from storm_core.io._export import write_csv as write_csv
from storm_core.io._export import write_json as write_json
from storm_core.io._files import open_mechanism as open_mechanism
from storm_core.io._files import read_mechanism as read_mechanism
from storm_core.io._load import load as load
from storm_core.io._load import load_graph as load_graph
from storm_core.io._model import FileJoint as FileJoint
from storm_core.io._model import ImportedModel as ImportedModel
from storm_core.io._sdf import load_sdf as load_sdf
from storm_core.io._urdf import load_urdf as load_urdf
from storm_core.io._visuals import LinkVisuals as LinkVisuals
from storm_core.io._visuals import Visual as Visual
from storm_core.io._xml import FORMAT_VERSION as MECHANISM_XML_VERSION
from storm_core.io._xml import MechanismDocument as MechanismDocument
from storm_core.io._xml import load_mechanism_xml as load_mechanism_xml
from storm_core.io._xml import mechanism_from_xml as mechanism_from_xml
from storm_core.io._xml import mechanism_to_xml as mechanism_to_xml
from storm_core.io._xml import read_mechanism_document as read_mechanism_document
from storm_core.io._xml import save_mechanism as save_mechanism
from storm_core.io._xml import write_library as write_library
from storm_core.library._examples import WorkedExample as WorkedExample
from storm_core.library._examples import worked_examples as worked_examples
from storm_core.library._examples import worked_examples_report as worked_examples_report
from storm_core.library._library import LIBRARY as LIBRARY
from storm_core.library._library import Expected as Expected
from storm_core.library._library import Library as Library
from storm_core.library._library import MechanismEntry as MechanismEntry
from storm_core.library._library import SingularCase as SingularCase
from storm_core.library._library import library_names as library_names
from storm_core.library._library import load_mechanism as load_mechanism
from storm_core.library._library_models import DEPLOY_DEPLOYED as DEPLOY_DEPLOYED
from storm_core.library._library_models import DEPLOY_FOLDED as DEPLOY_FOLDED
from storm_core.mechanism._graph import GraphAnalysis as GraphAnalysis
from storm_core.mechanism._graph import GraphEdge as GraphEdge
from storm_core.mechanism._graph import JointGraph as JointGraph
from storm_core.mechanism._graph import LoopGap as LoopGap
from storm_core.mechanism._graph import analyze_graph as analyze_graph
from storm_core.mechanism._joint import Joint as Joint
from storm_core.mechanism._mechanism import Cable as Cable
from storm_core.mechanism._mechanism import Closure as Closure
from storm_core.mechanism._mechanism import Coordinate as Coordinate
from storm_core.mechanism._mechanism import Coupling as Coupling
from storm_core.mechanism._mechanism import Leg as Leg
from storm_core.mechanism._mechanism import Mechanism as Mechanism
from storm_core.mechanism._mechanism import SubLoop as SubLoop
from storm_core.screws._convention import DELTA as DELTA
from storm_core.screws._convention import SWAP as SWAP
from storm_core.screws._describe import ScrewDescription as ScrewDescription
from storm_core.screws._describe import describe_screw as describe_screw
from storm_core.screws._describe import describe_system as describe_system
from storm_core.screws._exact import ExactReciprocal as ExactReciprocal
from storm_core.screws._exact import exact_reciprocal as exact_reciprocal
from storm_core.screws._geometry import Reciprocity as Reciprocity
from storm_core.screws._geometry import ScrewPairGeometry as ScrewPairGeometry
from storm_core.screws._geometry import geometric_reciprocity as geometric_reciprocity
from storm_core.screws._geometry import pair_geometry as pair_geometry
from storm_core.screws._rank import DEFAULT_RTOL as DEFAULT_RTOL
from storm_core.screws._rank import RankDecision as RankDecision
from storm_core.screws._screw import SCREW_RTOL as SCREW_RTOL
from storm_core.screws._screw import Screw as Screw
from storm_core.screws._screw import ScrewKind as ScrewKind
from storm_core.screws._screw import Twist as Twist
from storm_core.screws._screw import Wrench as Wrench
from storm_core.screws._screw import adjoint as adjoint
from storm_core.screws._screw import is_reciprocal as is_reciprocal
from storm_core.screws._screw import reciprocal_product as reciprocal_product
from storm_core.screws._screw import skew as skew
from storm_core.screws._system import BatchReciprocal as BatchReciprocal
from storm_core.screws._system import ScrewSystem as ScrewSystem
from storm_core.screws._system import batch_reciprocal as batch_reciprocal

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
