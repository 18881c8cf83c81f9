"""Link visuals: mesh files attached to the links of a mechanism (STL through trimesh; Sec. II).

The :class:`~storm_core.Mechanism` holds kinematics only, so the importers return the meshes
beside it, as a :data:`LinkVisuals` mapping from the mechanism's link name (an entry of
``mechanism.link_names``) to the visuals of that link. A visual's ``pose`` places the mesh
in the world at the reference configuration: a mesh vertex ``v`` is at ``pose · (scale ∘ v)``;
at a configuration ``q`` the link's displacement (``mechanism.link_displacements(q)``) moves it.

Where a mesh file may be read from (:class:`MeshSearch`; issue 10, "nothing read outside the model"):

- a plain or ``file://`` path, relative to the model file's folder or absolute, only inside the model's
  *root* (the nearest folder up to :data:`PACKAGE_LEVELS` above the file that holds a ``package.xml`` or
  ``model.config``, i.e. the ROS package or Gazebo model the file belongs to; else the file's folder) or
  inside a package search path;
- ``package://NAME/PATH`` and ``model://NAME/PATH`` inside the package or model ``NAME``, found, in this
  order, among the file's folders (a folder up to :data:`PACKAGE_LEVELS` above whose ``package.xml``
  names ``NAME``, or a folder named ``NAME`` that holds ``package.xml`` / ``model.config`` or is the
  file's folder or its parent), in the search paths (the ``package_paths`` given, e.g. ``--package-path
  DIR``, then ``ROS_PACKAGE_PATH`` and ``GAZEBO_MODEL_PATH``: an entry that is the package, has it as a
  sub-folder, or holds it at most :data:`CRAWL_DEPTH` folders down), and last in the model's root
  (``ROOT/PATH``, ``ROOT/NAME/PATH``);
- nothing else (``..`` and symbolic links are followed first, then checked), unless ``allow_outside``
  (``--allow-outside-paths``). A missing file and an unreadable one give the same message.

A mesh that cannot be used never stops an import: the visual keeps the ``problem`` and a
:class:`MeshWarning` says it (``require_meshes=True`` in the loaders makes it an error); what needs the
mesh (building a MuJoCo model with meshes, :func:`require_usable`) refuses it then.
"""

from __future__ import annotations

import importlib
import os
import re
import warnings
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from storm_core._validate import FloatArray, as_float_array, shown

#: Environment variables holding package / model search paths (``os.pathsep``-separated).
PACKAGE_ENV: tuple[str, ...] = ("ROS_PACKAGE_PATH", "GAZEBO_MODEL_PATH")
#: Longest echo of a file path in a message (paths are kept whole up to this length).
PATH_CHARS = 240
#: Files that mark a folder as a ROS package or a Gazebo model.
MARKERS: tuple[str, ...] = ("package.xml", "model.config")
#: How many folders above a model file are looked at for its package or model.
PACKAGE_LEVELS = 4
#: How deep below a search path a package is looked for (ROS crawls workspaces), and at most how many
#: folders are looked at in all per search.
CRAWL_DEPTH, CRAWL_FOLDERS = 3, 5000


class MeshWarning(UserWarning):
    """A mesh file that cannot be used (not found or not readable, refused, no mesh); the import goes on."""


class MeshError(ValueError):
    """A mesh file name that does not resolve to a file that may be read (the message names it)."""


@dataclass(frozen=True)
class Visual:
    """A mesh file on a link: ``mesh`` (path as written in the source file, or resolved),
    ``scale (3,)``, ``pose (4, 4)`` world pose of the mesh frame at the reference configuration,
    ``source_link`` (the link's name in the imported file), ``problem`` (why the mesh cannot be used,
    a one-line message naming the file and element; empty when it can)."""

    mesh: str
    scale: FloatArray
    pose: FloatArray
    source_link: str = ""
    problem: str = ""

    def __post_init__(self) -> None:
        label = f"visual {self.mesh!r}" if len(self.mesh) <= 80 else f"visual {self.mesh[:80]!r}..."
        scale = np.array(as_float_array(self.scale, f"{label}: scale"))
        if scale.shape != (3,):
            raise ValueError(f"{label}: scale: expected 3 numbers, got shape {scale.shape}")
        pose = np.array(as_float_array(self.pose, f"{label}: pose"))
        if pose.shape != (4, 4):
            raise ValueError(f"{label}: pose: expected a 4x4 matrix, got shape {pose.shape}")
        rot = pose[:3, :3]
        if not np.allclose(rot @ rot.T, np.eye(3), atol=1e-9) or np.linalg.det(rot) < 0 or \
                not np.array_equal(pose[3], [0.0, 0.0, 0.0, 1.0]):
            raise ValueError(f"{label}: pose: not a rigid transform")
        for arr in (scale, pose):
            arr.setflags(write=False)
        object.__setattr__(self, "scale", scale)
        object.__setattr__(self, "pose", pose)

    def vertices(self, vertices: npt.ArrayLike, displacement: npt.ArrayLike | None = None) -> FloatArray:
        """World points ``(..., V, 3)`` of mesh ``vertices (V, 3)``, moved by ``displacement (..., 4, 4)``."""
        v = np.asarray(vertices, dtype=float) * self.scale
        g = self.pose if displacement is None else np.asarray(displacement, dtype=float) @ self.pose
        out: FloatArray = np.einsum("...ij,vj->...vi", g[..., :3, :3], v) + g[..., None, :3, 3]
        return out


