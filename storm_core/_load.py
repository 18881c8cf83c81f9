"""The one way to get a mechanism: :func:`load`, by registered name or from a file of any format."""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from storm_core.io._load import load as load_model
from storm_core.library._library import LIBRARY
from storm_core.mechanism._mechanism import Mechanism

PathLike = str | os.PathLike[str]


def load(name_or_path: PathLike, *, tip: str | None = None, base: str | None = None, model: str | None = None,
         check_meshes: bool = False, package_paths: Iterable[PathLike] = (), allow_outside: bool = False,
         **params: Any) -> Mechanism:
    """A mechanism: a registered model by name (``storm list``; ``params`` over its builder's defaults,
    e.g. ``load("3-upu", platform_radius=0.30)``), or else the mechanism of a file, mechanism XML, URDF or
    SDF (the content tells which, never the name); ``params`` for a mechanism XML file: the values of the
    design parameters it declares (``<parameter>``, ``docs/mechanism-xml.md``). ``tip`` / ``base``,
    ``model``, ``check_meshes``,
    ``package_paths`` / ``allow_outside``: for files, as in :func:`storm_core.io.load_model` (which also
    returns the file's link names and visuals). An MJCF file: :func:`storm_sim.load`.

    An argument that is neither a registered name nor an existing file is a ``FileNotFoundError`` naming it
    and listing the registered names; builder parameters for a file, or file options for a registered
    model, a ``ValueError``.
    """
    text = os.fspath(name_or_path)
    if isinstance(name_or_path, str) and text in LIBRARY:
        options = {"tip": tip, "base": base, "model": model, "check_meshes": check_meshes or None,
                   "package_paths": tuple(package_paths) or None, "allow_outside": allow_outside or None}
        given = [k for k, v in options.items() if v is not None]
        if given:
            raise ValueError(f"{text}: {', '.join(given)}: options of a file; {text!r} is a registered model "
                             "(its builder's parameters are keywords: "
                             f"{', '.join(LIBRARY[text].parameters) or 'none'})")
        return LIBRARY.build(text, **params)
    if not Path(text).exists():
        raise FileNotFoundError(f"{text}: no such file and no registered model of that name "
                                f"(registered models: {', '.join(LIBRARY.names())})")
    if params:
        from storm_core.io._files import file_kind
        from storm_core.io._xml import read_parametric

        document = read_parametric(text) if file_kind(text) == "xml" else None
        if document is None or not document.design_parameters:
            raise ValueError(f"{text}: {', '.join(params)}: builder parameters are for a registered model "
                             "or a mechanism XML file that declares them (<parameter>), not this file")
        return document.build_design(**params)
    return load_model(text, tip=tip, base=base, model=model, check_meshes=check_meshes,
                      package_paths=package_paths, allow_outside=allow_outside).mechanism


__all__ = ["load"]
