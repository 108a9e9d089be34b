"""Naive versus cached scoring of kitchen decisions with |S| = 17, in the same run.

The decisions are those of a kitchen mission's ground-truth plan (``MISSION``, two sub-tasks
of T = 7 steps), with the prompts the planner builds (``core.prompt``, the paper's parts A-E):
each sub-task starts from its prompt l(t), and after every decision the chosen action and
its perception feedback are appended, l(t+k+1) = l(t+k) + s(t+k) + p(t+k). The naive path
scores every decision with one full forward pass per option on the whole prompt; the cached
path opens one session per sub-task and extends it. A cached decision's latency includes
encoding what was appended since the last decision (the whole prompt for a sub-task's first
decision).

The floor is the latency of one token's forward pass with the prompt in the cache: the
weights are streamed from memory once per pass, so no decision can cost less. Each
decision's ratio to it says how much above the floor the cached path is. Both are measured
for every dtype asked for, in the same run (:func:`to_json` keeps the first dtype's figures
at the top level and adds every dtype's under ``"dtypes"``).
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from core.llm.backend import ScoringBackend
from core.llm.scoring_mode import ScoringMode
from core.llm.transformers_backend import TransformersBackend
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
    dtype: str
    mode: str
    options: int
    naive: PathFigures
    cached: PathFigures
    max_abs_prob_diff: float
    floor_s: float
    """Median seconds of a single-token forward pass of the same model and dtype."""
    probabilities: tuple[tuple[float, ...], ...]
    """The cached path's option probabilities at each decision, to compare dtypes."""
    openings: tuple[int, ...] = ()
    """The decisions that open a sub-task (and encode its whole prompt)."""

    @property
    def slowest_opening_s(self) -> float:
        """The slowest cached decision that opens a sub-task (its goal: at most 0.4 s)."""
        return max((self.cached.latencies[i] for i in self.openings), default=0.0)

    @property
    def speedup(self) -> float:
        """Cached over naive decisions per second (equivalently, total time naive / cached)."""
        return self.cached.per_second / self.naive.per_second

    @property
    def ratio_to_floor(self) -> float:
        """Median over decisions of the cached decision's latency over the floor."""
        return statistics.median(latency / self.floor_s for latency in self.cached.latencies)

    def figures(self) -> dict[str, Any]:
        """This dtype's figures, as ``--json`` prints them."""
        return {
            "model": self.model,
            "options": self.options,
            "decisions": len(self.cached.latencies),
            "naive": _path_json(self.naive),
            "cached": _path_json(self.cached),
            "speedup": self.speedup,
            "max_abs_prob_diff": self.max_abs_prob_diff,
            "dtype": self.dtype,
            "floor_s": self.floor_s,
            "median_ratio_to_floor": self.ratio_to_floor,
            "subtask_first_decision_s": self.slowest_opening_s,
        }


def to_json(benches: Sequence[ScoringBench]) -> dict[str, Any]:
    """The ``--json`` object: the first dtype's figures, and every dtype's under "dtypes"
    (with how far its probabilities lie from the first dtype's)."""
    first = benches[0]
    return {
        **first.figures(),
        "dtypes": {
            bench.dtype: {**bench.figures(), "max_abs_prob_diff_to_first": _apart(bench, first)}
            for bench in benches
        },
    }


def _apart(bench: ScoringBench, other: ScoringBench) -> float:
    pairs = zip(bench.probabilities, other.probabilities, strict=True)
    return max(_max_gap(a, b) for a, b in pairs)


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


def floor(backend: TransformersBackend, prompt: str, repeats: int = 30) -> float:
    """Median seconds of one token's forward pass after ``prompt`` (held in the cache)."""
    ids = backend.encode(prompt)
    cache = backend.new_cache()
    backend.forward(ids[:-1], cache=cache, logits_to_keep=1)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        backend.forward(ids[-1:], cache=cache, logits_to_keep=1)
        times.append(time.perf_counter() - start)
        cache.crop(-1)
    return statistics.median(times)


