"""Write every registered model as mechanism XML: ``python -m storm_core.library._write_library [FOLDER]``.

The default folder is ``assets/mechanisms`` of the checkout this module lives in (run it from the
source tree, ``PYTHONPATH=. python -m storm_core.library._write_library``, after changing a model).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from storm_core.io._xml import write_library

#: ``assets/mechanisms`` next to this package (the source tree's folder of model files).
DEFAULT_FOLDER = Path(__file__).resolve().parents[2] / "assets" / "mechanisms"


def main(argv: Sequence[str] | None = None) -> int:
    """Write the files and print their paths; returns the exit code."""
    parser = argparse.ArgumentParser(prog="python -m storm_core.library._write_library",
                                     description="Write every registered model to FOLDER/<name>.xml.")
    parser.add_argument("folder", nargs="?", default=str(DEFAULT_FOLDER),
                        help=f"where to write (default: {DEFAULT_FOLDER})")
    args = parser.parse_args(argv)
    for path in write_library(args.folder):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
