"""The ``storm`` command line.

Each subcommand is one entry in :data:`SUBCOMMANDS`: a name, a help line, a function that adds its
arguments to its parser, and a function that runs it and returns the exit code. To add a subcommand
(``list``, ``analyze``, ``validate``, ``render``, ``video``, ``demo``), write those two functions and
register them with :func:`subcommand`.

Errors a user can cause (``ValueError``, ``FileNotFoundError``, ``OSError``) are printed as one line,
``storm: error: <message>``, on stderr, with exit code 2 and no traceback.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

PROG = "storm"
EXIT_USAGE = 2
#: ``storm validate``: the run was too short to decide (no full window, no probed state).
EXIT_INCONCLUSIVE = 3

Run = Callable[[argparse.Namespace], int]
Configure = Callable[[argparse.ArgumentParser], None]


@dataclass(frozen=True)
class Subcommand:
    """One ``storm`` subcommand: its name, one-line help, argument setup and body."""

    name: str
    help: str
    run: Run
    configure: Configure | None = None


SUBCOMMANDS: dict[str, Subcommand] = {}


def subcommand(name: str, help: str, configure: Configure | None = None) -> Callable[[Run], Run]:
    """Register the decorated function as subcommand ``name``; a duplicate name is a ``ValueError``."""

    def register(run: Run) -> Run:
        if name in SUBCOMMANDS:
            raise ValueError(f"subcommand {name!r} is registered twice")
        SUBCOMMANDS[name] = Subcommand(name=name, help=help, run=run, configure=configure)
        return run

    return register


@subcommand("report", help="print the reciprocal screw systems of the paper's worked examples")
def _report(args: argparse.Namespace) -> int:
    from storm_core.library import worked_examples_report  # Lazy: keep `storm --help` fast.

    print(worked_examples_report())
    return 0


@subcommand("list", help="list the registered mechanism models, one line each")
def _list(args: argparse.Namespace) -> int:
    from storm_core.io import registered_models  # Lazy: keep `storm --help` fast.

    models = registered_models()
    if not models:
        print("no registered models")
        return 0
    width = max(len(name) for name, _ in models)
    for name, description in models:
        print(f"{name:<{width}}  {description}".rstrip())
    return 0


MODEL_HELP = "a registered model (see `storm list`) or a mechanism XML, URDF, SDF or MJCF file"


def _selection_arguments(parser: argparse.ArgumentParser) -> None:
    """``--tip`` / ``--end-body`` and ``--base``: which chain of a tree is analysed."""
    parser.add_argument("--tip", "--end-body", dest="tip", metavar="LINK", default=None,
                        help="the link (MJCF: body) at the end of the analysed chain of a tree (default: the "
                             "one leaf, when the tree has one)")
    parser.add_argument("--base", metavar="LINK", default=None,
                        help="the link (MJCF: body) the chain starts from (default: the root / the world)")


def _pose_arguments(parser: argparse.ArgumentParser) -> None:
    """``--q``, ``--keyframe``, ``--random-pose``: the pose analysed."""
    parser.add_argument("--q", dest="q_values", metavar="NAME=VALUE,...", default=None,
                        help="joint values in the file's units (MJCF qpos, URDF/SDF joint values) or "
                             "mechanism coordinates; the rest at the reference (or the keyframe/random pose)")
    parser.add_argument("--keyframe", metavar="NAME", default=None, help="start from this MJCF keyframe")
    parser.add_argument("--random-pose", metavar="SEED", type=int, default=None,
                        help="start from a random pose inside the joint limits (deterministic in SEED)")


def _mesh_arguments(parser: argparse.ArgumentParser) -> None:
    """``--package-path DIR`` (repeatable) and ``--allow-outside-paths``: where mesh files may be read."""
    parser.add_argument("--package-path", metavar="DIR", action="append", default=[], dest="package_paths",
                        help="a folder holding ROS packages / Gazebo models for package:// and model:// "
                             "mesh URIs (repeatable; searched before ROS_PACKAGE_PATH and GAZEBO_MODEL_PATH)")
    parser.add_argument("--allow-outside-paths", action="store_true",
                        help="read mesh files wherever the model file points (default: only inside the "
                             "model's package or folder and the package paths)")


def _configure_analyze(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("model", metavar="NAME|FILE", help=MODEL_HELP)
    _mesh_arguments(parser)
    parser.add_argument("--json", action="store_true", help="print the whole analysis as JSON, not text")
    parser.add_argument("--csv", metavar="FILE", help="also write one CSV row per screw to FILE")
    parser.add_argument("--method", choices=("svd", "cofactor", "exact"), default="svd",
                        help="how reciprocal screw systems are computed (default: svd)")
    parser.add_argument("--space", choices=("spatial", "planar", "spherical"), default=None,
                        help="space of the CGK count: lambda = 6 spatial, 3 planar or spherical "
                             "(default: the registered model's space, else spatial)")
    _selection_arguments(parser)
    _pose_arguments(parser)
    parser.add_argument("--point", metavar="X,Y,Z", default=None,
                        help="also report the velocity rank of this point of the tip (in the tip frame)")
    parser.add_argument("--close", action="store_true",
                        help="close the loops from the pose given first (the actuated joints held); without "
                             "it a pose whose loops are open is refused with the gap")
    parser.add_argument("--tol", type=float, default=None, metavar="TOL",
                        help="relative tolerance of the rank decisions (default 1e-9; a file's rounded "
                             "numbers raise it to their precision)")


@subcommand("analyze", help="analyze a mechanism: constraint and freedom systems, DOF, motion type, CGK",
            configure=_configure_analyze)
def _analyze(args: argparse.Namespace) -> int:
    # Lazy: keep `storm --help` fast.
    import json

    from storm_core import analyze
    from storm_core.analysis import pose_check
    from storm_core.io import NotAMechanismError, analysis_dict, registered_space, write_csv
    from storm_sim.app._models import floating_bases, open_model, parse_point, pose, whole_body

    if args.csv:
        _output(args.csv, None, "--csv")
    point = parse_point(args.point)
    try:
        model = open_model(args)
    except NotAMechanismError:  # not a chain, a loop or legs to one platform: the whole graph
        return _analyze_graph(args)
    q = pose(args, model)
    if args.close and model.mechanism.program.closures.shape[0]:
        closed = model.mechanism.close(q)
        if not bool(closed.converged):
            raise ValueError(f"--close: the loops do not close from that pose (error "
                             f"{float(closed.error):.2e})")
        q = closed.q
    space = args.space or registered_space(args.model) or "spatial"
    tol = {} if args.tol is None else {"tol": args.tol}
    analysis = analyze(model.mechanism_at(q), q, method=args.method, space=space, **tol)  # type: ignore[arg-type]
    check = whole_body(args, model, pose_check(analysis, model, point=point))
    if args.csv:
        write_csv(analysis, args.csv)
    if args.json:
        data = analysis_dict(analysis)
        data["pose"] = check.to_dict()
        print(json.dumps(data, indent=2, allow_nan=False))
    else:
        print("\n".join([analysis.report(), *floating_bases(model), *check.lines()]))
    return 0


def _analyze_graph(args: argparse.Namespace) -> int:
    """``storm analyze`` of a file whose graph is none of the mechanism shapes (loops inside legs, a coupling
    across legs): the whole-body mobility and the twists of ``--tip`` (default: the last body) relative to
    ``--base`` (default: the root) by :func:`storm_core.analyze_graph`; ``--q`` by coordinate name."""
    import json

    from storm_core import analyze_graph
    from storm_core.io import parse_assignments
    from storm_sim.app._models import whole_graph

    for flag, value in (("--keyframe", args.keyframe), ("--random-pose", args.random_pose),
                        ("--point", args.point), ("--csv", args.csv)):
        if value is not None:
            raise ValueError(f"{flag}: {args.model} is analysed as a graph of bodies and joints, which takes "
                             "--q, --tip, --base, --close and --tol only")
    graph = whole_graph(args)
    values = parse_assignments(args.q_values, f"{args.model}: --q") if args.q_values else {}
    tol = {} if args.tol is None else {"tol": args.tol}
    result = analyze_graph(graph, graph.configuration(values), body=args.tip, relative_to=args.base,
                           close=args.close, **tol)
    print(json.dumps(result.to_dict(), indent=2, allow_nan=False) if args.json else result.report())
    return 0



def _configure_sweep(parser: argparse.ArgumentParser) -> None:
    from storm_sim.app._sweep_cli import configure  # Lazy: keep `storm --help` fast.

    configure(parser)


@subcommand("sweep", help="DOF, singularities and transmission indices over a grid or random samples of "
            "actuated values and design parameters", configure=_configure_sweep)
def _sweep(args: argparse.Namespace) -> int:
    from storm_sim.app._sweep_cli import run

    return run(args)

# ---- render, video, demo (issue 5) ----------------------------------------------------------------
#: Image sizes allowed for ``render`` and ``video``, in pixels per side.
SIZE_RANGE = (16, 4096)
#: ``video``: the longest simulation (seconds), the frame-rate range (frames per second) and the most frames.
VIDEO_SECONDS, VIDEO_FPS, VIDEO_FRAMES = 600.0, (1.0, 120.0), 20_000
#: ``validate``: the longest run per seed (seconds), the most seeds, the most simulated seconds in all
#: (seconds x seeds; every step of a run is kept in memory, about a megabyte per simulated second).
VALIDATE_SECONDS, VALIDATE_SEEDS, VALIDATE_TOTAL = 120.0, 32, 600.0


def _size(text: str, name: str = "size") -> tuple[int, int]:
    """``"WxH"`` -> ``(W, H)``, both integers in :data:`SIZE_RANGE`."""
    parts = text.lower().split("x")
    try:
        width, height = (int(p) for p in parts)
    except ValueError:
        raise ValueError(f"{name}: expected WIDTHxHEIGHT in pixels (e.g. 480x360), got {text[:60]!r}"
                         ) from None
    lo, hi = SIZE_RANGE
    if not (lo <= width <= hi and lo <= height <= hi):
        raise ValueError(f"{name}: width and height must be in {lo}..{hi} pixels, got {text[:60]!r}")
    return width, height


def _output(path: str, suffix: str | None, name: str = "output") -> str:
    """``path`` as a file this command can write: the ``suffix`` (if given), not a folder, in an existing
    folder, and writable (tried by opening it for appending; a file created by the trial is removed)."""
    import os
    from pathlib import Path

    out = Path(path)
    if suffix is not None and out.suffix.lower() != suffix:
        raise ValueError(f"{name}: {path!r} is not a {suffix} file")
    if out.is_dir():
        raise ValueError(f"{name}: {path!r} is a folder, expected a file name")
    if not out.parent.is_dir():
        raise FileNotFoundError(f"{name}: folder {str(out.parent)!r} does not exist")
    existed = out.exists()
    try:
        with open(out, "ab"):
            pass
    except OSError as exc:
        raise ValueError(f"{name}: cannot write {path!r} ({exc.strerror or exc})") from None
    if not existed:
        os.unlink(out)
    return path


def _in_range(value: float, name: str, lo: float, hi: float, *, low_open: bool = False) -> None:
    import math

    ok = math.isfinite(value) and (lo < value if low_open else lo <= value) and value <= hi
    if not ok:
        interval = f"({lo:g}, {hi:g}]" if low_open else f"[{lo:g}, {hi:g}]"
        raise ValueError(f"{name}: must be in {interval}, got {value!r}")


def _rendering(run: Run) -> Run:
    """Report a missing off-screen OpenGL backend, and a video file that cannot be written after all
    (a full disk), like the other errors: one line, exit code 2."""

    def wrapped(args: argparse.Namespace) -> int:
        from storm_sim.render._gl import RenderBackendError

        try:
            return run(args)
        except RenderBackendError as error:
            print(f"{PROG}: error: {error}", file=sys.stderr)
            return EXIT_USAGE
        except RuntimeError as error:  # the video writer's (mediapy, ffmpeg) failure to write the file
            if not str(error).startswith("Error writing"):
                raise
            first = str(error).strip().splitlines()[0]  # ffmpeg's log follows
            print(f"{PROG}: error: output: {_one_line(first)}", file=sys.stderr)
            return EXIT_USAGE

    return wrapped


def _model_arguments(parser: argparse.ArgumentParser, suffix: str, size: str) -> None:
    parser.add_argument("model", metavar="NAME|FILE", help=MODEL_HELP)
    parser.add_argument("-o", "--output", metavar=f"FILE{suffix}", required=True,
                        help=f"the {suffix} file to write")
    parser.add_argument("--camera", metavar="CAM", default=None,
                        help="AZ,EL[,DIST] (degrees, degrees, multiples of the model size) or a camera name "
                             "of the MuJoCo model (default: a view framing the model)")
    _mesh_arguments(parser)
    parser.add_argument("--size", metavar="WxH", default=size,
                        help=f"image size in pixels, {SIZE_RANGE[0]} to {SIZE_RANGE[1]} a side "
                             f"(default {size})")
    _selection_arguments(parser)


def _configure_render(parser: argparse.ArgumentParser) -> None:
    _model_arguments(parser, ".png", "960x720")
    _pose_arguments(parser)


@subcommand("render", help="render a still of a mechanism with its leg constraint wrenches and platform "
                           "twists", configure=_configure_render)
@_rendering
def _render(args: argparse.Namespace) -> int:
    size = _size(args.size)
    out = _output(args.output, ".png")
    # Lazy: keep `storm --help` fast.
    from pathlib import Path

    from storm_core.io import registered_names, registered_space
    from storm_sim.app._models import open_model, pose
    from storm_sim.render._scenes import parse_camera

    camera = parse_camera(args.camera)
    chosen = [args.tip, args.base, args.q_values, args.keyframe, args.random_pose]
    if all(v is None for v in chosen) and args.model not in registered_names() and Path(args.model).is_file():
        # a file at its own pose: robots (MJCF, URDF) with their own geoms and meshes
        # (storm_sim.render._foreign)
        from storm_sim.render._foreign import render_file

        note = render_file(args.model, out, size=size, camera=camera, package_paths=args.package_paths,
                           allow_outside=args.allow_outside_paths)
        print(f"wrote {out} ({size[0]}x{size[1]})" + (f"; {note}" if note else ""))
        return 0
    model = open_model(args)
    q = pose(args, model)
    from storm_sim.model._mjcf import build_sim
    from storm_sim.render._scenes import render_mechanism

    sim = build_sim(model.mechanism, q)
    render_mechanism(sim, out, size=size, camera=camera, space=registered_space(args.model) or "spatial")
    print(f"wrote {out} ({size[0]}x{size[1]})")
    return 0


def _configure_video(parser: argparse.ArgumentParser) -> None:
    _model_arguments(parser, ".mp4", "480x360")
    parser.add_argument("--seconds", type=float, default=3.0,
                        help=f"simulated seconds, up to {VIDEO_SECONDS:g} (default 3)")
    parser.add_argument("--fps", type=float, default=20.0,
                        help=f"frames per second, {VIDEO_FPS[0]:g} to {VIDEO_FPS[1]:g}, at most "
                             f"{VIDEO_FRAMES} frames in all (default 20)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the random actuation (default 0)")


@subcommand("video", help="simulate a mechanism under random actuation and render an MP4 with its screw "
                          "systems recomputed from the simulated state at every frame",
            configure=_configure_video)
@_rendering
def _video(args: argparse.Namespace) -> int:
    import math

    size = _size(args.size)
    if size[0] % 2 or size[1] % 2:
        raise ValueError(f"size: width and height must be even for H.264 video, got {args.size!r}")
    _in_range(args.seconds, "seconds", 0.0, VIDEO_SECONDS, low_open=True)
    _in_range(args.fps, "fps", *VIDEO_FPS)
    if not 0 <= args.seed < 2**32:
        raise ValueError(f"seed: must be in 0..{2**32 - 1}, got {args.seed}")
    if args.seconds * args.fps > VIDEO_FRAMES:
        raise ValueError(f"seconds x fps: at most {VIDEO_FRAMES} frames, got {args.seconds:g} s x "
                         f"{args.fps:g} fps = {math.ceil(args.seconds * args.fps)}")
    out = _output(args.output, ".mp4")
    from storm_core.io import registered_space
    from storm_sim.app._models import is_mjcf_file, open_model
    from storm_sim.render._scenes import parse_camera

    camera = parse_camera(args.camera)
    if is_mjcf_file(args.model):
        # an MJCF robot is simulated as written, with its own geoms and meshes (as `storm render` draws it)
        from storm_sim.render._foreign import video_robot_file

        video = video_robot_file(args.model, out, seconds=args.seconds, fps=args.fps, size=size,
                                 camera=camera, seed=args.seed, tip=args.tip, base=args.base,
                                 package_paths=args.package_paths, allow_outside=args.allow_outside_paths)
    else:
        model = open_model(args)
        from storm_sim.model._mjcf import build_sim
        from storm_sim.render._scenes import simulate_video

        # a URDF or SDF robot moves with its own meshes (they replace the capsules; a mesh that cannot be
        # used stops here with its message, as in `storm render`)
        sim = build_sim(model.mechanism, visuals=getattr(model, "visuals", None) or None)
        video = simulate_video(sim, out, seconds=args.seconds, fps=args.fps, size=size, camera=camera,
                               seed=args.seed, space=registered_space(args.model) or "spatial")
    stale = f", {video.stale} frames drew the previous overlays" if video.stale else ""
    print(f"wrote {out} ({video.frames} frames, {video.size[0]}x{video.size[1]}, {video.fps:g} fps) in "
          f"{video.seconds:.1f} s; overlays recomputed from the simulated state at every frame "
          f"({1e3 * video.analysis_seconds / max(video.frames, 1):.1f} ms/frame){stale}")
    return 0


def _configure_demo(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", metavar="DIR", default="demo-output",
                        help="folder to write into (default demo-output; created if needed)")
    parser.add_argument("--quick", action="store_true",
                        help="smaller images, shorter videos and validation runs")


@subcommand("demo", help="analyse, validate and render the paper's headline mechanisms into one folder "
                         "with an index.html", configure=_configure_demo)
@_rendering
def _demo(args: argparse.Namespace) -> int:
    from storm_sim.app._demo import run_demo

    result = run_demo(args.out, quick=args.quick, log=sys.stderr)
    print(f"wrote {result.index} ({len(result.files)} files) in {result.timings['total']:.1f} s")
    return 0


def _configure_validate(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("model", metavar="NAME|FILE", nargs="?", help=MODEL_HELP)
    parser.add_argument("--all", action="store_true", help="validate every registered model")
    _mesh_arguments(parser)
    parser.add_argument("--seconds", type=float, default=2.0, metavar="S",
                        help=f"simulated seconds per seed, up to {VALIDATE_SECONDS:g} (default: 2)")
    parser.add_argument("--seeds", type=int, default=2, metavar="K",
                        help=f"number of random seeds, 1 to {VALIDATE_SEEDS}; seconds x seeds at most "
                             f"{VALIDATE_TOTAL:g} (default: 2)")
    parser.add_argument("--json", metavar="FILE", help="also write every check's figures to FILE as JSON")
    _selection_arguments(parser)


@subcommand("validate", help="check the screw analysis against MuJoCo: freedoms, span, work, closure, cables "
                             "(exit status 0 agrees, 1 disagrees, 2 bad input, 3 inconclusive: the run was "
                             "too short to decide, give more --seconds)", configure=_configure_validate)
def _validate(args: argparse.Namespace) -> int:
    # Lazy: keep `storm --help` fast (MuJoCo is imported here).
    import json

    from storm_core import library_names
    from storm_sim.validation._motion import Excitation
    from storm_sim.validation._validation import open_target, summary_table, validate

    if args.all == (args.model is not None):
        raise ValueError("model: give either NAME|FILE or --all")
    _in_range(args.seconds, "--seconds", 0.0, VALIDATE_SECONDS, low_open=True)
    if not 1 <= args.seeds <= VALIDATE_SEEDS:
        raise ValueError(f"--seeds: must be in 1..{VALIDATE_SEEDS}, got {args.seeds}")
    if args.seconds * args.seeds > VALIDATE_TOTAL:
        raise ValueError(f"--seconds x --seeds: at most {VALIDATE_TOTAL:g} simulated seconds in all, got "
                         f"{args.seconds:g} x {args.seeds} = {args.seconds * args.seeds:g}")
    if args.json:
        _output(args.json, None, "--json")
    targets = list(library_names()) if args.all else [args.model]
    excitation = Excitation(seconds=args.seconds, seeds=tuple(range(args.seeds)))
    results = []
    for target in targets:
        sim = open_target(target, tip=args.tip, base=args.base, package_paths=args.package_paths,
                          allow_outside=args.allow_outside_paths)
        result = validate(sim, excitation, name=str(target))
        print(result.report(), flush=True)
        results.append(result)
    failed = [r.name for r in results if r.verdict == "DISAGREES"]
    unsure = [r.name for r in results if r.verdict == "INCONCLUSIVE"]
    if len(results) > 1:
        print("\n" + summary_table(results))
        print(f"{len(results) - len(failed) - len(unsure)}/{len(results)} models agree"
              + (f"; disagree: {', '.join(failed)}" if failed else "")
              + (f"; inconclusive: {', '.join(unsure)}" if unsure else ""))
    if args.json:
        text = json.dumps([r.to_dict() for r in results], indent=2, default=float) + "\n"
        try:
            with open(args.json, "w", encoding="utf-8") as handle:
                handle.write(text)
        except OSError as exc:
            raise OSError(f"--json: cannot write {args.json!r} ({exc.strerror or exc})") from None
    return 1 if failed else EXIT_INCONCLUSIVE if unsure else 0


def _configure_gui(parser: argparse.ArgumentParser) -> None:
    from storm_sim.gui._cli import configure_gui  # Lazy: imports neither viser nor MuJoCo.

    configure_gui(parser)


@subcommand("gui", help="serve the designer's page in the browser (3D mechanism, screw systems, sliders) on "
                        "127.0.0.1", configure=_configure_gui)
def _gui(args: argparse.Namespace) -> int:
    from storm_sim.gui._cli import run_gui

    return run_gui(args)


class _Version(argparse.Action):
    """``--version``: the installed version, looked up only when asked (importlib.metadata is slow)."""

    def __init__(self, option_strings: Sequence[str], dest: str, **kwargs: Any) -> None:
        super().__init__(option_strings, dest, nargs=0, help="show program's version number and exit")

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace, values: Any,
                 option_string: str | None = None) -> None:
        from storm_sim import __version__

        print(f"{PROG} {__version__}")
        parser.exit()


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every registered subcommand."""
    parser = argparse.ArgumentParser(
        prog=PROG,
        description="STORM-Sim: screw-theory analysis of robot mechanisms, validated in MuJoCo.",
    )
    parser.add_argument("--version", action=_Version)
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for command in SUBCOMMANDS.values():
        sub = commands.add_parser(command.name, help=command.help, description=command.help)
        if command.configure is not None:
            command.configure(sub)
        sub.set_defaults(run=command.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``storm`` with ``argv`` (default: ``sys.argv[1:]``) and return the exit code."""
    import warnings

    parser = build_parser()
    args = parser.parse_args(argv)  # Usage errors exit 2 through argparse.
    run: Run = args.run
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _show_warning
            return run(args)
    except (ValueError, OSError) as error:  # FileNotFoundError is an OSError.
        print(f"{PROG}: error: {_one_line(str(error))}", file=sys.stderr)
        return EXIT_USAGE


#: Longest message the CLI prints on one line (a safety net; messages echo values through
#: :func:`storm_core._validate.shown`, which already cuts them).
MESSAGE_CHARS = 2000


def _one_line(message: str) -> str:
    """``message`` on one line (line breaks as spaces), cut to :data:`MESSAGE_CHARS` characters."""
    text = " ".join(message.split("\n")).replace("\r", " ")
    return text if len(text) <= MESSAGE_CHARS else text[:MESSAGE_CHARS] + "..."


def _show_warning(message: Warning | str, category: type[Warning], filename: str, lineno: int,
                  file: object = None, line: str | None = None) -> None:
    """Warnings (a mesh the analysis does not need, say) as one ``storm: warning: ...`` line on stderr."""
    print(f"{PROG}: warning: {_one_line(str(message))}", file=sys.stderr)


if __name__ == "__main__":
    sys.exit(main())
