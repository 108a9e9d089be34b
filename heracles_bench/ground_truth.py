"""How long ground truth takes on the shipped scenarios: medians over repeated runs.

Measured: the true-map reachability (rasterise, graph, connected component), the whole
mission ground truth of every shipped mission (Algorithm 1 with a perfect LLM, the
reachability included), and the uniqueness check that ``--unique-only`` runs per sample.

Run as ``heracles bench ground-truth [--repeats N] [--samples N]``.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial

import scenarios
from core.scenario.loader import load
from core.scenario.model import Mission, Scenario
from core.truth.distributions import sample
from core.truth.ground_truth import mission_truth
from core.truth.reachability import unreachable_locations
from core.truth.sequences import count_sequences


@dataclass(frozen=True, slots=True)
class Row:
    """One measured task: its median and spread in milliseconds over the repeats."""

    scenario: str
    task: str
    median_ms: float
    min_ms: float
    max_ms: float
    detail: str


def _timed(run: Callable[[], object], repeats: int) -> tuple[float, float, float]:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append((time.perf_counter() - start) * 1000)
    return statistics.median(times), min(times), max(times)


def measure(repeats: int = 5, samples: int = 20) -> list[Row]:
    """Time every measured task on every shipped scenario."""
    rows: list[Row] = []
    for name in scenarios.names():
        scenario = load(name)
        blocked = unreachable_locations(scenario)
        rows.append(
            Row(
                name,
                "reachability on the true map",
                *_timed(partial(unreachable_locations, scenario), repeats),
                f"unreachable: {', '.join(sorted(blocked)) or 'none'}",
            )
        )
        for mission in scenario.missions:
            truth = mission_truth(scenario, mission)
            executed = sum(1 for d in truth.plan if d.text != "remain idle")
            rows.append(
                Row(
                    name,
                    f"mission ground truth: {mission.id}",
                    *_timed(partial(mission_truth, scenario, mission), repeats),
                    f"{len(truth.steps)} sub-tasks asked, {executed} decisions besides idling",
                )
            )
        drawn = [sample(scenario, "paper", 0, i).mission for i in range(samples)]
        median, low, high = _timed(partial(_check_all, scenario, drawn, blocked), repeats)
        rows.append(
            Row(
                name,
                f"uniqueness check, per 'paper' sample (mean of {samples})",
                median / samples,
                low / samples,
                high / samples,
                f"seed 0, indices 0..{samples - 1}",
            )
        )
    return rows


def _check_all(scenario: Scenario, missions: list[Mission], blocked: frozenset[str]) -> None:
    for mission in missions:
        count_sequences(scenario, mission, unreachable=blocked)


def table(rows: list[Row]) -> str:
    """The rows as a Markdown table."""
    lines = [
        "| scenario | task | median ms | min ms | max ms | detail |",
        "|---|---|---:|---:|---:|---|",
    ]
    lines.extend(
        f"| {r.scenario} | {r.task} | {r.median_ms:.1f} | {r.min_ms:.1f} | {r.max_ms:.1f} "
        f"| {r.detail} |"
        for r in rows
    )
    return "\n".join(lines)
