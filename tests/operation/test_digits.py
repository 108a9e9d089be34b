"""Scores and the threshold are printed with enough digits to agree with C's marks."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from core.operation.digits import agreeing_decimals, threshold_text

scores = st.lists(st.floats(0.0, 1.0, allow_nan=False), min_size=1, max_size=20)


@given(scores, st.floats(0.0, 1.0, allow_nan=False))
def test_no_shown_score_sits_on_the_wrong_side_of_the_shown_threshold(
    probabilities: list[float], threshold: float
) -> None:
    members = {i for i, p in enumerate(probabilities) if p >= threshold}
    places = agreeing_decimals(threshold, probabilities, members)
    assert places >= 3
    if places < 8:
        line = float(f"{threshold:.{places}f}")
        for i, p in enumerate(probabilities):
            assert (float(f"{p:.{places}f}") >= line) == (i in members)


def test_the_issue_case_a_score_of_0_001_outside_c_and_a_threshold_near_it() -> None:
    places = agreeing_decimals(0.0012, [0.5, 0.0009, 0.0013], {0, 2})
    assert places == 4
    assert f"{0.0012:.{places}f}" == "0.0012" and f"{0.0009:.{places}f}" == "0.0009"


def test_the_threshold_keeps_two_significant_digits() -> None:
    assert threshold_text(0.3) == "0.300"
    assert threshold_text(0.0012) == "0.0012"
    assert threshold_text(0.000123) == "0.00012"
    assert threshold_text(0.0) == "0.000"
