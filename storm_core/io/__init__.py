"""Files: mechanism XML, URDF and SDF import, link visuals, CSV/JSON export."""

from storm_core.io._dynamics import Dynamics, LinkInertia, sdf_dynamics, urdf_dynamics
from storm_core.io._files import (
    file_kind,
    open_mechanism,
    read_mechanism,
    registered_models,
    registered_names,
    registered_space,
)
from storm_core.io._linkgraph import NotAMechanismError
from storm_core.io._load import load, load_graph
from storm_core.io._model import FileJoint, ImportedModel, library_model, parse_assignments
from storm_core.io._reader import parse_xml, read_bytes
from storm_core.io._sdf import load_sdf, sdf_graph
from storm_core.io._urdf import load_urdf, urdf_graph
from storm_core.io._visuals import LinkVisuals, MeshError, MeshSearch, MeshWarning, Visual, require_usable

__all__ = [
    "file_kind", "load", "load_graph", "NotAMechanismError", "open_mechanism", "read_mechanism",
    "registered_models", "registered_names", "registered_space", "parse_xml", "read_bytes",
    "FileJoint", "ImportedModel", "library_model", "load_sdf", "load_urdf", "parse_assignments", "sdf_graph",
    "urdf_graph", "LinkVisuals", "MeshError", "MeshSearch", "MeshWarning", "Visual", "require_usable",
    "Dynamics", "LinkInertia", "sdf_dynamics", "urdf_dynamics",
]
