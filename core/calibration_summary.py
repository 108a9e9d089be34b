"""What a run's calibration is, for an operator to look at: where it came from, whose it is,
its numbers, and its missions' scores as a histogram.

A run's calibration comes from one of five places (:class:`Source`): the file given for
the run, a calibration shipped with the package, the user's cache of an earlier
run's draw, a draw computed by this run, or (a resumed run) the session log it continues.
:func:`facts` says all of it as label and text rows; :func:`histogram` bins the missions'
scores for text bars. Each mission's score is the lowest score the LLM gave its
ground-truth decision along its plan, ``1 - r`` for its non-conformity score ``r``: it is
on the scale of the threshold ``1 - q_bar``, and a mission scored at or above it is one
whose right decisions would all have entered the prediction sets.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path

from core.calibration import CalibrationFile, shipped_folder
from core.conformal import Calibration, quantile_rank
from core.signing import Signature, installation_public_key, signature_of


class Source(StrEnum):
    """Where a run's calibration came from."""

    GIVEN = "given for this run"
    SHIPPED = "shipped with heracles"
    CACHED = "cached from an earlier run of the same draw"
    COMPUTED = "calibrated by this run"
    LOG = "recorded in the session log this run continues"


def source_of(found: Path | None, *, given: bool) -> Source:
    """Where a new run's calibration comes from: ``found`` is the file it reads (None: it
    calibrates), ``given`` whether that file was given for the run."""
    if found is None:
        return Source.COMPUTED
    if given:
        return Source.GIVEN
    shipped = found.parent.resolve() == shipped_folder().resolve()
    return Source.SHIPPED if shipped else Source.CACHED


@dataclass(frozen=True, slots=True)
class CalibrationSummary:
    """A run's calibration and where it came from."""

    calibration: Calibration
    """The conformal result the run uses (at the run's alpha)."""
    source: Source
    path: Path | None
    """The file read, the file a computed draw was saved to (None: not saved beside the
    run), or the session log a resumed run continues."""
    file: CalibrationFile | None = None
    """The calibration file's content (its draw and provenance); None for a resumed run,
    whose log records only the scores."""
    signature: Signature | None = None
    """Whose the file is, as its signature says; None when the run read no file (a
    resumed run's log was checked when it was opened)."""

    @property
    def scores(self) -> tuple[float, ...]:
        """Each calibration mission's score, ``1 - r``, in the order of the draw."""
        return tuple(1.0 - r for r in self.calibration.nonconformity)

    @property
    def covered(self) -> int:
        """How many missions scored at or above the threshold ``1 - q_bar`` (``r <= q_bar``)."""
        return sum(1 for r in self.calibration.nonconformity if r <= self.calibration.q_bar)


def facts(summary: CalibrationSummary) -> tuple[tuple[str, str], ...]:
    """The calibration screen's rows: a short label and its text."""
    c = summary.calibration
    rank = quantile_rank(c.m, c.alpha)
    if rank > c.m:
        q_bar = (
            f"{c.q_bar:.4f}: {c.m} missions are too few for alpha = {c.alpha:g} (it needs "
            f"the {ordinal(rank)} smallest score), so every set is all decisions"
        )
    else:
        q_bar = f"{c.q_bar:.4f}, the {ordinal(rank)} smallest of {c.m} non-conformity scores"
    rows = [
        ("M", f"{c.m} calibration missions"),
        ("alpha", f"{c.alpha:g}: a mission succeeds with probability at least {1 - c.alpha:g}"),
        ("q̄", q_bar),
        ("threshold", f"1 - q̄ = {c.threshold:.4f}: decisions scored at least this enter C"),
    ]
    file = summary.file
    if file is not None:
        made = file.provenance
        ending = "each sub-task padded to T" if made.padded else "each sub-task ended at its goal"
        rows.append(
            (
                "draw",
                f"{c.m} missions of {made.scenario} drawn from {file.distribution!r}, seed "
                f"{file.seed}; {made.method} prompts, {ending}",
            )
        )
        rows.append(("model", made.model))
    else:
        rows.append(("draw", "not recorded in the session log (only the scores are)"))
    where = summary.source.value
    if summary.path is not None:
        saved = summary.source is Source.COMPUTED
        where = f"{where}; saved to {summary.path}" if saved else f"{where}: {summary.path}"
    rows.append(("file", where))
    if summary.signature is not None:
        rows.append(("signature", summary.signature.describe()))
    return tuple(rows)


