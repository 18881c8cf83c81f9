"""``storm sweep NAME|FILE --over NAME=LOW:HIGH[:N] ...``: a sweep (:func:`storm_core.sweep.sweep`) written
as a table (Parquet and CSV), plots and an HTML page, optionally with samples checked by simulation."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

#: ``--validate``: the most samples checked by simulation (each is a MuJoCo run of about a second).
MAX_VALIDATE = 32


def configure(parser: argparse.ArgumentParser) -> None:
    """The arguments of ``storm sweep``."""
    parser.add_argument("model", metavar="NAME|FILE",
                        help="a registered model (see `storm list`) or a mechanism XML, URDF or SDF file")
    parser.add_argument("--over", metavar="NAME=LOW:HIGH[:N]", action="append", default=[], required=True,
                        help="a swept actuated coordinate (e.g. leg1.P) or design parameter (e.g. height), "
                             "from LOW to HIGH in N grid points (repeatable; without N with --samples)")
    parser.add_argument("--samples", metavar="N", type=int, default=None,
                        help="N random samples (uniform in the --over ranges) instead of a grid")
    parser.add_argument("--seed", metavar="S", type=int, default=0, help="seed of the random samples")
    parser.add_argument("--workers", metavar="N", type=int, default=1,
                        help="local processes (default 1: this process)")
    parser.add_argument("--dask", metavar="tcp://HOST:PORT", default=None,
                        help="run the chunks on the Dask scheduler at this address")
    parser.add_argument("--chunk", metavar="N", type=int, default=None,
                        help="samples per chunk (default 4096, the batch analysis block)")
    parser.add_argument("--validate", metavar="K", type=int, default=0,
                        help="check K samples by simulation, first the nearest to each singularity locus")
    parser.add_argument("--out", metavar="DIR", default="sweep-output",
                        help="folder for samples.parquet, samples.csv, the plots and index.html")
    parser.add_argument("--no-transmission", action="store_true",
                        help="skip the transmission indices (faster; their columns are empty)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def _check(args: argparse.Namespace) -> Path:
    if args.workers < 1:
        raise ValueError(f"--workers: expected at least 1, got {args.workers}")
    if args.dask is not None and args.workers != 1:
        raise ValueError("--dask and --workers: give one engine")
    if args.dask is not None and not str(args.dask).startswith(("tcp://", "tls://", "inproc://")):
        raise ValueError(f"--dask: expected a scheduler address tcp://HOST:PORT, got {args.dask!r}")
    if not 0 <= args.validate <= MAX_VALIDATE:
        raise ValueError(f"--validate: expected 0..{MAX_VALIDATE}, got {args.validate}")
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out: {args.out!r} is a file, expected a folder")
    if not out.parent.is_dir():
        raise FileNotFoundError(f"--out: folder {str(out.parent)!r} does not exist")
    return out


def run(args: argparse.Namespace) -> int:
    """Run ``storm sweep``; the exit code."""
    from storm_core.sweep import SWEEP_CHUNK, ModelSource, sweep
    from storm_sim.app._sweep_report import write_page, write_plots

    out = _check(args)
    t0 = time.perf_counter()
    result = sweep(args.model, args.over, samples=args.samples, seed=args.seed, workers=args.workers,
                   dask=args.dask, chunk=args.chunk or SWEEP_CHUNK, progress=not args.quiet,
                   transmission=not args.no_transmission)
    seconds = time.perf_counter() - t0
    try:
        out.mkdir(exist_ok=True)
        files = [result.write_parquet(out / "samples.parquet").name,
                 result.write_csv(out / "samples.csv").name]
        plots = write_plots(result, out)
    except OSError as exc:
        raise ValueError(f"--out: cannot write into {args.out!r} ({exc.strerror or exc})") from None
    checks: list[tuple[int, str, str]] = []
    if args.validate:
        from storm_sim.app._sweep_validate import validate_samples

        checks = [(c.index, c.why, c.verdict)
                  for c in validate_samples(ModelSource.of(args.model), result, args.validate)]
    page = write_page(result, out, plots, files, checks, seconds)
    print(result.summary())
    print(f"  {len(result)} samples in {seconds:.1f} s ({len(result) / max(seconds, 1e-9):,.0f} samples/s)")
    for i, why, verdict in checks:
        print(f"  sample {i} ({why}): simulation {verdict}")
    print(f"wrote {page} with {', '.join(files + [f for f, _ in plots])}")
    return 0


__all__ = ["MAX_VALIDATE", "configure", "run"]
