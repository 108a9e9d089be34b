"""How many digits a score or the threshold needs on screen.

The prediction set is C = {s : g(s) >= 1 - q_bar}; printed at a fixed 3 decimals, a score
of 0.0009 outside C and a threshold of 0.0012 both read 0.001. These choose the digits so
that what is shown agrees with what is marked.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence


def agreeing_decimals(
    threshold: float | None, scores: Sequence[float], members: Collection[int], most: int = 8
) -> int:
    """The fewest decimals (at least 3) at which every shown score sits on the side of the
    shown threshold that its membership of C says: a row marked outside C never shows the
    threshold's own number."""
    if threshold is None:
        return 3
    for places in range(3, most):
        line = round(threshold, places)
        if all((round(s, places) >= line) == (i in members) for i, s in enumerate(scores)):
            return places
    return most


def threshold_text(threshold: float) -> str:
    """The threshold with 3 decimals, or with 2 significant digits when it is smaller."""
    places = 3
    while places < 8 and 0 < threshold < 10 ** (1 - places):
        places += 1
    return f"{threshold:.{places}f}"