#: Visuals per mechanism link name.
LinkVisuals = Mapping[str, tuple[Visual, ...]]


def require_usable(visuals: LinkVisuals | None) -> None:
    """Raise the ``problem`` of the first visual whose mesh cannot be used (for what draws the meshes)."""
    for items in (visuals or {}).values():
        for vis in items:
            if vis.problem:
                raise ValueError(vis.problem)


# ---- where mesh files may be read from --------------------------------------------------------------

def _real(path: Path) -> Path:
    return Path(os.path.realpath(path))


def _inside(path: Path, root: Path) -> bool:
    return path == root or root in path.parents


def _package_name(folder: Path) -> str | None:
    """The ``<name>`` of ``folder/package.xml`` (``None`` when there is none or it is no regular file)."""
    path = folder / "package.xml"
    if not path.is_file():  # a FIFO would block the open
        return None
    try:
        with open(path, "rb") as handle:
            head = handle.read(65536).decode("utf-8", "replace")
    except OSError:
        return None
    found = re.search(r"<name>\s*([^<\s]+)\s*</name>", head)
    return found.group(1) if found else None


def _has_marker(folder: Path) -> bool:
    return any((folder / m).is_file() for m in MARKERS)


def _home_or_above(folder: Path) -> bool:
    try:
        home = _real(Path.home())
    except (RuntimeError, KeyError):
        return False
    return folder == home or folder in home.parents


def search_paths(package_paths: Iterable[str | os.PathLike[str]] = (),
                 environ: Mapping[str, str] | None = None) -> tuple[Path, ...]:
    """The package search paths: ``package_paths``, then the entries of :data:`PACKAGE_ENV` (existing
    folders only, each once, symbolic links resolved)."""
    env = os.environ if environ is None else environ
    entries = [Path(p) for p in package_paths]
    for var in PACKAGE_ENV:
        entries.extend(Path(e) for e in env.get(var, "").split(os.pathsep) if e.strip())
    out: list[Path] = []
    for e in entries:
        r = _real(e)
        if r.is_dir() and r not in out:
            out.append(r)
    return tuple(out)


@dataclass(frozen=True)
class MeshSearch:
    """Where the mesh files of one model file may be read (see the module docstring): ``folder`` (the
    model file's folder), ``root`` (its package or model, else ``folder``), ``paths`` (the package search
    paths, :func:`search_paths`) and ``allow_outside`` (read any path)."""

    folder: Path
    root: Path
    paths: tuple[Path, ...] = ()
    allow_outside: bool = False

    @classmethod
    def for_file(cls, path: str | os.PathLike[str], package_paths: Iterable[str | os.PathLike[str]] = (),
                 allow_outside: bool = False, environ: Mapping[str, str] | None = None) -> MeshSearch:
        """The search of the model file ``path`` (``environ``: default ``os.environ``)."""
        folder = _real(Path(path)).parent
        root = folder
        for level, above in enumerate((folder, *folder.parents)):
            if level > PACKAGE_LEVELS:
                break
            if _has_marker(above) and not _home_or_above(above):
                root = above
                break
        return cls(folder, root, search_paths(package_paths, environ), bool(allow_outside))

    def _in_ancestors(self, name: str) -> Path | None:
        for level, above in enumerate((self.folder, *self.folder.parents)):
            if level > PACKAGE_LEVELS or _home_or_above(above):
                break
            if _package_name(above) == name:
                return above
            if above.name == name and (_has_marker(above) or level <= 1):
                return above
        return None

    def _in_paths(self, name: str) -> Path | None:
        for entry in self.paths:
            if entry.name == name or _package_name(entry) == name:
                return entry
            if (entry / name).is_dir():
                return _real(entry / name)
        seen = 0
        for entry in self.paths:
            level = [entry]
            for _ in range(CRAWL_DEPTH):
                below: list[Path] = []
                for folder in level:
                    try:
                        subs = sorted(p for p in folder.iterdir()
                                      if p.is_dir() and not p.name.startswith("."))
                    except OSError:
                        continue
                    for sub in subs:
                        seen += 1
                        if seen > CRAWL_FOLDERS:
                            return None
                        if _package_name(sub) == name:
                            return _real(sub)
                        below.append(sub)
                level = below
        return None

    def package(self, name: str) -> Path | None:
        """The folder of package (or Gazebo model) ``name``: the file's folders, then the search paths."""
        return self._in_ancestors(name) or self._in_paths(name)

    def resolve(self, uri: str) -> Path:
        """The file a mesh ``uri`` names (symbolic links resolved), or a :class:`MeshError` saying why
        it may not be read. Nothing is opened here."""
        text = uri.strip()
        scheme, sep, rest = text.partition("://")
        allowed = [self.root, *self.paths]
        if sep and scheme in ("package", "model"):
            name, _, sub = rest.partition("/")
            if not name or not sub.strip("/"):
                raise MeshError(f"{shown(uri)}: expected {scheme}://NAME/PATH")
            base = self.package(name)
            found = next((c for c in (self.root / sub, self.root / name / sub) if c.is_file()), None)
            if base is not None:
                candidate = base / sub
                allowed.append(base)
            elif found is not None:
                candidate = found
            else:
                raise MeshError(f"{shown(uri)}: {scheme} {shown(name)} not found (looked in the file's "
                                f"folders, the package paths given and {' / '.join(PACKAGE_ENV)})")
        elif sep and scheme == "file":
            candidate = self.folder / rest  # an absolute path stays absolute
        elif sep:
            raise MeshError(f"{shown(uri)}: unsupported URI scheme {shown(scheme)} (expected a path, "
                            "file://, package:// or model://)")
        else:
            candidate = self.folder / text
        real = _real(candidate)
        if not self.allow_outside and not any(_inside(real, r) for r in allowed):
            raise MeshError(f"{shown(uri)}: refused, {shown(str(real), PATH_CHARS)} is outside the model's "
                            f"folder {shown(str(self.root), PATH_CHARS)} and the package paths "
                            "(allow_outside=True or --allow-outside-paths reads it)")
        return real


