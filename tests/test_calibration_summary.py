"""What the calibration screen says: where a calibration came from, its facts, and the
histogram of its missions' scores."""

from __future__ import annotations

from pathlib import Path

import pytest

from core.calibration import CalibrationFile, Provenance, shipped_folder
from core.calibration_summary import (
    Bin,
    CalibrationSummary,
    Source,
    bar_length,
    facts,
    histogram,
    new_run_summary,
    ordinal,
    source_of,
)
from core.conformal import calibrate, sequence_nonconformity
from core.signing import Origin, installation_key

KITCHEN = (0.806, 0.809, 0.825, 0.82, 0.999, 1.0, 0.9)
"""Scores like the shipped kitchen calibration's: all from 0.8 up, one exactly 1."""


def _file(scores: tuple[float, ...], alpha: float = 0.1) -> CalibrationFile:
    sequences = tuple((s, 1.0) for s in scores)
    return CalibrationFile(
        calibration=calibrate([sequence_nonconformity(s) for s in sequences], alpha),
        provenance=Provenance(
            method="heracles",
            model="a model",
            mode="mean",
            templates="t",
            scenario="kitchen",
            scenario_digest="d",
            padded=False,
        ),
        distribution="paper",
        seed=3,
        missions=tuple(f"m{n}" for n in range(len(scores))),
        scores=sequences,
    )


def test_the_bins_are_the_narrowest_that_reach_from_the_lowest_score_to_the_highest_in_ten() -> (
    None
):
    shown = histogram(KITCHEN)
    assert [shown.label(b) for b in shown.bins] == [
        "0.80-0.82",
        "0.82-0.84",
        "0.84-0.86",
        "0.86-0.88",
        "0.88-0.90",
        "0.90-0.92",
        "0.92-0.94",
        "0.94-0.96",
        "0.96-0.98",
        "0.98-1.00",
    ]
    # 0.82 opens its bin; 1.0 closes the last one; every score is counted once.
    assert [b.count for b in shown.bins] == [2, 2, 0, 0, 0, 1, 0, 0, 0, 2]


def test_scores_close_together_get_narrow_bins_and_spread_ones_wide_bins() -> None:
    close = histogram((0.936, 0.99, 0.998))
    assert (close.bins[0].low, close.bins[-1].high, len(close.bins)) == (0.93, 1.0, 7)
    assert close.label(close.bins[0]) == "0.93-0.94"
    spread = histogram((0.0, 0.5, 1.0))
    assert [spread.label(b) for b in spread.bins][:2] == ["0.0-0.1", "0.1-0.2"]
    assert [b.count for b in spread.bins] == [1, 0, 0, 0, 0, 1, 0, 0, 0, 1]
    alike = histogram((0.3, 0.3))
    assert alike.bins == (Bin(0.3, 0.301, 2),) and alike.label(alike.bins[0]) == "0.300-0.301"
    low = histogram((0.41, 0.53))
    assert [low.label(b) for b in low.bins][::3] == ["0.40-0.42", "0.46-0.48", "0.52-0.54"]
    assert [b.count for b in low.bins] == [1, 0, 0, 0, 0, 0, 1]
    perfect = histogram((1.0, 1.0))
    assert perfect.bins == (Bin(0.999, 1.0, 2),) and perfect.label(perfect.bins[0]) == "0.999-1.000"


def test_a_score_a_rounding_error_under_an_edge_is_counted_in_the_bin_the_edge_opens() -> None:
    edge = 0.1 + 0.7  # 0.7999999999999999
    shown = histogram((edge, 0.9))
    assert shown.label(shown.bins[0]) == "0.80-0.82" and shown.bins[0].count == 1
    assert shown.label(shown.bins[-1]) == "0.90-0.92" and shown.bins[-1].count == 1
    assert shown.index(edge) == 0 and shown.index(0.8) == 0


def test_the_bin_of_a_value_is_where_it_was_counted_and_none_below_the_first() -> None:
    shown = histogram(KITCHEN)
    for score in KITCHEN:
        at = shown.index(score)
        assert at is not None and shown.bins[at].low <= score <= shown.bins[at].high
    assert shown.index(1.0) == len(shown.bins) - 1
    assert shown.index(0.8085) == 0
    assert shown.index(0.5) is None