def measure(
    backend: TransformersBackend, mode: ScoringMode, max_decisions: int | None = None
) -> ScoringBench:
    """:func:`run` on a loaded local model, with its dtype and its floor."""
    _, subtasks = kitchen_decisions(backend.templates)
    return run(
        backend,
        mode,
        max_decisions,
        dtype=backend.dtype,
        floor_s=floor(backend, subtasks[0].prompt),
    )


def run(
    backend: ScoringBackend,
    mode: ScoringMode,
    max_decisions: int | None = None,
    *,
    dtype: str,
    floor_s: float,
) -> ScoringBench:
    """Score every decision both ways on a loaded ``backend``; at most ``max_decisions``.
    ``dtype`` and ``floor_s`` are what the back end computes in and its floor."""
    options, subtasks = kitchen_decisions(backend.templates)
    backend.score("Warm-up:", options[:2], mode)
    probabilities: list[tuple[float, ...]] = []
    naive_times: list[float] = []
    cached_times: list[float] = []
    openings: list[int] = []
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
        openings.append(len(cached_times))
        for k in range(min(len(subtask.plan), remaining)):
            start = time.perf_counter()
            cached = session.score(options, mode)
            cached_times.append(opened + time.perf_counter() - start)
            probabilities.append(cached.probabilities)
            naive_session = backend.open_session(text, cached=False)
            start = time.perf_counter()
            naive = naive_session.score(options, mode)
            naive_times.append(time.perf_counter() - start)
            naive_tokens += naive_session.tokens_forwarded
            largest = max(largest, _max_gap(cached.probabilities, naive.probabilities))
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
        dtype=dtype,
        mode=mode.name,
        options=len(options),
        naive=PathFigures(tuple(naive_times), naive_tokens),
        cached=PathFigures(tuple(cached_times), cached_tokens),
        max_abs_prob_diff=largest,
        floor_s=floor_s,
        probabilities=tuple(probabilities),
        openings=tuple(openings),
    )


def _max_gap(a: Sequence[float], b: Sequence[float]) -> float:
    """The largest difference between two decisions' option probabilities."""
    return max(abs(x - y) for x, y in zip(a, b, strict=True))


def report(benches: Sequence[ScoringBench], load_note: str) -> str:
    """The human-readable table: both paths and the floor, for every dtype measured."""
    first = benches[0]
    lines = [
        f"Scoring benchmark: {first.model}, mode {first.mode}, {first.options} options, "
        f"{len(first.cached.latencies)} decisions.",
        f"Prompts: the prompt builder's, along the ground-truth plan of kitchen mission {MISSION}.",
        load_note,
    ]
    for bench in benches:
        rows = [
            ("median decision (s)", f"{bench.naive.median:.3f}", f"{bench.cached.median:.3f}"),
            (
                "decisions per second",
                f"{bench.naive.per_second:.3f}",
                f"{bench.cached.per_second:.2f}",
            ),
            (
                "tokens forwarded",
                str(bench.naive.tokens_forwarded),
                str(bench.cached.tokens_forwarded),
            ),
        ]
        lines += [
            "",
            f"{bench.dtype}:",
            f"{'':24}{'naive':>12}{'cached':>12}",
            *(f"{name:24}{naive:>12}{cached:>12}" for name, naive, cached in rows),
            f"speedup (decisions per second, cached / naive): {bench.speedup:.1f}x",
            f"max |p_cached - p_naive|: {bench.max_abs_prob_diff:.2e}",
            f"floor (one token's forward pass, median): {bench.floor_s * 1e3:.1f} ms; "
            f"a cached decision's median ratio to it: {bench.ratio_to_floor:.2f}x",
            f"a sub-task's first decision (slowest of {len(bench.openings)}): "
            f"{bench.slowest_opening_s * 1e3:.0f} ms",
        ]
        if bench is not first:
            speed = first.cached.median / bench.cached.median
            than = f"{speed:.2f}x faster" if speed >= 1 else f"{1 / speed:.2f}x slower"
            lines.append(
                f"max |p_{bench.dtype} - p_{first.dtype}| (cached): {_apart(bench, first):.2e}; "
                f"median cached decision {than} than {first.dtype}"
            )
    return "\n".join(lines)
