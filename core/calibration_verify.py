"""Re-score a calibration file's draw and check every number it stores.

A signature says who wrote a file; only scoring the draw again says whether its numbers are
the model's. The draw (distribution, seed, M) is drawn again, each mission's ground truth is
scored with the model the file names, and every score is compared with the stored one; the
first that differs by more than the tolerance is named. Scores computed on another CPU or
number of threads differ in the last digits (float32 about 1e-6 between AVX2 and AMX
kernels), hence a tolerance rather than equality.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from core.calibration import CalibrationFile, ground_truth_scores
from core.llm.backend import ScoringBackend
from core.prompt.builder import PromptBuilder
from core.scenario.model import Scenario
from core.truth.distributions import draw

DEFAULT_TOLERANCE = 1e-4
"""The largest difference of a score taken as the same: far above float noise, far below
what moves a prediction set."""


@dataclass(frozen=True, slots=True)
class Verdict:
    """What re-scoring found: steps compared, the largest difference, the first mismatch."""

    missions: int
    steps: int
    largest: float
    mismatch: str | None
    """The first difference beyond the tolerance, as a phrase; None when there is none."""


def verify(
    stored: CalibrationFile,
    scenario: Scenario,
    scorer: ScoringBackend,
    builder: PromptBuilder,
    *,
    tolerance: float = DEFAULT_TOLERANCE,
    progress: Callable[[int, int], None] | None = None,
) -> Verdict:
    """Draw ``stored``'s missions again and compare each ground-truth score with the model's.

    The caller has checked the file's provenance against ``scorer`` and ``builder``.
    """
    m = stored.calibration.m
    drawn = [
        d.sample.mission
        for d in draw(scenario, stored.distribution, stored.seed, m, unique_only=True)
    ]
    steps, largest = 0, 0.0
    for number, (mission, named, kept) in enumerate(
        zip(drawn, stored.missions, stored.scores, strict=True), start=1
    ):
        if mission.id != named:
            found = f"mission {number} of the draw is {mission.id!r}, the file names {named!r}"
            return Verdict(number - 1, steps, largest, found)
        scores = ground_truth_scores(
            scenario,
            mission,
            scorer,
            builder,
            method=stored.provenance.method,
            padded=stored.provenance.padded,
        )
        if len(scores) != len(kept):
            found = (
                f"mission {number} ({named}) has {len(scores)} ground-truth steps, the file "
                f"{len(kept)}"
            )
            return Verdict(number - 1, steps, largest, found)
        for step, (score, stated) in enumerate(zip(scores, kept, strict=True), start=1):
            largest = max(largest, abs(score - stated))
            if abs(score - stated) > tolerance:
                found = (
                    f"mission {number} ({named}), step {step}: the model scores the ground "
                    f"truth {score:.6f}, the file says {stated:.6f}"
                )
                return Verdict(number - 1, steps + step, largest, found)
        steps += len(scores)
        if progress is not None:
            progress(number, m)
    return Verdict(m, steps, largest, None)
