"""Conformal prediction over decision sequences (paper: "Constructing Prediction Sets").

Calibration lifts each calibration mission to a sequence: along its ground-truth plan, the
score the LLM gives the ground-truth decision at every step; the sequence score is the
minimum over the steps and the non-conformity score is ``r = 1 - min``. The threshold
``q_bar`` is the ``ceil((M + 1)(1 - alpha))``-th smallest of the M scores, i.e. the
``ceil((M + 1)(1 - alpha)) / M`` empirical quantile (numpy's ``inverted_cdf``). When that
rank exceeds M there are too few calibration sequences for the requested level and
``q_bar = 1``: every prediction set is the whole decision set.

Two deliberate choices, both for an exact guarantee:

- The quantile is the order statistic itself. numpy's ``method="higher"`` at level k/M
  returns the (k + 1)-th smallest score whenever k < M, which is valid but needlessly
  conservative (more help requests).
- Membership is ``g(s) >= 1 - q_bar``. The paper writes ``>``; with a discrete mission
  distribution a test mission can repeat a calibration mission exactly, and a strict
  inequality would then exclude its ground-truth decision at the calibrated score, breaking
  ``P(tau in C) >= 1 - alpha``. With ``>=``, a sequence is in the causal set iff
  ``r <= q_bar``, which is what the split-conformal argument proves.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from core.errors import UserError


@dataclass(frozen=True, slots=True)
class Calibration:
    """The result of calibrating on M sequences at coverage level ``1 - alpha``."""

    alpha: float
    nonconformity: tuple[float, ...]
    q_bar: float

    @property
    def threshold(self) -> float:
        """The score a decision needs to enter the prediction set: ``1 - q_bar``."""
        return 1.0 - self.q_bar

    @property
    def m(self) -> int:
        """The number of calibration sequences."""
        return len(self.nonconformity)


def sequence_nonconformity(ground_truth_scores: Sequence[float]) -> float:
    """``1 - min_t g(s_t | l(t))`` for one calibration sequence of ground-truth scores."""
    if not ground_truth_scores:
        raise ValueError("a calibration sequence needs at least one step")
    return 1.0 - min(ground_truth_scores)


def quantile_rank(m: int, alpha: float) -> int:
    """The 1-based rank ``ceil((M + 1)(1 - alpha))`` of ``q_bar`` among the sorted scores.

    The product is rounded to 12 decimals first so that, e.g., M = 9 and alpha = 0.1 give
    rank 9 and not 10 through floating-point noise.
    """
    return math.ceil(round((m + 1) * (1.0 - alpha), 12))


def check_alpha(alpha: float) -> None:
    """Refuse an alpha outside (0, 1), before anything slow is done with it."""
    if not 0.0 < alpha < 1.0:
        raise UserError(
            f"alpha must lie strictly between 0 and 1 (the mission success target is "
            f"1 - alpha); got {alpha}."
        )


def calibrate(nonconformity: Sequence[float], alpha: float) -> Calibration:
    """Compute ``q_bar`` from the calibration sequences' non-conformity scores."""
    check_alpha(alpha)
    if not nonconformity:
        raise UserError("Calibration needs at least one calibration mission; got none.")
    scores = tuple(float(r) for r in nonconformity)
    if any(not 0.0 <= r <= 1.0 for r in scores):
        raise ValueError("non-conformity scores 1 - g must lie in [0, 1]")
    rank = quantile_rank(len(scores), alpha)
    q_bar = 1.0 if rank > len(scores) else sorted(scores)[rank - 1]
    return Calibration(alpha=alpha, nonconformity=scores, q_bar=q_bar)


def inconsistency(calibration: Calibration) -> str | None:
    """What is wrong with a calibration read from a file or a log, as a phrase; None when
    alpha is in (0, 1), every score in [0, 1] and q_bar is the one they give.

    A stored q_bar is never trusted: it decides which decisions go through without help, so
    it must be the quantile of the stored scores at the stored alpha.
    """
    alpha, scores = calibration.alpha, calibration.nonconformity
    if not 0.0 < alpha < 1.0:
        return f"alpha = {alpha} is not strictly between 0 and 1"
    if not scores:
        return "it holds no non-conformity scores"
    outside = next((r for r in scores if not 0.0 <= r <= 1.0), None)
    if outside is not None:
        return f"the non-conformity score {outside} is not in [0, 1]"
    expected = calibrate(scores, alpha).q_bar
    if not math.isclose(calibration.q_bar, expected, rel_tol=0.0, abs_tol=1e-12):
        return (
            f"q_bar = {calibration.q_bar}, but its {len(scores)} scores at alpha = {alpha} "
            f"give q_bar = {expected}"
        )
    return None


def prediction_set(probabilities: Sequence[float], calibration: Calibration) -> tuple[int, ...]:
    """Indices of the decisions in ``C(l) = {s : g(s | l) >= 1 - q_bar}``, best first.

    Ties in score keep the decisions' own order. The set may be empty (no decision is
    confident enough); the planner asks for help then, as for a set of two or more.
    """
    full = calibration.q_bar >= 1.0
    chosen = [i for i, p in enumerate(probabilities) if full or p >= calibration.threshold]
    return tuple(sorted(chosen, key=lambda i: -probabilities[i]))


def sequence_covered(ground_truth_scores: Sequence[float], calibration: Calibration) -> bool:
    """Whether a ground-truth plan lies in the causal prediction set (in every step's set).

    By Proposition 1 of the paper this is the event ``r <= q_bar`` for the sequence's
    non-conformity score, which is what the coverage guarantee bounds.
    """
    return calibration.q_bar >= 1.0 or min(ground_truth_scores) >= calibration.threshold
