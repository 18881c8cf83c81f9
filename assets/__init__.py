"""STORM-Sim model files (installed as ``storm_assets``): MJCF, URDF, SDF and meshes, one folder per model."""

from __future__ import annotations

import pathlib
from importlib.resources import files

__all__ = ["asset_path"]


def asset_path(*parts: str) -> pathlib.Path:
    """Path of ``parts`` inside the installed ``storm_assets`` package; no parts gives the package folder.

    The path is not checked for existence, so it can name a file about to be written. Raises
    ``ValueError`` for an absolute part or one that climbs out of the package with ``..``.
    """
    root = pathlib.Path(str(files(__name__)))
    for part in parts:
        if pathlib.PurePath(part).is_absolute() or ".." in pathlib.PurePath(part).parts:
            raise ValueError(f"asset path part {part!r} must be relative and stay inside storm_assets")
    return root.joinpath(*parts)
