"""Per-step top-1 accuracy of the LLM along ground-truth plans, by difficulty.

For missions drawn from the kitchen's easy, medium and hard distributions (unique-plan
samples, a seed of their own, so they are not the calibration draws), the prompts are built
along each ground-truth plan and the LLM's top-scored decision is compared with the ground
truth at every step: with HERACLEs' sub-task prompts, and with the whole mission in English
as the KnowNo and SayCan baselines see it. This is issue 4's accuracy figure, and the
baseline for prompt tuning.

Run as ``heracles bench accuracy [--missions N] [--seed S] [--model M]``.
"""

from __future__ import annotations

from dataclasses import dataclass

from core.calibration import ground_truth_steps
from core.llm.scorer import ScoringBackend
from core.prompt.builder import PromptBuilder, load_templates
from core.prompt.walk import Method
from core.scenario.distributions import draw
from core.scenario.loader import load
from core.world.decisions import decisions

DIFFICULTIES = ("easy", "medium", "hard")


@dataclass(frozen=True, slots=True)
class Row:
    """Accuracy of one difficulty and prompt style."""

    difficulty: str
    method: Method
    missions: int
    steps: int
    top1: float


def measure(scorer: ScoringBackend, missions: int, seed: int) -> list[Row]:
    """Score the ground-truth plans of ``missions`` samples per difficulty, both prompt styles."""
    kitchen = load("kitchen")
    builder = PromptBuilder(kitchen, decisions(kitchen), load_templates())
    rows = []
    for difficulty in DIFFICULTIES:
        drawn = [
            d.sample.mission for d in draw(kitchen, difficulty, seed, missions, unique_only=True)
        ]
        for method in ("heracles", "knowno"):
            hits = [
                step.top1
                for mission in drawn
                for step in ground_truth_steps(kitchen, mission, scorer, builder, method=method)
            ]
            rows.append(Row(difficulty, method, len(drawn), len(hits), sum(hits) / len(hits)))
    return rows


def table(rows: list[Row], model: str) -> str:
    """The rows as a Markdown table."""
    lines = [
        f"Per-step top-1 accuracy along ground-truth plans, kitchen, model {model}.",
        "",
        "| difficulty | prompt | missions | steps | top-1 |",
        "|---|---|---:|---:|---:|",
    ]
    names = {"heracles": "sub-task (HERACLEs)", "knowno": "whole mission (KnowNo/SayCan)"}
    lines.extend(
        f"| {r.difficulty} | {names[r.method]} | {r.missions} | {r.steps} | {r.top1:.1%} |"
        for r in rows
    )
    return "\n".join(lines)
