"""The paper benchmark's aggregation: help-rate definitions, draws, averaging over draws."""

import pytest

from heracles_bench.paper.rates import (
    Outcome,
    averaged,
    calibration_subsets,
    mean_rates,
    q_bar,
    rates,
)


def _outcome(success: bool, decisions: int, asked: int, set_aside: bool = False) -> Outcome:
    return Outcome(success, decisions, asked, 0.0, set_aside)


def test_mission_help_counts_missions_that_asked_and_step_help_counts_decisions() -> None:
    found = rates(
        [
            _outcome(True, 10, 1),
            _outcome(True, 10, 0),
            _outcome(False, 20, 20),
            _outcome(True, 10, 0),
        ]
    )
    assert found.success == 0.75
    assert found.help_mission == 0.5
    assert found.help_step == 21 / 50
    assert (found.missions, found.decisions) == (4, 50)


def test_a_rescue_is_a_set_aside_sub_task_in_a_mission_that_still_succeeded() -> None:
    found = rates([_outcome(True, 7, 0, True), _outcome(False, 7, 0, True), _outcome(True, 7, 0)])
    assert found.rescued == pytest.approx(1 / 3)


def test_a_rescue_by_help_is_a_mission_that_asked_and_succeeded() -> None:
    found = rates(
        [_outcome(True, 7, 2), _outcome(False, 7, 2), _outcome(True, 7, 0), _outcome(True, 7, 1)]
    )
    assert found.rescued_by_help == pytest.approx(2 / 4)
    assert mean_rates([found, rates([_outcome(True, 7, 0)])]).rescued_by_help == 0.25


def test_an_outcome_cannot_ask_more_often_than_it_decides() -> None:
    with pytest.raises(ValueError, match="at most once per decision"):
        _outcome(True, 3, 4)


def test_draws_are_averaged_rate_by_rate() -> None:
    first = rates([_outcome(True, 4, 4), _outcome(True, 4, 0)])
    second = rates([_outcome(False, 4, 0), _outcome(True, 6, 0)])
    mean = mean_rates([first, second])
    assert mean.success == pytest.approx(0.75)
    assert mean.help_mission == pytest.approx(0.25)
    assert mean.help_step == pytest.approx((4 / 8 + 0 / 10) / 2)


def test_leave_one_out_subsets_never_hold_the_test_scenario_and_are_reproducible() -> None:
    subsets = calibration_subsets(6, range(6), 3, draws=4, seed=5)
    assert len(subsets) == 4
    for row in subsets:
        assert len(row) == 6
        for own, subset in enumerate(row):
            assert own not in subset
            assert len(set(subset)) == 3
    assert subsets == calibration_subsets(6, range(6), 3, draws=4, seed=5)
    assert subsets != calibration_subsets(6, range(6), 3, draws=4, seed=6)


def test_a_test_scenario_outside_the_pool_may_draw_any_of_it_and_m_is_capped() -> None:
    (row,) = calibration_subsets(3, [None, 0], 10, draws=1, seed=0)
    assert sorted(row[0]) == [0, 1, 2]
    assert sorted(row[1]) == [1, 2]


def test_q_bar_is_the_calibrated_order_statistic_of_the_subset() -> None:
    scores = [0.1 * k for k in range(10)]
    assert q_bar(scores, range(9), 0.1) == pytest.approx(0.8)
    assert q_bar(scores, [1, 2], 0.1) == 1.0


def test_each_scenario_runs_at_the_q_bar_of_its_own_calibration_set() -> None:
    scores = [0.2, 0.4, 0.9]
    seen: list[tuple[int, float]] = []

    def run(i: int, threshold: float) -> Outcome:
        seen.append((i, threshold))
        return _outcome(threshold < 0.5, 5, 1 if i == 0 else 0)

    subsets = [[(1,), (0,), (0,)], [(2,), (2,), (1,)]]
    mean, per_draw = averaged(subsets, scores, 0.5, run)
    assert seen == [(0, 0.4), (1, 0.2), (2, 0.2), (0, 0.9), (1, 0.9), (2, 0.4)]
    assert [r.success for r in per_draw] == [1.0, pytest.approx(1 / 3)]
    assert mean.success == pytest.approx(2 / 3)
    assert mean.help_mission == pytest.approx(1 / 3)
