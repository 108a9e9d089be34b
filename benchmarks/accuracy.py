"""Per-step top-1 accuracy of the LLM along ground-truth plans, by difficulty.

For missions drawn from the kitchen's easy, medium and hard distributions (unique-plan
samples, a seed of their own, so they are not the calibration draws), the prompts are built
along each ground-truth plan and the LLM's top-scored decision is compared with the ground
truth at every step: with HERACLEs' sub-task prompts, and with the whole mission in English
as the KnowNo and SayCan baselines see it. This is issue 4's accuracy figure. Besides top-1,
each row has the mean negative log-likelihood of the ground truth, -ln g(truth | l(t)), which
moves with every change of the scores and not only when the top decision flips, so it is the
finer measure for comparing prompt templates and scoring modes on a tuning draw.

Run as ``heracles bench accuracy [--missions N] [--seed S] [--model M] [--templates DIR]
[--prompts both|subtask|mission] [--mode MODE]``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from core.calibration import ground_truth_steps
from core.llm.score import ScoringMode
from core.llm.scorer import DEFAULT_MODE, ScoringBackend
from core.prompt.builder import PromptBuilder, PromptTemplates, load_templates
from core.prompt.walk import Method
from core.scenario.distributions import draw
from core.scenario.loader import load
from core.world.decisions import decisions

DIFFICULTIES = ("easy", "medium", "hard")
METHODS: tuple[Method, ...] = ("heracles", "knowno")


@dataclass(frozen=True, slots=True)
class Row:
    """Accuracy of one difficulty and prompt style."""

    difficulty: str
    method: Method
    missions: int
    steps: int
    top1: float
    nll: float


def measure(
    scorer: ScoringBackend,
    missions: int,
    seed: int,
    *,
    templates: PromptTemplates | None = None,
    methods: Sequence[Method] = METHODS,
    mode: ScoringMode = DEFAULT_MODE,
) -> list[Row]:
    """Score the ground-truth plans of ``missions`` samples per difficulty in each method.

    ``templates`` defaults to the shipped ones; ``mode`` is how options are scored.
    """
    kitchen = load("kitchen")
    chosen = load_templates() if templates is None else templates
    builder = PromptBuilder(kitchen, decisions(kitchen), chosen)
    rows = []
    for difficulty in DIFFICULTIES:
        drawn = [
            d.sample.mission for d in draw(kitchen, difficulty, seed, missions, unique_only=True)
        ]
        for method in methods:
            steps = [
                step
                for mission in drawn
                for step in ground_truth_steps(
                    kitchen, mission, scorer, builder, method=method, mode=mode
                )
            ]
            top1 = sum(s.top1 for s in steps) / len(steps)
            nll = math.fsum(-math.log(max(s.score, 1e-300)) for s in steps) / len(steps)
            rows.append(Row(difficulty, method, len(drawn), len(steps), top1, nll))
    return rows


def table(rows: list[Row], model: str) -> str:
    """The rows as a Markdown table."""
    lines = [
        f"Per-step top-1 accuracy along ground-truth plans, kitchen, model {model}.",
        "",
        "| difficulty | prompt | missions | steps | top-1 | mean -ln g(truth) |",
        "|---|---|---:|---:|---:|---:|",
    ]
    names = {"heracles": "sub-task (HERACLEs)", "knowno": "whole mission (KnowNo/SayCan)"}
    lines.extend(
        f"| {r.difficulty} | {names[r.method]} | {r.missions} | {r.steps} | {r.top1:.1%} "
        f"| {r.nll:.2f} |"
        for r in rows
    )
    return "\n".join(lines)
