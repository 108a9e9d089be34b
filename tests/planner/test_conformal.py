"""Conformal calibration and prediction sets: the quantile, the sets, and Theorem 1's coverage."""

from __future__ import annotations

import math
import random
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from core.calibration import CalibrationFile
from core.conformal import (
    calibrate,
    inconsistency,
    prediction_set,
    quantile_rank,
    sequence_covered,
    sequence_nonconformity,
)
from core.errors import UserError

unit = st.floats(min_value=0.0, max_value=1.0, allow_nan=False)
alphas = st.floats(min_value=0.01, max_value=0.99)


def test_nonconformity_is_one_minus_the_worst_step() -> None:
    assert sequence_nonconformity([0.9, 0.4, 0.8]) == pytest.approx(0.6)


def test_q_bar_is_the_ceil_rank_order_statistic() -> None:
    scores = [i / 20 for i in range(1, 21)]
    calibration = calibrate(scores, alpha=0.1)
    assert quantile_rank(20, 0.1) == 19
    assert calibration.q_bar == pytest.approx(0.95)
    assert calibration.threshold == pytest.approx(0.05)


def test_rank_is_not_pushed_up_by_rounding_noise() -> None:
    # (9 + 1) * (1 - 0.1) is 9.000000000000002 in floating point.
    assert quantile_rank(9, 0.1) == 9


@given(st.lists(unit, min_size=1, max_size=60), alphas)
def test_q_bar_matches_numpy_inverted_cdf(scores: list[float], alpha: float) -> None:
    calibration = calibrate(scores, alpha)
    rank = quantile_rank(len(scores), alpha)
    if rank > len(scores):
        assert calibration.q_bar == 1.0
    else:
        level = rank / len(scores)
        assert calibration.q_bar == np.quantile(scores, level, method="inverted_cdf")


@given(st.lists(unit, min_size=1, max_size=40), alphas, alphas)
def test_smaller_alpha_never_gives_a_smaller_q_bar(scores: list[float], a: float, b: float) -> None:
    low, high = sorted((a, b))
    assert calibrate(scores, low).q_bar >= calibrate(scores, high).q_bar


def test_too_few_calibration_missions_give_the_full_set() -> None:
    calibration = calibrate([0.1, 0.2], alpha=0.05)
    assert calibration.q_bar == 1.0
    assert prediction_set([0.0, 0.7, 0.3], calibration) == (1, 2, 0)


def test_prediction_set_is_sorted_thresholded_and_may_be_empty() -> None:
    calibration = calibrate([0.5] * 10, alpha=0.2)
    assert calibration.threshold == pytest.approx(0.5)
    assert prediction_set([0.1, 0.6, 0.3], calibration) == (1,)
    assert prediction_set([0.2, 0.5, 0.25, 0.05], calibration) == (1,)
    assert prediction_set([0.4, 0.35, 0.25], calibration) == ()
    tight = calibrate([0.8] * 10, alpha=0.2)
    assert prediction_set([0.3, 0.5, 0.2], tight) == (1, 0, 2)


@given(st.lists(unit, min_size=2, max_size=17), st.lists(unit, min_size=1, max_size=30), alphas)
def test_sets_hold_the_top_decision_whenever_they_are_non_empty(
    probabilities: list[float], scores: list[float], alpha: float
) -> None:
    chosen = prediction_set(probabilities, calibrate(scores, alpha))
    if chosen:
        assert probabilities[chosen[0]] == max(probabilities)
    assert list(chosen) == sorted(chosen, key=lambda i: -probabilities[i])


@pytest.mark.parametrize("alpha", [0.0, 1.0, -0.1, 1.5])
def test_alpha_outside_the_open_unit_interval_is_a_user_error(alpha: float) -> None:
    with pytest.raises(UserError, match="alpha must lie strictly between 0 and 1"):
        calibrate([0.2, 0.3], alpha)


def test_no_calibration_missions_is_a_user_error() -> None:
    with pytest.raises(UserError, match="at least one calibration mission"):
        calibrate([], 0.1)


def _coverage(
    draw_sequence: Callable[[random.Random], list[float]],
    m: int,
    alpha: float,
    trials: int,
    seed: int,
) -> float:
    rng = random.Random(seed)
    covered = 0
    for _ in range(trials):
        calibration_set = [draw_sequence(rng) for _ in range(m)]
        calibration = calibrate([sequence_nonconformity(s) for s in calibration_set], alpha)
        covered += sequence_covered(draw_sequence(rng), calibration)
    return covered / trials


def _lower_bound(target: float, trials: int) -> float:
    """Three binomial standard deviations below the guaranteed coverage."""
    return target - 3 * math.sqrt(target * (1 - target) / trials)


@pytest.mark.parametrize("alpha", [0.1, 0.05, 0.2])
def test_coverage_of_continuous_scores_reaches_one_minus_alpha(alpha: float) -> None:
    def sequence(rng: random.Random) -> list[float]:
        return [rng.betavariate(5, 1.5) for _ in range(rng.randint(1, 6))]

    trials = 4000
    assert _coverage(sequence, 20, alpha, trials, seed=1) >= _lower_bound(1 - alpha, trials)


def test_coverage_holds_when_test_missions_repeat_calibration_missions() -> None:
    # A small discrete mission distribution: ties between test and calibration scores.
    missions = [[0.9, 0.6], [0.8], [0.95, 0.7, 0.6], [0.5, 0.9], [0.99]]

    def sequence(rng: random.Random) -> list[float]:
        return rng.choice(missions)

    trials = 4000
    assert _coverage(sequence, 20, 0.1, trials, seed=2) >= _lower_bound(0.9, trials)


RECORDED = Path(__file__).parent / "fixtures" / "kitchen-paper-20.json"
"""The embedded model's ground-truth scores along 20 kitchen missions drawn from D = paper,
made by: heracles calibrate kitchen --distribution paper --m 20 --seed 0 --alpha 0.1
--out tests/planner/fixtures/kitchen-paper-20.json"""


@pytest.mark.parametrize("alpha", [0.1, 0.2, 0.3])
def test_coverage_on_recorded_real_model_scores_reaches_one_minus_alpha(alpha: float) -> None:
    """Calibration and test missions are drawn from the 20 recorded ones (the empirical
    distribution of a real draw from D, repeats and ties included)."""
    recorded = CalibrationFile.read(RECORDED)
    assert recorded.provenance.model.startswith("SmolLM2") and len(recorded.scores) == 20
    sequences = [list(s) for s in recorded.scores]
    assert len({min(s) for s in sequences}) > 10, "real scores, not a constant"

    def sequence(rng: random.Random) -> list[float]:
        return rng.choice(sequences)

    trials = 4000
    assert _coverage(sequence, 10, alpha, trials, seed=3) >= _lower_bound(1 - alpha, trials)


@given(
    st.lists(st.floats(0.0, 1.0), min_size=1, max_size=30),
    st.floats(0.01, 0.99),
    st.floats(0.0, 1.0),
)
def test_a_stored_q_bar_is_accepted_only_when_the_scores_give_it(
    scores: list[float], alpha: float, other: float
) -> None:
    calibrated = calibrate(scores, alpha)
    assert inconsistency(calibrated) is None
    edited = replace(calibrated, q_bar=other)
    assert (inconsistency(edited) is None) == math.isclose(other, calibrated.q_bar, abs_tol=1e-12)