def check_mesh(path: Path, at: str) -> None:
    """Read a mesh with trimesh; a missing or unreadable file is a ``ValueError`` naming the element (the
    same message for both)."""
    if not (path.is_file() and os.access(path, os.R_OK)):
        raise ValueError(f"{at}: mesh file {shown(str(path), PATH_CHARS)} not found or not readable")
    trimesh = importlib.import_module("trimesh")
    try:
        mesh = trimesh.load(str(path), force="mesh")
    except Exception as exc:  # trimesh raises many kinds on a bad file
        raise ValueError(f"{at}: mesh file {shown(str(path), PATH_CHARS)} cannot be read as a mesh "
                         f"({type(exc).__name__}: {shown(str(exc))})") from None
    if len(getattr(mesh, "vertices", ())) == 0:
        raise ValueError(f"{at}: mesh file {shown(str(path), PATH_CHARS)} has no vertices")


def mesh_scale(text: str | None, at: str) -> FloatArray:
    """A mesh ``scale``: absent -> ones; one number -> uniform; three -> as given; more -> the first three
    and a :class:`MeshWarning` (files in the wild carry ``"1 1 1 1"``; yourdfpy keeps them too);
    anything else a ``ValueError`` naming ``at``."""
    if text is None or not text.strip():
        return np.ones(3)
    try:
        v = np.array([float(t) for t in text.replace(",", " ").split()], dtype=float)
    except ValueError:
        raise ValueError(f"{at}: scale: cannot read {shown(text)} as numbers") from None
    if not np.all(np.isfinite(v)) or v.size == 2:
        raise ValueError(f"{at}: scale: expected 1 or 3 finite numbers, got {shown(text)}")
    if v.size > 3:
        warnings.warn(f"{at}: scale: {v.size} numbers {shown(text)}, the first three are used",
                      MeshWarning, stacklevel=2)
    return np.broadcast_to(v[:3], (3,)).copy() if v.size == 1 else v[:3]


def mesh_visual(uri: str, scale: FloatArray, pose: FloatArray, link: str, at: str, search: MeshSearch, *,
                check: bool = True, require: bool = False) -> Visual:
    """The :class:`Visual` of mesh ``uri`` on ``link``: resolved by ``search``, read with trimesh when
    ``check``; a mesh that cannot be used is a :class:`MeshWarning` and the visual's ``problem`` (an
    error when ``require``)."""
    mesh, problem = uri, ""
    try:
        path = search.resolve(uri)
        mesh = str(path)
        if check:
            check_mesh(path, at)
    except MeshError as exc:
        problem = f"{at}: mesh {exc}"
    except ValueError as exc:
        problem = str(exc)
    if problem:
        if require:
            raise ValueError(problem)
        warnings.warn(f"{problem}; the analysis goes on without it", MeshWarning, stacklevel=3)
    return Visual(mesh, scale, pose, link, problem)


def resolve_visuals(visuals: Mapping[str, Sequence[Visual]], search: MeshSearch, at: str) -> dict[
        str, tuple[Visual, ...]]:
    """``visuals`` (from a mechanism file) with their meshes resolved by ``search``, unchecked."""
    return {link: tuple(mesh_visual(v.mesh, v.scale, v.pose, v.source_link, f"{at}: <visual> {link!r}",
                                    search, check=False) for v in items)
            for link, items in visuals.items()}


__all__ = ["CRAWL_DEPTH", "CRAWL_FOLDERS", "LinkVisuals", "MARKERS", "MeshError", "MeshSearch",
           "MeshWarning", "PACKAGE_ENV", "PACKAGE_LEVELS", "PATH_CHARS", "Visual", "check_mesh",
           "mesh_scale", "mesh_visual", "require_usable", "resolve_visuals", "search_paths"]
