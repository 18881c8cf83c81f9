"""``storm sweep --validate K``: K swept samples checked by simulation (:func:`storm_sim.validation.validate`
on the model assembled at the sample, :func:`storm_sim.build_sim`): first the sample nearest to each
singularity locus, then random assembled samples."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from storm_core.sweep import ModelSource, SweepResult

#: Simulated seconds per validated sample (one seed): short, a sweep may check several.
VALIDATE_SECONDS = 1.0


@dataclass(frozen=True)
class SampleCheck:
    """One validated sample: its ``index``, ``why`` it was picked, and the validation's ``verdict``."""

    index: int
    why: str
    verdict: str


def pick_samples(result: SweepResult, k: int, seed: int = 0) -> list[tuple[int, str]]:
    """``k`` assembled samples ``[(index, why)]``: for each locus, the sample on it (constraint or
    actuation singular) or, when none is, the one nearest to it (smallest constraint margin, smallest
    local transmission index); then random assembled samples."""
    ok = np.flatnonzero(result["assembled"])
    if k < 1 or ok.size == 0:
        return []
    picked: list[tuple[int, str]] = []

    def add(i: int, why: str) -> None:
        if len(picked) < k and i not in {p for p, _ in picked}:
            picked.append((int(i), why))

    for flag, label in (("constraint_singular", "constraint singular"),
                        ("actuation_singular", "actuation singular")):
        on = np.flatnonzero(result[flag] & result["assembled"])
        if on.size:
            add(int(on[0]), f"on the {label} locus")
    margin = result["largest_dropped"][ok] / np.maximum(result["smallest_kept"][ok], 1e-300)
    if np.isfinite(margin).any():
        add(int(ok[int(np.nanargmax(margin))]), "nearest to the constraint singular locus (margin ratio)")
    lti = result["local_index"][ok]
    if np.isfinite(lti).any():
        add(int(ok[int(np.nanargmin(lti))]), "nearest to the actuation singular locus (smallest local index)")
    rng = np.random.default_rng(seed)
    for i in rng.permutation(ok):
        add(int(i), "random assembled sample")
    return picked


def validate_samples(source: ModelSource, result: SweepResult, k: int, seconds: float = VALIDATE_SECONDS
                     ) -> list[SampleCheck]:
    """Validate ``k`` samples of ``result`` (:func:`pick_samples`) by simulation."""
    from storm_sim.model import build_sim
    from storm_sim.validation import Excitation, validate

    out = []
    for i, why in pick_samples(result, k):
        design = tuple((v.name, float(result[v.name][i])) for v in result.variables if v.kind == "parameter")
        mech = source.build(design)
        q = np.zeros(mech.nq)
        for v in result.variables:
            if v.kind == "coordinate":
                q[v.index] = result[v.name][i]
        try:
            sim = build_sim(mech, q)
            verdict = validate(sim, Excitation(seconds=seconds, seeds=(0,))).verdict
        except ValueError as exc:
            verdict = f"not simulated: {str(exc).splitlines()[0]}"
        out.append(SampleCheck(i, why, verdict))
    return out


__all__ = ["VALIDATE_SECONDS", "SampleCheck", "pick_samples", "validate_samples"]
