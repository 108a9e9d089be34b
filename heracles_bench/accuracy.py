"""Per-step top-1 accuracy of the LLM along ground-truth plans, by difficulty.

The prompts are built along each mission's ground-truth plan and the LLM's top-scored
decision is compared with the ground truth at every step: with HERACLEs' sub-task prompts,
and with the whole mission in English as the KnowNo and SayCan baselines see it. Besides
top-1, each row has the mean negative log-likelihood of the ground truth, -ln g(truth | l(t)),
which moves with every change of the scores and not only when the top decision flips, so it
is the finer measure for comparing prompt templates, scoring modes and models. Top-1 is
strict (the canonical plan's decision) and, beside it, against every decision that starts a
shortest plan from the state reached (``top1_any``, :mod:`core.truth.alternatives`): a group's
deliveries in another order are not errors.

Two sources of missions: ``distribution`` draws unique-plan samples of each difficulty over
the scenario (a seed of their own, :data:`core.seeds.ACCURACY`, so they are not the
calibration draws); ``file`` scores the scenario file's own missions with their own texts
(one row, difficulty ``file``), which is how scenario files that training never saw, such as
``heracles_bench/heldout/``, judge an adapted model.

Run as ``heracles bench accuracy [--scenario FILE|NAME] [--source distribution|file]
[--missions N] [--seed S] [--model M] [--templates DIR] [--prompts both|subtask|mission]
[--mode MODE] [--json]``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Literal

from core.calibration import GroundTruthStep, ground_truth_steps
from core.errors import UserError
from core.llm.backend import DEFAULT_MODE, ScoringBackend
from core.llm.scoring_mode import ScoringMode
from core.prompt.builder import PromptBuilder, PromptTemplates, load_templates
from core.prompt.style import PromptStyle
from core.scenario.model import Mission, Scenario
from core.truth.alternatives import right_decisions
from core.truth.distributions import draw
from core.truth.ground_truth import mission_truth
from core.world.decisions import decisions

DIFFICULTIES = ("easy", "medium", "hard")
METHODS: tuple[PromptStyle, ...] = tuple(PromptStyle)
Source = Literal["distribution", "file"]


@dataclass(frozen=True, slots=True)
class Row:
    """Accuracy of one difficulty and prompt style."""

    difficulty: str
    method: PromptStyle
    missions: int
    steps: int
    top1: float
    top1_any: float
    """Top-1 against every decision that starts a shortest plan, not only the canonical."""
    nll: float


def missions_of(
    scenario: Scenario, source: Source, missions: int, seed: int
) -> list[tuple[str, list[Mission]]]:
    """The missions to score, by difficulty (``file``: the file's own, those that its world
    can complete)."""
    if source == "file":
        own = [m for m in scenario.missions if mission_truth(scenario, m).accepted]
        if not own:
            raise UserError(
                f"Scenario {scenario.name!r} has no mission whose ground truth completes it; "
                "add missions to the file, or use --source distribution."
            )
        return [("file", own)]
    return [
        (d, [x.sample.mission for x in draw(scenario, d, seed, missions, unique_only=True)])
        for d in DIFFICULTIES
    ]


def measure(
    scorer: ScoringBackend,
    scenario: Scenario,
    groups: Sequence[tuple[str, Sequence[Mission]]],
    *,
    templates: PromptTemplates | None = None,
    methods: Sequence[PromptStyle] = METHODS,
    mode: ScoringMode = DEFAULT_MODE,
) -> list[Row]:
    """Score the ground-truth plans of every group of missions in each method.

    ``templates`` defaults to the ones the model wants; ``mode`` is how options are scored.
    """
    chosen = load_templates(scorer.templates) if templates is None else templates
    builder = PromptBuilder(scenario, decisions(scenario), chosen)
    options = decisions(scenario)
    index = {d: i for i, d in enumerate(options)}
    rows = []
    for difficulty, group in groups:
        for method in methods:
            steps: list[tuple[GroundTruthStep, frozenset[int]]] = []
            for mission in group:
                truth = mission_truth(scenario, mission)
                scored = ground_truth_steps(
                    scenario, mission, scorer, builder, method=method, truth=truth, mode=mode
                )
                right = right_decisions(scenario, mission, truth, cut=method == PromptStyle.MISSION)
                assert len(right) == len(scored), "one set of right decisions per step"
                steps.extend(
                    (s, frozenset(index[d] for d in r)) for s, r in zip(scored, right, strict=True)
                )
            rows.append(_row(difficulty, method, len(group), steps))
    return rows


def _row(
    difficulty: str,
    method: PromptStyle,
    missions: int,
    steps: Sequence[tuple[GroundTruthStep, frozenset[int]]],
) -> Row:
    n = len(steps)
    top1 = sum(s.top1 for s, _ in steps) / n
    top1_any = sum(s.top in right for s, right in steps) / n
    nll = math.fsum(-math.log(max(s.score, 1e-300)) for s, _ in steps) / n
    return Row(difficulty, method, missions, n, top1, top1_any, nll)


def to_json(rows: Sequence[Row], model: str, scenario: str, source: Source) -> dict[str, object]:
    """The ``--json`` document."""
    return {
        "model": model,
        "scenario": scenario,
        "source": source,
        "rows": [asdict(row) for row in rows],
    }


def table(rows: Sequence[Row], model: str, scenario: str) -> str:
    """The rows as a Markdown table."""
    lines = [
        f"Per-step top-1 accuracy along ground-truth plans, {scenario}, model {model}.",
        "",
        "| difficulty | prompt | missions | steps | top-1 | top-1, any shortest plan "
        "| mean -ln g(truth) |",
        "|---|---|---:|---:|---:|---:|---:|",
    ]
    names = {"heracles": "sub-task (HERACLEs)", "knowno": "whole mission (KnowNo/SayCan)"}
    lines.extend(
        f"| {r.difficulty} | {names[r.method]} | {r.missions} | {r.steps} | {r.top1:.1%} "
        f"| {r.top1_any:.1%} | {r.nll:.2f} |"
        for r in rows
    )
    return "\n".join(lines)
