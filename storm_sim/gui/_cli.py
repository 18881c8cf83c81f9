"""The arguments and body of ``storm gui`` (registered by :mod:`storm_sim.app.cli`). Importing this module
loads neither viser nor MuJoCo."""

from __future__ import annotations

import argparse

from storm_sim.gui._serve import DEFAULT_HOST, DEFAULT_MODEL, DEFAULT_PORT

GUI_HELP = "serve the designer's page (3D mechanism, screw systems, sliders) in the browser, on 127.0.0.1"


def configure_gui(parser: argparse.ArgumentParser) -> None:
    """``storm gui [NAME|FILE] [--host H] [--port P]`` and the mesh search options."""
    parser.add_argument("model", metavar="NAME|FILE", nargs="?", default=DEFAULT_MODEL,
                        help="a registered model (see `storm list`) or a mechanism XML, URDF, SDF or MJCF "
                             f"file (default {DEFAULT_MODEL})")
    parser.add_argument("--host", default=DEFAULT_HOST,
                        help=f"address to serve on (default {DEFAULT_HOST}: this machine only)")
    parser.add_argument("--port", type=int, default=DEFAULT_PORT,
                        help=f"port (default {DEFAULT_PORT}; the next free one if taken; 0: any free port)")
    parser.add_argument("--package-path", metavar="DIR", action="append", default=[], dest="package_paths",
                        help="a folder holding ROS packages / Gazebo models for mesh URIs (repeatable)")
    parser.add_argument("--allow-outside-paths", action="store_true",
                        help="read mesh files wherever the model file points")


def run_gui(args: argparse.Namespace) -> int:
    """Serve until Ctrl-C; exit code 0."""
    if not 0 <= args.port <= 65535:
        raise ValueError(f"--port: must be 0..65535, got {args.port}")
    from storm_sim.gui._serve import serve

    return serve(args.model, args.host, args.port, package_paths=args.package_paths,
                 allow_outside=args.allow_outside_paths, restore_signals=False)
