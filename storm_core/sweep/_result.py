"""The table of a sweep (:class:`SweepResult`): one row per sample, written as Parquet (pyarrow) or CSV."""

from __future__ import annotations

import os
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from storm_core.sweep._evaluate import COLUMNS
from storm_core.sweep._spec import Variable

PathLike = str | os.PathLike[str]


@dataclass(frozen=True)
class SweepResult:
    """One row per sample, in sample order (``columns``: name -> array of length N).

    The swept variables come first (their values), then: ``assembled`` (the loops closed with the actuated
    values held; a sample that does not is kept with ``problem`` saying why and the analysis columns
    empty: -1, NaN, False or ""), ``closure_error`` (largest residual after closing, m / rad), ``dof`` and
    ``motion_type`` ("1T2R") of the platform, ``mobility`` (joint-space DOF), ``constraint_singular``
    (the DOF differs from ``nominal_dof``, the DOF at the reference configuration and default design),
    ``actuation_singular`` (with the actuators locked the platform still moves), ``actuation_rank`` (rank
    of the actuation wrenches beyond the constraints, ``dof − locked DOF``; below ``dof`` at an actuation
    singularity), ``smallest_kept`` / ``largest_dropped`` (the margins of the platform constraint order
    decision), ``near_singular``, ``input_index`` / ``output_index`` (the smallest over the legs) and
    ``local_index`` (the transmission indices of :mod:`storm_core.sweep._transmission`; NaN where they
    do not apply) and ``problem``.
    """

    model: str
    variables: tuple[Variable, ...]
    columns: dict[str, np.ndarray] = field(repr=False)
    nominal_dof: int
    sampling: str  # "grid" or "random (seed S)"

    def __len__(self) -> int:
        return int(self.columns["assembled"].shape[0])

    @property
    def names(self) -> tuple[str, ...]:
        """The column names, in order."""
        return tuple(self.columns)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    def table(self) -> Any:
        """The columns as a ``pyarrow.Table`` (with the model and sampling as schema metadata)."""
        import pyarrow as pa

        arrays = {k: pa.array(v.tolist() if v.dtype == object else v) for k, v in self.columns.items()}
        meta = {"model": self.model, "sampling": self.sampling, "nominal_dof": str(self.nominal_dof),
                "variables": ",".join(f"{v.name}:{v.kind}" for v in self.variables)}
        return pa.table(arrays, metadata=meta)

    def write_parquet(self, path: PathLike) -> Path:
        """Write the table as Parquet; returns the path."""
        import pyarrow.parquet as pq

        p = Path(path)
        pq.write_table(self.table(), p)
        return p

    def write_csv(self, path: PathLike) -> Path:
        """Write the table as CSV (a header row of the column names); returns the path."""
        import pyarrow.csv as pc

        p = Path(path)
        pc.write_csv(self.table(), p)
        return p

    def summary(self) -> str:
        """A few lines: samples, how many assembled, DOF / motion types, singular counts, index ranges."""
        c = self.columns
        n, ok = len(self), c["assembled"]
        lines = [f"sweep of {self.model}: {n} samples ({self.sampling}) over "
                 f"{', '.join(v.name for v in self.variables) or 'nothing'}",
                 f"  assembled: {int(ok.sum())} of {n}" + (f" ({n - int(ok.sum())} do not assemble)"
                                                            if not ok.all() else "")]
        motions = Counter(str(m) for m in c["motion_type"][ok])
        lines.append("  motion types: " + (", ".join(f"{k} {v}" for k, v in motions.most_common()) or "none"))
        lines.append(f"  constraint singular: {int(c['constraint_singular'].sum())} "
                     f"(DOF != {self.nominal_dof}), "
                     f"actuation singular: {int(c['actuation_singular'].sum())}, near singular: "
                     f"{int(c['near_singular'].sum())}")
        lti = c["local_index"][ok]
        lti = lti[np.isfinite(lti)]
        if lti.size:
            lines.append(f"  local transmission index: min {lti.min():.3f}, median {np.median(lti):.3f}, "
                         f"max {lti.max():.3f}")
        return "\n".join(lines)


def joined(model: str, variables: tuple[Variable, ...], parts: list[dict[str, np.ndarray]], nominal_dof: int,
           sampling: str) -> SweepResult:
    """The result of the chunks' columns (in chunk order)."""
    names = [v.name for v in variables] + list(COLUMNS)
    cols = {k: np.concatenate([p[k] for p in parts]) if parts else np.zeros(0) for k in names}
    return SweepResult(model, variables, cols, nominal_dof, sampling)


__all__ = ["SweepResult", "joined"]
