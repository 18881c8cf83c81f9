"""One entry point for robot files: :func:`load` (mechanism XML, URDF, SDF; MJCF: :func:`storm_sim.load`).

The format is told by the file's content (its root element: ``<mechanism>``, ``<robot>``, ``<sdf>``,
``<mujoco>``), never by its name. Every format gives an :class:`~storm_core.io.ImportedModel`.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from dataclasses import replace

from storm_core.io._files import file_kind
from storm_core.io._model import ImportedModel, file_joints
from storm_core.mechanism._graph import JointGraph

PathLike = str | os.PathLike[str]


def load(path: PathLike, *, tip: str | None = None, base: str | None = None, model: str | None = None,
         check_meshes: bool = False, package_paths: Iterable[PathLike] = (),
         allow_outside: bool = False) -> ImportedModel:
    """The :class:`ImportedModel` of a mechanism XML, URDF or SDF file.

    ``tip`` / ``base``: links of a tree (URDF, SDF) between which the serial chain is analysed (default:
    from the root link to the one leaf, when there is one leaf; otherwise ``tip`` is required and the
    error lists the candidates); ``model``: the model of an SDF file with several; ``check_meshes``:
    read every mesh with trimesh (an analysis does not need them); ``package_paths`` / ``allow_outside``:
    where mesh files may be looked for (see :func:`storm_core.io.read_mechanism`). An MJCF file is a
    ``ValueError`` pointing to :func:`storm_sim.load` (storm_core imports no MuJoCo).
    """
    kind = file_kind(path)
    p = os.fspath(path)
    if kind == "mjcf":
        raise ValueError(f"{p}: an MJCF file (<mujoco>): load it with storm_sim.load (storm_core does not "
                         "import MuJoCo)")
    if model is not None and kind != "sdf":
        raise ValueError(f"{p}: model: only an SDF file holds several models")
    if kind == "xml":
        if tip is not None or base is not None:
            raise ValueError(f"{p}: {'tip' if tip is not None else 'base'}: a mechanism XML file is analysed "
                             "as written (no tree to pick a chain from)")
        from storm_core.io._xml import read_mechanism_document

        doc = read_mechanism_document(p, package_paths=package_paths, allow_outside=allow_outside)
        mech = doc.mechanism
        kinds = {j.name: (j.kind, j.dof) for j in mech.joints}
        return ImportedModel(mech, doc.visuals, {n: n for n in mech.link_names}, source=p, format="xml",
                             joints=file_joints(mech, kinds))
    from storm_core.io._linkgraph import build_mechanism

    if kind == "urdf":
        from storm_core.io._urdf import urdf_graph

        graph = urdf_graph(p, check_meshes=check_meshes, package_paths=package_paths,
                           allow_outside=allow_outside)
    else:
        from storm_core.io._sdf import sdf_graph

        graph = sdf_graph(p, model=model, check_meshes=check_meshes, package_paths=package_paths,
                          allow_outside=allow_outside)
    return replace(build_mechanism(graph, tip=tip, base=base), format=kind)


def load_graph(path: PathLike, *, model: str | None = None, check_meshes: bool = False,
               package_paths: Iterable[PathLike] = (), allow_outside: bool = False) -> JointGraph:
    """The whole of a URDF or SDF file (told apart by the root element) as a :class:`~storm_core.JointGraph`
    (bodies: links merged over fixed joints; every moving joint and loop closure; the couplings), for
    :func:`storm_core.analyze_graph`; meshes as in :func:`load`."""
    from storm_core.io._linkgraph import joint_graph

    p = os.fspath(path)
    if file_kind(p) == "sdf":
        from storm_core.io._sdf import sdf_graph

        return joint_graph(sdf_graph(p, model=model, check_meshes=check_meshes, package_paths=package_paths,
                                     allow_outside=allow_outside))
    if model is not None:
        raise ValueError(f"{p}: model= chooses a model of an SDF file; this is not one")
    from storm_core.io._urdf import urdf_graph

    return joint_graph(urdf_graph(p, check_meshes=check_meshes, package_paths=package_paths,
                                  allow_outside=allow_outside))


__all__ = ["load", "load_graph"]
