"""Goal grounding on held-out phrasings: top-1 and how often the set is a single goal.

For each scenario (the shipped ones, and the held-out files of
``heracles_bench/heldout``), texts of every kind of goal are drawn with the held-out part of
the phrasings (:mod:`core.truth.vocabulary`; the held-out files also hold only held-out
objects and places) and seeds of :data:`core.seeds.GROUNDING_BENCH`. The grounding is
calibrated as a run calibrates it (training phrasings, :data:`core.seeds.GROUNDING`), so the
held-out texts are not exchangeable with the calibration's: the coverage column is measured,
not guaranteed. The issue's goals: top-1 at least 99%, and a single goal for at least 95% of
texts at 1 - alpha = 0.95.

Run as ``heracles bench grounding [--scenario FILE|NAME] [--texts N] [--model M] [--json]``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import scenarios
from core.errors import UserError
from core.goal_grounding.calibration import (
    DEFAULT_GROUNDING_ALPHA,
    GROUNDING_M,
    draw_pairs,
    grounding_calibration,
)
from core.goal_grounding.grounder import ground_text, load_grounding_template
from core.llm.backend import ScoringBackend
from core.scenario.model import Goal, Scenario
from core.seeds import GROUNDING_BENCH
from core.truth.vocabulary import phrasings

HELD_OUT = Path(__file__).parent / "heldout"


def scenarios_of(name: str | None) -> list[str | Path]:
    """The scenarios to judge: the one named, or the shipped ones and every held-out file."""
    if name is not None:
        return [name]
    return [*scenarios.names(), *sorted(HELD_OUT.glob("*.yaml"))]


def kind_of(goal: Goal) -> str:
    """The goal's kind, as the distributions name them."""
    if goal.all is not None:
        return "group"
    keys = ("deliver", "open", "at", "holding")
    return next(key for key in keys if getattr(goal, key) is not None)


@dataclass(frozen=True, slots=True)
class Row:
    """Grounding of one scenario's held-out texts of one kind."""

    scenario: str
    kind: str
    texts: int
    top1: float
    single: float
    """The share of texts whose set is exactly one goal."""
    coverage: float
    """The share of texts whose set holds the goal they were written for."""


def measure(
    scenario: Scenario,
    scorer: ScoringBackend,
    texts: int,
    *,
    alpha: float = DEFAULT_GROUNDING_ALPHA,
    calibration_m: int = GROUNDING_M,
) -> list[Row]:
    """One row per kind of goal, then one over all of them (kind ``all``)."""
    template = load_grounding_template(scorer.templates)
    calibration = grounding_calibration(scenario, scorer, template, m=calibration_m)
    threshold = calibration.calibration(alpha)
    pairs = draw_pairs(scenario, GROUNDING_BENCH.default, texts, phrasings(held_out=True))
    outcomes: list[tuple[str, bool, bool, bool]] = []
    for pair in pairs:
        try:
            grounding = ground_text(scenario, pair.text, scorer, template, threshold)
        except UserError:
            outcomes.append((kind_of(pair.goal), False, False, False))
            continue
        single = len(grounding.members) == 1
        best = grounding.scores.best_is(pair.goal)
        outcomes.append((kind_of(pair.goal), best, single, grounding.holds(pair.goal)))
    kinds = sorted({kind for kind, *_ in outcomes})
    return [
        _row(scenario.name, kind, [o for o in outcomes if kind in ("all", o[0])])
        for kind in [*kinds, "all"]
    ]


def _row(scenario: str, kind: str, outcomes: Sequence[tuple[str, bool, bool, bool]]) -> Row:
    n = len(outcomes)
    return Row(
        scenario=scenario,
        kind=kind,
        texts=n,
        top1=sum(o[1] for o in outcomes) / n,
        single=sum(o[2] for o in outcomes) / n,
        coverage=sum(o[3] for o in outcomes) / n,
    )


def table(rows: Sequence[Row], model: str, alpha: float) -> str:
    """The rows as a plain-text table."""
    head = f"Goal grounding of held-out phrasings, {model}, sets at 1 - alpha = {1 - alpha:.2f}"
    lines = [
        head,
        f"{'scenario':<12} {'kind':<8} {'texts':>5} {'top-1':>7} {'single':>7} {'cover':>7}",
    ]
    lines += [
        f"{r.scenario:<12} {r.kind:<8} {r.texts:>5} {r.top1:>7.1%} {r.single:>7.1%} "
        f"{r.coverage:>7.1%}"
        for r in rows
    ]
    return "\n".join(lines)
