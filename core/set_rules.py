"""How a planner turns one step's scores into its prediction set C.

A set rule is one part of a planner's algorithm (:mod:`core.planners`): the conformal
planners (HERACLEs, KnowNo) keep every decision whose probability reaches the calibrated
threshold 1 - q_bar, SayCan keeps its top-scored decision alone. The runner asks for help
when the set it gets is not one decision (:mod:`core.runner`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from core.conformal import Calibration, prediction_set
from core.llm.score import Score


@dataclass(frozen=True, slots=True)
class FormedSet:
    """A step's prediction set and the probability a member had to reach."""

    members: tuple[int, ...]
    threshold: float


class SetRule(Protocol):
    """Forms the prediction set of one step."""

    @property
    def calibrated(self) -> bool:
        """Whether the rule reads a calibration (a run then calibrates before it starts)."""
        ...

    def form(self, score: Score, calibration: Calibration | None) -> FormedSet:
        """The set of ``score``'s options under ``calibration`` (None: the run has none)."""
        ...


@dataclass(frozen=True, slots=True)
class ConformalSets:
    """Conformal prediction: every decision whose probability reaches 1 - q_bar. A run
    without a calibration (a planner's "without help" variant) takes the top-scored
    decision alone."""

    @property
    def calibrated(self) -> bool:
        """Always: the threshold comes from a calibration."""
        return True

    def form(self, score: Score, calibration: Calibration | None) -> FormedSet:
        """The decisions at or above the calibration's threshold."""
        if calibration is None:
            return FormedSet((score.best,), 0.0)
        return FormedSet(prediction_set(score.probabilities, calibration), calibration.threshold)


@dataclass(frozen=True, slots=True)
class TopDecision:
    """The top-scored decision alone (SayCan): the set is always one decision."""

    @property
    def calibrated(self) -> bool:
        """Never: no threshold is needed."""
        return False

    def form(self, score: Score, calibration: Calibration | None) -> FormedSet:
        """The most probable decision (the first on ties), whatever ``calibration`` says."""
        return FormedSet((score.best,), 0.0)


CONFORMAL = ConformalSets()
TOP_DECISION = TopDecision()