@pytest.mark.parametrize(
    ("scores", "most", "problem"),
    [
        ((), 10, "at least one"),
        ((0.5, 1.2), 10, r"\[0, 1\]"),
        ((-0.1,), 10, r"\[0, 1\]"),
        ((0.5,), 9, "up to 10 bins"),
    ],
)
def test_a_histogram_refuses_what_it_cannot_draw(
    scores: tuple[float, ...], most: int, problem: str
) -> None:
    with pytest.raises(ValueError, match=problem):
        histogram(scores, most)


def test_a_bar_is_as_long_as_its_share_and_never_hides_a_mission() -> None:
    assert bar_length(10, 10, 30) == 30
    assert bar_length(5, 10, 30) == 15
    assert bar_length(1, 100, 30) == 1
    assert bar_length(0, 10, 30) == 0


def test_the_source_is_the_given_file_a_shipped_one_a_cached_one_or_none() -> None:
    shipped = shipped_folder() / "kitchen-heracles.json"
    assert source_of(shipped, given=False) is Source.SHIPPED
    assert source_of(shipped, given=True) is Source.GIVEN
    assert source_of(Path("/somewhere/cache/abc.json"), given=False) is Source.CACHED
    assert source_of(None, given=False) is Source.COMPUTED


def test_the_facts_of_a_shipped_calibration() -> None:
    path = shipped_folder() / "kitchen-heracles.json"
    read = CalibrationFile.read(path)
    rows = dict(facts(new_run_summary(read, path, given=False, saved=None)))
    c = read.calibration
    assert rows["M"] == "20 calibration missions"
    assert rows["alpha"] == "0.1: a mission succeeds with probability at least 0.9"
    assert rows["q̄"] == f"{c.q_bar:.4f}, the 19th smallest of 20 non-conformity scores"
    assert rows["threshold"].startswith(f"1 - q̄ = {c.threshold:.4f}")
    assert rows["draw"].startswith("20 missions of kitchen drawn from 'paper', seed 0")
    assert rows["file"] == f"shipped with heracles: {path}"
    assert rows["signature"].startswith("shipped with heracles")


def test_a_computed_calibration_says_where_it_was_saved_and_who_signed_it(tmp_path: Path) -> None:
    key = installation_key()  # saving the computed draw signed it (and made the key)
    made = _file(KITCHEN)
    saved = tmp_path / "run.calibration.json"
    summary = new_run_summary(made, None, given=False, saved=saved)
    rows = dict(facts(summary))
    assert summary.signature is not None and summary.signature.origin is Origin.THIS_INSTALLATION
    assert summary.signature.key == key.public
    assert rows["file"] == f"calibrated by this run; saved to {saved}"
    assert rows["draw"].endswith("heracles prompts, each sub-task ended at its goal")
    assert rows["model"] == "a model"


def test_a_resumed_run_says_its_calibration_is_the_logs_and_counts_what_it_covers() -> None:
    made = _file(KITCHEN, alpha=0.3)  # q_bar: the 6th smallest of the 7
    summary = CalibrationSummary(made.calibration, Source.LOG, Path("run.jsonl"))
    rows = dict(facts(summary))
    assert rows["draw"] == "not recorded in the session log (only the scores are)"
    assert rows["file"] == "recorded in the session log this run continues: run.jsonl"
    assert "signature" not in rows and "model" not in rows
    assert summary.scores == pytest.approx(KITCHEN)
    threshold = made.calibration.threshold
    assert summary.covered == sum(1 for s in KITCHEN if s >= threshold - 1e-12)
    assert summary.covered == 6


def test_too_few_missions_for_alpha_say_so() -> None:
    rows = dict(
        facts(new_run_summary(_file((0.9, 0.95), alpha=0.1), None, given=False, saved=None))
    )
    assert rows["q̄"].startswith("1.0000: 2 missions are too few for alpha = 0.1")
    assert "every set is all decisions" in rows["q̄"]


@pytest.mark.parametrize(
    ("n", "text"),
    [
        *[(1, "1st"), (2, "2nd"), (3, "3rd"), (4, "4th"), (11, "11th"), (12, "12th")],
        *[(13, "13th"), (19, "19th"), (21, "21st"), (22, "22nd"), (111, "111th")],
    ],
)
def test_ordinals(n: int, text: str) -> None:
    assert ordinal(n) == text
