"""Files: mechanism XML, URDF and SDF import, link visuals, CSV/JSON export."""

from storm_core._validate import shown
from storm_core.io._dynamics import Dynamics, LinkInertia, sdf_dynamics, urdf_dynamics
from storm_core.io._export import (
    CSV_COLUMNS,
    ExportedSystem,
    analysis_csv,
    analysis_dict,
    analysis_json,
    csv_rows,
    exported_systems,
    write_csv,
    write_json,
)
from storm_core.io._export import SYSTEMS as EXPORTED_SYSTEMS
from storm_core.io._files import (
    file_kind,
    read_mechanism,
    registered_models,
    registered_names,
    registered_space,
)
from storm_core.io._linkgraph import NotAMechanismError, coupled_mechanism
from storm_core.io._load import load as load_model
from storm_core.io._load import load_graph
from storm_core.io._model import (
    FileJoint,
    ImportedModel,
    PolynomialCoupling,
    library_model,
    parse_assignments,
)
from storm_core.io._reader import parse_xml, read_bytes
from storm_core.io._sdf import load_sdf, sdf_graph
from storm_core.io._urdf import load_urdf, urdf_graph
from storm_core.io._visuals import LinkVisuals, MeshError, MeshSearch, MeshWarning, Visual, require_usable
from storm_core.io._xml import FORMAT_VERSION as MECHANISM_XML_VERSION
from storm_core.io._xml import (
    MechanismDocument,
    ParametricDocument,
    load_mechanism_xml,
    mechanism_from_xml,
    mechanism_to_xml,
    parametric_from_xml,
    read_mechanism_document,
    read_parametric,
    save_mechanism,
    write_library,
)

__all__ = [
    # any file or registered name
    "file_kind", "load_model", "load_graph", "read_mechanism", "registered_models",
    "registered_names", "registered_space", "NotAMechanismError", "coupled_mechanism",
    # mechanism XML
    "MECHANISM_XML_VERSION", "MechanismDocument", "load_mechanism_xml", "mechanism_from_xml",
    "mechanism_to_xml", "parse_xml", "read_bytes", "read_mechanism_document", "save_mechanism",
    "write_library", "shown", "ParametricDocument", "parametric_from_xml",
    "read_parametric",
    # URDF and SDF
    "FileJoint", "ImportedModel", "PolynomialCoupling", "library_model", "load_sdf", "load_urdf",
    "parse_assignments", "sdf_graph", "urdf_graph",
    # link visuals and dynamics
    "LinkVisuals", "MeshError", "MeshSearch", "MeshWarning", "Visual", "require_usable",
    "Dynamics", "LinkInertia", "sdf_dynamics", "urdf_dynamics",
    # analysis export
    "CSV_COLUMNS", "EXPORTED_SYSTEMS", "ExportedSystem", "analysis_csv", "analysis_dict", "analysis_json",
    "csv_rows", "exported_systems", "write_csv", "write_json",
]