def ordinal(n: int) -> str:
    """1st, 2nd, 3rd, 4th, ..., 11th, 12th, 13th, ..., 21st."""
    suffix = "th" if n % 100 in (11, 12, 13) else {1: "st", 2: "nd", 3: "rd"}.get(n % 10, "th")
    return f"{n}{suffix}"


WIDTHS = (1, 2, 5, 10, 20, 50, 100)
"""Bin widths a histogram may take, in thousandths, narrowest first."""


@dataclass(frozen=True, slots=True)
class Bin:
    """Scores in ``[low, high)`` (the last bin also holds ``high``), and how many."""

    low: float
    high: float
    count: int


@dataclass(frozen=True, slots=True)
class Histogram:
    """Equal bins from the lowest score's to the highest's."""

    bins: tuple[Bin, ...]
    first: int
    """The first bin's lower edge, in widths from 0."""
    width: int
    """Each bin's width, in thousandths."""

    def index(self, value: float) -> int | None:
        """The bin that holds ``value``, as the counts were made (the last bin for one
        above it); None below the first."""
        at = _position(value, self.first, self.width)
        return None if at < 0 else min(at, len(self.bins) - 1)

    def label(self, item: Bin) -> str:
        """The bin's range, with the decimals that print its edges exactly: ``0.80-0.82``."""
        places = 1 if self.width % 100 == 0 else 2 if self.width % 10 == 0 else 3
        return f"{item.low:.{places}f}-{item.high:.{places}f}"


def _thousandths(value: float) -> float:
    """``value`` in thousandths, rounded well below a thousandth so that a score a rounding
    error under an edge (0.1 + 0.7) is counted in the bin that edge opens."""
    return round(value * 1000, 6)


def _position(value: float, first: int, width: int) -> int:
    """The bin of ``value`` among bins ``width`` thousandths wide from ``first`` widths."""
    return math.floor(_thousandths(value) / width) - first


def histogram(scores: Sequence[float], most_bins: int = 10) -> Histogram:
    """Bin scores in [0, 1]: the narrowest of :data:`WIDTHS` whose bins, from the one that
    holds the lowest score to the one that holds the highest, number at most ``most_bins``
    (0.1 wide at most, so never more than ten are needed)."""
    if not scores:
        raise ValueError("a histogram needs at least one score")
    if not all(0.0 <= s <= 1.0 for s in scores):
        raise ValueError("scores must lie in [0, 1]")
    if most_bins < 10:
        raise ValueError("a histogram from 0 to 1 in bins of 0.1 needs up to 10 bins")
    lowest, highest = _thousandths(min(scores)), _thousandths(max(scores))
    for width in WIDTHS:
        top = 1000 // width - 1  # the last bin below 1, which also holds 1
        first = min(math.floor(lowest / width), top)
        count = min(math.floor(highest / width), top) - first + 1
        if count <= most_bins:
            break
    counts = [0] * count
    for score in scores:
        counts[min(_position(score, first, width), count - 1)] += 1
    bins = tuple(
        Bin((first + i) * width / 1000, min((first + i + 1) * width / 1000, 1.0), n)
        for i, n in enumerate(counts)
    )
    return Histogram(bins, first, width)


def bar_length(count: int, most: int, width: int) -> int:
    """Cells of a bar for ``count`` when ``most`` fills ``width``; at least one for a
    count above zero, so no bin with missions looks empty."""
    if count <= 0 or most <= 0:
        return 0
    return max(1, round(count / most * width))


def new_run_summary(
    made: CalibrationFile, found: Path | None, *, given: bool, saved: Path | None
) -> CalibrationSummary:
    """The summary of a new run's calibration: ``made`` as
    :func:`core.calibration_cache.calibration_for` returned it, read from ``found`` (None:
    computed, then saved to the cache and to ``saved``, signed by this installation);
    ``given``: ``found`` was given for the run."""
    source = source_of(found, given=given)
    if source is Source.COMPUTED:
        return CalibrationSummary(
            made.calibration, source, saved, made, signature_of(installation_public_key())
        )
    return CalibrationSummary(made.calibration, source, found, made, made.signature)
