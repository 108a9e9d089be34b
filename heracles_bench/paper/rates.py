"""Outcomes of mission runs, and the rates the paper reports, averaged over calibration draws.

Two help rates, kept apart because they answer different questions:

- the per-mission help rate: the share of missions in which the robot asked at least once
  (the paper's "help rate");
- the per-step help rate: the share of all decisions at which the robot asked.

Each calibration draw gives one rate per figure (a mean over the validation scenarios, or
for the per-step rate the decisions of all scenarios pooled); the reported figure is the
mean over draws.
"""

from __future__ import annotations

import random
import statistics
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from core.conformal import calibrate


@dataclass(frozen=True, slots=True)
class Outcome:
    """What one mission run came to."""

    success: bool
    decisions: int
    """Decisions scored (each may or may not have asked for help)."""
    help_requests: int
    llm_seconds: float
    """The model's time for this run's scores (as measured when each was computed)."""
    set_aside: bool = False
    """Whether a sub-task went to Sigma_unc (a halt or a block) during the run."""

    def __post_init__(self) -> None:
        if not 0 <= self.help_requests <= self.decisions:
            raise ValueError("a run asks for help at most once per decision")

    @property
    def asked(self) -> bool:
        """Whether the robot asked for help at least once."""
        return self.help_requests > 0

    @property
    def rescued(self) -> bool:
        """Set a sub-task aside and still succeeded: the symbolic planner's alternative."""
        return self.set_aside and self.success

    @property
    def rescued_by_help(self) -> bool:
        """Asked for help and succeeded: a help answer got the mission through."""
        return self.asked and self.success


@dataclass(frozen=True, slots=True)
class Rates:
    """Success and help over a set of runs."""

    success: float
    help_mission: float
    help_step: float
    missions: int
    decisions: int
    rescued: float = 0.0
    """Share of runs that set a sub-task aside and still succeeded."""
    rescued_by_help: float = 0.0
    """Share of runs that asked for help and succeeded."""
    llm_seconds: float = 0.0
    """Mean model time per run."""


def rates(outcomes: Sequence[Outcome]) -> Rates:
    """Success and help rates over ``outcomes`` (one per validation scenario)."""
    if not outcomes:
        raise ValueError("rates need at least one outcome")
    decisions = sum(o.decisions for o in outcomes)
    asked = sum(o.help_requests for o in outcomes)
    return Rates(
        success=sum(o.success for o in outcomes) / len(outcomes),
        help_mission=sum(o.asked for o in outcomes) / len(outcomes),
        help_step=asked / decisions if decisions else 0.0,
        missions=len(outcomes),
        decisions=decisions,
        rescued=sum(o.rescued for o in outcomes) / len(outcomes),
        rescued_by_help=sum(o.rescued_by_help for o in outcomes) / len(outcomes),
        llm_seconds=statistics.fmean(o.llm_seconds for o in outcomes),
    )


def mean_rates(per_draw: Sequence[Rates]) -> Rates:
    """The mean over calibration draws of each rate (counts are means too, rounded)."""
    if not per_draw:
        raise ValueError("averaging needs at least one draw")
    return Rates(
        success=statistics.fmean(r.success for r in per_draw),
        help_mission=statistics.fmean(r.help_mission for r in per_draw),
        help_step=statistics.fmean(r.help_step for r in per_draw),
        missions=round(statistics.fmean(r.missions for r in per_draw)),
        decisions=round(statistics.fmean(r.decisions for r in per_draw)),
        rescued=statistics.fmean(r.rescued for r in per_draw),
        rescued_by_help=statistics.fmean(r.rescued_by_help for r in per_draw),
        llm_seconds=statistics.fmean(r.llm_seconds for r in per_draw),
    )


def calibration_subsets(
    pool: int, held_out: Sequence[int | None], m: int, draws: int, seed: int
) -> list[list[tuple[int, ...]]]:
    """For each draw and each test scenario, ``m`` pool indices drawn without replacement.

    ``held_out[i]`` is test scenario ``i``'s own index in the pool, which its calibration
    set never contains (None for a test scenario outside the pool). When the validation
    scenarios are the pool (leave-one-out), the test scenario and its calibration set are
    a uniformly random subset of the pool, which makes them exchangeable. ``m`` is capped
    at the number of pool scenarios available.
    """
    subsets = []
    for d in range(draws):
        rng = random.Random(f"paper-calibration-{seed}-{d}")
        row = []
        for own in held_out:
            others = [j for j in range(pool) if j != own]
            row.append(tuple(rng.sample(others, min(m, len(others)))))
        subsets.append(row)
    return subsets


def q_bar(nonconformity: Sequence[float], subset: Sequence[int], alpha: float) -> float:
    """q_bar at level ``alpha`` from the pool's scores at ``subset``."""
    return calibrate([nonconformity[j] for j in subset], alpha).q_bar


def averaged(
    subsets: Sequence[Sequence[Sequence[int]]],
    nonconformity: Sequence[float],
    alpha: float,
    run: Callable[[int, float], Outcome],
) -> tuple[Rates, list[Rates]]:
    """Rates averaged over draws: scenario ``i`` of each draw runs at its own q_bar.

    ``run(i, q_bar)`` gives scenario ``i``'s outcome with that threshold (callers memoise
    it: a q_bar repeats across draws). Returns the mean and the per-draw rates.
    """
    per_draw = [
        rates([run(i, q_bar(nonconformity, subset, alpha)) for i, subset in enumerate(row)])
        for row in subsets
    ]
    return mean_rates(per_draw), per_draw
