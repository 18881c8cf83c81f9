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

from storm_sim import __version__

PROG = "storm"
EXIT_USAGE = 2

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
    from storm_core import worked_examples_report  # Lazy: keep `storm --help` fast.

    print(worked_examples_report())
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every registered subcommand."""
    parser = argparse.ArgumentParser(
        prog=PROG,
        description="STORM-Sim: screw-theory analysis of robot mechanisms, validated in MuJoCo.",
    )
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for command in SUBCOMMANDS.values():
        sub = commands.add_parser(command.name, help=command.help, description=command.help)
        if command.configure is not None:
            command.configure(sub)
        sub.set_defaults(run=command.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``storm`` with ``argv`` (default: ``sys.argv[1:]``) and return the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)  # Usage errors exit 2 through argparse.
    run: Run = args.run
    try:
        return run(args)
    except (ValueError, OSError) as error:  # FileNotFoundError is an OSError.
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return EXIT_USAGE


if __name__ == "__main__":
    sys.exit(main())
