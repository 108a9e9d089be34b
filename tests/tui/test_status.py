"""The status line's timings: a countable stage says how long it ran and how long is left."""

from heracles_tui.widgets.status import stage_timings


def test_a_stage_under_way_says_its_elapsed_time_and_what_is_left() -> None:
    assert stage_timings(5, 20, 65.0) == "elapsed 01:05  about 03:15 left"


def test_before_the_first_step_and_at_the_end_no_estimate_is_made() -> None:
    assert stage_timings(0, 20, 3.0) == "elapsed 00:03"
    assert stage_timings(20, 20, 600.0) == "elapsed 10:00"
