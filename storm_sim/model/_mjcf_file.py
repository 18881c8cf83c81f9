"""MJCF files compiled by MuJoCo with nothing read outside the model (issue 10, "nothing read outside").

MuJoCo opens every file an MJCF model names (``<include file>``, ``<mesh file>``, ``<hfield file>``,
``<skin file>``, ``<texture file>`` and its six cube faces, ``<model file>``) wherever it points. Before
MuJoCo sees a file, :func:`compile_mjcf` reads the model and its includes the way the other loaders read
files (a regular file, at most ``MAX_FILE_BYTES``, no ``<!DOCTYPE>``) and checks that each named file lies
where :class:`storm_core.io.MeshSearch` allows a mesh to be (the model's folder or its package, the
package paths given), unless ``allow_outside`` (``--allow-outside-paths``).

Paths follow MuJoCo's rule (``<compiler>``): an absolute file name is used as it is; else an absolute
``meshdir`` / ``texturedir`` (``assetdir`` sets both) is prefixed; else the main file's folder, then the
directory attribute, then the file name. Meshes, height fields and skins use ``meshdir``; textures
``texturedir``; includes and sub-models the main file's folder.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import mujoco

from storm_core.io import MeshError, MeshSearch, parse_xml, read_bytes, shown

PathLike = str | os.PathLike[str]

#: Elements whose file attributes name files, with the ``<compiler>`` directory that prefixes them.
_ASSET_DIRS: dict[str, str] = {"mesh": "meshdir", "hfield": "meshdir", "skin": "meshdir",
                               "texture": "texturedir", "model": "", "include": ""}
_FILE_ATTRIBUTES = ("file", "fileright", "fileleft", "fileup", "filedown", "filefront", "fileback")
#: Includes nested deeper than this are refused (MuJoCo itself refuses a cycle).
MAX_INCLUDE_DEPTH = 16


def _local(tag: object) -> str:
    text = str(tag)
    return text.rsplit("}", 1)[-1]


def _named_files(root: Any) -> Iterable[tuple[str, str, int]]:
    """``(element, file name, line)`` of every file the document names."""
    for el in root.iter():
        tag = _local(el.tag)
        if tag not in _ASSET_DIRS:
            continue
        for attr in _FILE_ATTRIBUTES:
            value = el.get(attr)
            if value is not None and value.strip():
                yield tag, value.strip(), int(el.sourceline or 0)


def _compiler_dirs(roots: Iterable[Any]) -> dict[str, str]:
    dirs = {"meshdir": "", "texturedir": ""}
    for root in roots:
        for el in root.iter():
            if _local(el.tag) != "compiler":
                continue
            asset = el.get("assetdir")
            if asset is not None:
                dirs["meshdir"] = dirs["texturedir"] = asset
            for key in ("meshdir", "texturedir"):
                if el.get(key) is not None:
                    dirs[key] = str(el.get(key))
    return dirs


def check_mjcf_files(path: PathLike, *, package_paths: Iterable[PathLike] = (),
                     allow_outside: bool = False) -> None:
    """Refuse (``ValueError`` naming the file, line and element) an MJCF model that names a file outside
    the model's folder and the package paths (see the module docstring); the model and its includes are
    read as regular files of bounded size without a ``<!DOCTYPE>``."""
    main = Path(path)
    search = MeshSearch.for_file(main, package_paths, allow_outside)
    folder = main.parent
    documents: list[tuple[str, Any]] = []
    pending: list[tuple[Path, int]] = [(main, 0)]
    while pending:
        file, depth = pending.pop()
        data, name = read_bytes(file, "MJCF")
        root = parse_xml(data, name)
        documents.append((name, root))
        for tag, value, line in _named_files(root):
            if tag != "include":
                continue
            if depth >= MAX_INCLUDE_DEPTH:
                raise ValueError(f"{name}:{line}: <include>: includes nested deeper than {MAX_INCLUDE_DEPTH}")
            target = _checked(search, folder, "", value, f"{name}:{line}: <include file>")
            pending.append((target, depth + 1))
    dirs = _compiler_dirs(root for _, root in documents)
    for name, root in documents:
        for tag, value, line in _named_files(root):
            if tag == "include":
                continue
            prefix = dirs.get(_ASSET_DIRS[tag], "")
            _checked(search, folder, prefix, value, f"{name}:{line}: <{tag}>")


def _checked(search: MeshSearch, folder: Path, prefix: str, value: str, at: str) -> Path:
    """The file ``value`` names by MuJoCo's rule (module docstring), checked by ``search``."""
    file = Path(value)
    if file.is_absolute():
        candidate = file
    elif prefix and Path(prefix).is_absolute():
        candidate = Path(prefix) / file
    else:
        candidate = folder / prefix / file
    try:
        return search.resolve(str(candidate))
    except MeshError as exc:
        raise ValueError(f"{at}: file {shown(value)}: {exc}") from None


def compile_mjcf(path: PathLike, *, package_paths: Iterable[PathLike] = (),
                 allow_outside: bool = False) -> mujoco.MjModel:
    """The ``MjModel`` of an MJCF file, after :func:`check_mjcf_files`; a model MuJoCo cannot compile is
    one ``ValueError`` line naming the file and MuJoCo's first message."""
    p = os.fspath(path)
    check_mjcf_files(p, package_paths=package_paths, allow_outside=allow_outside)
    try:
        return mujoco.MjModel.from_xml_path(p)
    except Exception as exc:  # mujoco raises ValueError with the compiler's message
        lines = [t.strip() for t in str(exc).strip().splitlines() if t.strip()]
        raise ValueError(f"{p}: MuJoCo cannot compile the model: {' '.join(lines[:2])[:300]}") from None


__all__ = ["MAX_INCLUDE_DEPTH", "check_mjcf_files", "compile_mjcf"]
