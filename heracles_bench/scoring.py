"""Naive versus cached scoring of kitchen decisions with |S| = 17, in the same run.

The decisions are those of a kitchen mission's ground-truth plan (``MISSION``, two sub-tasks
of T = 7 steps), with the prompts the planner builds (``core.prompt``, the paper's parts A-E):
each sub-task starts from its prompt l(t), and after every decision the chosen action and
its perception feedback are appended, l(t+k+1) = l(t+k) + s(t+k) + p(t+k). The naive path
scores every decision with one full forward pass per option on the whole prompt; the cached
path opens one session per sub-task and extends it. A cached decision's latency includes
encoding what was appended since the last decision (the whole prompt for a sub-task's first
decision).
"""

from __future__ import annotations

import statistics
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from core.llm.backend import ScoringBackend
from core.llm.score import Score
from core.llm.scoring_mode import ScoringMode
from core.prompt.builder import PromptBuilder, load_templates, option_text
from core.prompt.walk import PromptedPlan, ground_truth_prompts
from core.scenario.loader import load
from core.world.decisions import decisions

MISSION = "coke_before_apple"
"""The kitchen mission whose ground-truth decisions are scored (the paper's Fig. 5)."""


@dataclass(frozen=True)
class PathFigures:
    """Latency of every decision and the token positions forwarded, for one scoring path."""

    latencies: tuple[float, ...]
    tokens_forwarded: int

    @property
    def median(self) -> float:
        """Median decision latency in seconds."""
        return statistics.median(self.latencies)

    @property
    def per_second(self) -> float:
        """Decisions per second over the whole run."""
        return len(self.latencies) / sum(self.latencies)


@dataclass(frozen=True)
class ScoringBench:
    """Both paths on the same decisions, and how far their probabilities are apart."""

    model: str
    mode: str
    options: int
    naive: PathFigures
    cached: PathFigures
    max_abs_prob_diff: float

    @property
    def speedup(self) -> float:
        """Cached over naive decisions per second (equivalently, total time naive / cached)."""
        return self.cached.per_second / self.naive.per_second

    def to_json(self) -> dict[str, Any]:
        """The ``--json`` object."""
        return {
            "model": self.model,
            "options": self.options,
            "decisions": len(self.cached.latencies),
            "naive": _path_json(self.naive),
            "cached": _path_json(self.cached),
            "speedup": self.speedup,
            "max_abs_prob_diff": self.max_abs_prob_diff,
        }


def _path_json(figures: PathFigures) -> dict[str, Any]:
    return {"median_decision_s": figures.median, "tokens_forwarded": figures.tokens_forwarded}


def kitchen_decisions(
    templates: Path | None = None,
) -> tuple[tuple[str, ...], tuple[PromptedPlan, ...]]:
    """The 17 option texts and the built prompts of ``MISSION``'s sub-tasks (on the
    templates in ``templates``, by default the shipped ones)."""
    kitchen = load("kitchen")
    options = decisions(kitchen)
    builder = PromptBuilder(kitchen, options, load_templates(templates))
    prompted = ground_truth_prompts(kitchen, kitchen.mission(MISSION), builder)
    return tuple(option_text(d) for d in options), prompted


def run(
    backend: ScoringBackend, mode: ScoringMode, max_decisions: int | None = None
) -> ScoringBench:
    """Score every decision both ways on a loaded ``backend``; at most ``max_decisions``."""
    options, subtasks = kitchen_decisions(backend.templates)
    backend.score("Warm-up:", options[:2], mode)
    naive_times: list[float] = []
    cached_times: list[float] = []
    naive_tokens = cached_tokens = 0
    largest = 0.0
    remaining = max_decisions if max_decisions is not None else sum(len(s.plan) for s in subtasks)
    for subtask in subtasks:
        if remaining <= 0:
            break
        text = subtask.prompt
        start = time.perf_counter()
        session = backend.open_session(text)
        opened = time.perf_counter() - start
        for k in range(min(len(subtask.plan), remaining)):
            start = time.perf_counter()
            cached = session.score(options, mode)
            cached_times.append(opened + time.perf_counter() - start)
            naive_session = backend.open_session(text, cached=False)
            start = time.perf_counter()
            naive = naive_session.score(options, mode)
            naive_times.append(time.perf_counter() - start)
            naive_tokens += naive_session.tokens_forwarded
            largest = max(largest, _max_diff(cached, naive))
            opened = 0.0
            if k < len(subtask.appended):
                start = time.perf_counter()
                session.extend(subtask.appended[k])
                opened = time.perf_counter() - start
                text += subtask.appended[k]
            remaining -= 1
        cached_tokens += session.tokens_forwarded
    return ScoringBench(
        model=backend.model,
        mode=mode.name,
        options=len(options),
        naive=PathFigures(tuple(naive_times), naive_tokens),
        cached=PathFigures(tuple(cached_times), cached_tokens),
        max_abs_prob_diff=largest,
    )


def _max_diff(a: Score, b: Score) -> float:
    return max(abs(x - y) for x, y in zip(a.probabilities, b.probabilities, strict=True))


def report(bench: ScoringBench, load_note: str) -> str:
    """The human-readable table."""
    decisions = len(bench.cached.latencies)
    rows = [
        ("median decision (s)", f"{bench.naive.median:.3f}", f"{bench.cached.median:.3f}"),
        ("decisions per second", f"{bench.naive.per_second:.3f}", f"{bench.cached.per_second:.2f}"),
        ("tokens forwarded", str(bench.naive.tokens_forwarded), str(bench.cached.tokens_forwarded)),
    ]
    lines = [
        f"Scoring benchmark: {bench.model}, mode {bench.mode}, {bench.options} options, "
        f"{decisions} decisions.",
        f"Prompts: the prompt builder's, along the ground-truth plan of kitchen mission {MISSION}.",
        load_note,
        "",
        f"{'':24}{'naive':>12}{'cached':>12}",
        *(f"{name:24}{naive:>12}{cached:>12}" for name, naive, cached in rows),
        "",
        f"speedup (decisions per second, cached / naive): {bench.speedup:.1f}x",
        f"median latency ratio (naive / cached): {bench.naive.median / bench.cached.median:.1f}x",
        f"max |p_cached - p_naive|: {bench.max_abs_prob_diff:.2e}",
    ]
    return "\n".join(lines)
