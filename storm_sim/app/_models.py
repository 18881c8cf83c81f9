"""What the ``storm`` commands analyse: the model of ``NAME|FILE`` (a registered name or a file of any
format), the pose (``--keyframe``, ``--random-pose``, ``--q``; a settled keyframe's loops), the point of
``--point``, and the whole-body figures of a robot file (its graph of all bodies and joints). The command
line itself (:mod:`storm_sim.app.cli`) imports this module lazily, when a command runs."""

from __future__ import annotations

import argparse
from typing import Any


def open_model(args: argparse.Namespace) -> Any:
    """The :class:`storm_core.ImportedModel` of ``args.model`` (a registered name or a file of any format)."""
    from storm_core.io import file_kind, registered_names

    name = str(args.model)
    tip, base = getattr(args, "tip", None), getattr(args, "base", None)
    if name in registered_names():
        from storm_core.io import library_model
        from storm_core.library import load_mechanism

        if tip is not None or base is not None:
            raise ValueError(f"{'--tip' if tip is not None else '--base'}: {name!r} is a registered model, "
                             "analysed as registered (no tree to pick a chain from)")
        return library_model(load_mechanism(name), name)
    from pathlib import Path

    if not Path(name).exists():
        raise FileNotFoundError(f"{name}: no such file and no registered model of that name "
                                f"(registered models: {', '.join(registered_names())})")
    paths = tuple(getattr(args, "package_paths", ()))
    outside = bool(getattr(args, "allow_outside_paths", False))
    if file_kind(name) == "mjcf":
        from storm_sim.model._load import load  # Lazy: MuJoCo only for MJCF.

        return load(name, tip=tip, base=base, package_paths=paths, allow_outside=outside)
    from storm_core.io import load_model as load_core

    return load_core(name, tip=tip, base=base, package_paths=paths, allow_outside=outside)


def is_mjcf_file(name: str) -> bool:
    """Whether ``name`` is an MJCF file (not a registered model's name)."""
    from pathlib import Path

    from storm_core.io import file_kind, registered_names

    return name not in registered_names() and Path(name).is_file() and file_kind(name) == "mjcf"


def pose(args: argparse.Namespace, model: Any) -> Any:
    """The configuration of ``--keyframe`` / ``--random-pose``, then ``--q`` (closed when it has loops)."""
    import numpy as np

    if args.keyframe is not None and args.random_pose is not None:
        raise ValueError("--keyframe and --random-pose: give one of them")
    mech = model.mechanism
    q = np.zeros(mech.nq)
    if args.keyframe is not None:
        q = model.keyframe(args.keyframe)
        if mech.program.closures.shape[0] and not getattr(args, "close", False):
            q = settled_keyframe(model, q, args.keyframe)
    elif args.random_pose is not None:
        q = model.random_q(args.random_pose)
        if mech.topology != "serial":
            closed = mech.close(q)
            if not bool(np.all(closed.converged)):
                raise ValueError(f"--random-pose {args.random_pose}: the loops do not close at that pose "
                                 f"(error {float(np.max(closed.error)):.2e}); try another seed")
            q = closed.q
    if args.q_values is not None:
        q = model.q(args.q_values, q)
    return q


def settled_keyframe(model: Any, q: Any, name: str) -> Any:
    """A keyframe whose loops are open by no more than the file's precision allows (a keyframe saved from a
    settled simulation, its numbers rounded) is closed, with a warning; one open by more is refused with the
    tolerance used."""
    import warnings

    from storm_core.analysis import CLOSURE_TOL
    from storm_sim.model._load import keyframe_gap_tolerance

    mech = model.mechanism
    err = float(mech.closure_error(q))
    if err <= CLOSURE_TOL:
        return q
    tol, why = keyframe_gap_tolerance(model, name)
    if err > tol:
        raise ValueError(f"--keyframe {name}: the loops do not close (error {err:.2e}, more than the "
                         f"{tol:.1e} the file's precision allows: {why}); close them from it with --close")
    closed = mech.close(q)
    if not bool(closed.converged):
        raise ValueError(f"--keyframe {name}: the loops do not close from it (error "
                         f"{float(closed.error):.2e} after closing)")
    warnings.warn(f"--keyframe {name}: loop error {err:.2e} closed (within the {tol:.1e} the file's "
                  f"precision allows: {why})", stacklevel=2)
    return closed.q


def parse_point(text: str | None) -> Any:
    if text is None:
        return None
    import numpy as np

    try:
        p = np.array([float(x) for x in text.split(",")])
    except ValueError:
        p = np.zeros(0)
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise ValueError(f"--point: expected X,Y,Z (three finite numbers, metres, in the tip frame), "
                         f"got {text!r}")
    return p


def whole_body(args: argparse.Namespace, model: Any, check: Any) -> Any:
    """``check`` with the whole-body figure of a robot file from the graph of all its bodies and joints
    (:func:`storm_core.analyze_graph` at the reference: loops and couplings off the analysed chain count);
    as it was when the file's graph cannot be analysed (a loop open at the reference, say)."""
    if check.whole_body is None or getattr(model, "format", "") not in ("urdf", "sdf", "mjcf"):
        return check
    import warnings
    from dataclasses import replace

    from storm_core import analyze_graph

    try:
        with warnings.catch_warnings():  # a mesh the analysis does not need was reported by the load already
            warnings.simplefilter("ignore")
            graph = whole_graph(args)
        mobility = analyze_graph(graph).mobility
    except ValueError:
        return check
    return replace(check, whole_body=(check.whole_body[0], mobility))


def floating_bases(model: Any) -> list[str]:
    """A line per free joint of the file in the analysed mechanism: a floating base is not actuated."""
    return [f"free joint {j.name!r}: a floating base, not actuated (its {j.dof} freedoms stay with the "
            "actuators locked)" for j in model.joints.values() if j.kind == "free" and j.indices]


def whole_graph(args: argparse.Namespace) -> Any:
    """The whole file as a :class:`storm_core.JointGraph` (URDF, SDF: :func:`storm_core.load_graph`; MJCF:
    :func:`storm_sim.graph_from_mujoco` at ``qpos0``)."""
    from storm_core.io import file_kind, load_graph

    name = str(args.model)
    paths = tuple(getattr(args, "package_paths", ()))
    outside = bool(getattr(args, "allow_outside_paths", False))
    if file_kind(name) != "mjcf":
        return load_graph(name, package_paths=paths, allow_outside=outside)
    from storm_sim.model._load import compiled_mjcf
    from storm_sim.model._mujoco_graph import graph_from_mujoco

    mj = compiled_mjcf(name, package_paths=tuple(getattr(args, "package_paths", ())),
                       allow_outside=bool(getattr(args, "allow_outside_paths", False)))
    try:
        return graph_from_mujoco(mj)
    except ValueError as exc:
        raise ValueError(f"{name}: {exc}") from None


__all__ = ["floating_bases", "is_mjcf_file", "open_model", "parse_point", "pose", "settled_keyframe",
           "whole_body", "whole_graph"]
