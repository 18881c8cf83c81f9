"""Mechanism files (:func:`read_mechanism`) and the names of the registered models."""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from storm_core.io._reader import parse_xml, read_bytes, tag_name
from storm_core.io._xml import read_mechanism_document
from storm_core.mechanism._mechanism import Mechanism

PathLike = str | os.PathLike[str]

#: File kinds by root element (the content decides, never the file name).
ROOTS: dict[str, str] = {"mechanism": "xml", "robot": "urdf", "sdf": "sdf", "mujoco": "mjcf"}


def file_kind(path: PathLike) -> str:
    """``"xml"``, ``"urdf"``, ``"sdf"`` or ``"mjcf"``, by the root element of the file."""
    data, name = read_bytes(Path(path), "mechanism")
    root = parse_xml(data, name)
    tag = str(root.tag)
    if tag not in ROOTS:
        raise ValueError(f"{name}: root element <{tag_name(tag)}> is not a robot file "
                         "(expected <mechanism>, <robot> (URDF), <sdf> or <mujoco> (MJCF))")
    return ROOTS[tag]


def read_mechanism(path: PathLike, *, package_paths: Iterable[PathLike] = (),
                   allow_outside: bool = False) -> Mechanism:
    """The mechanism of a mechanism XML, URDF or SDF file (see ``docs/mechanism-xml.md``).

    Mesh files are looked for in the file's package or folder and in ``package_paths`` (then
    ``ROS_PACKAGE_PATH``, ``GAZEBO_MODEL_PATH``), nowhere else unless ``allow_outside``
    (:class:`storm_core.io._visuals.MeshSearch`); a mesh that cannot be used is a warning."""
    kind = file_kind(path)
    if kind == "mjcf":
        raise ValueError(f"{os.fspath(path)}: an MJCF file (<mujoco>): load it with storm_sim.load "
                         "(storm_core does not import MuJoCo)")
    if kind == "xml":
        doc = read_mechanism_document(path, package_paths=package_paths, allow_outside=allow_outside)
        return doc.mechanism
    if kind == "urdf":
        from storm_core.io._urdf import load_urdf

        return load_urdf(path, package_paths=package_paths, allow_outside=allow_outside).mechanism
    from storm_core.io._sdf import load_sdf

    return load_sdf(path, package_paths=package_paths, allow_outside=allow_outside).mechanism


def registered_names() -> tuple[str, ...]:
    """Names of the registered models (:data:`storm_core.library._library.LIBRARY`), in registry order."""
    from storm_core.library._library import library_names

    return library_names()


def registered_models() -> list[tuple[str, str]]:
    """``(name, one-line description)`` of every registered model, in registry order."""
    from storm_core.library._library import LIBRARY

    out = []
    for entry in LIBRARY:
        text = entry.description.strip()
        out.append((entry.name, text.splitlines()[0] if text else ""))
    return out


def registered_space(name: str) -> str | None:
    """The analysis space ("spatial", "planar", "spherical") of a registered model, else ``None``."""
    from storm_core.library._library import LIBRARY

    return LIBRARY[name].expected.space if name in LIBRARY else None


__all__ = ["file_kind", "read_mechanism", "registered_models", "registered_names",
           "registered_space"]
