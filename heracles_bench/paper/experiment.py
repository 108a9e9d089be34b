"""The whole evaluation: every experiment of the paper, gathered into one JSON-ready record.

The record is what ``results.json`` holds; the Markdown tables and the figures are drawn
from it alone (:mod:`heracles_bench.paper.report`, :mod:`heracles_bench.paper.plots`).
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, replace
from functools import partial
from typing import Any

from core.choices import HelpPolicy
from core.conformal import calibrate
from core.generative.episode import GenerativeOutcome
from core.llm.cached_backend import CachedBackend
from core.ltl.dfa import build_dfa
from core.ltl.parser import parse
from core.ltl.planner import SymbolicPlanner
from core.planners import GENERATIVE, PLANNERS
from core.planners.registry import ScoringPlanner
from core.prompt.style import PromptStyle
from core.scenario.loader import load
from core.scenario.model import Deliver, Goal, Mission, Predicate, Scenario
from core.truth.distributions import GRANULARITY, sample
from heracles_bench.paper import generative, spec_length
from heracles_bench.paper.protocol import (
    DIFFICULTIES,
    Bench,
    Case,
    Knowing,
    feasible_missions,
    kitchen_missions,
)
from heracles_bench.paper.rates import Outcome, Rates, averaged, calibration_subsets, rates

Report = Callable[[str, int, int], None]
"""Progress: (phase, done, total)."""


@dataclass(frozen=True, slots=True)
class Settings:
    """How much of the protocol to run."""

    quick: bool
    counts: Mapping[str, int]
    """Validation scenarios per difficulty (the paper: 25 easy, 15 medium, 71 hard)."""
    draws: int
    """Calibration draws averaged over (the paper: 100)."""
    m: int
    """Calibration sequences per draw (the paper: 20)."""
    city_scenarios: int
    city_m: int
    granularity_missions: int
    """Missions per formula of the granularity table (each its four formulas' pool)."""
    seed: int = 2000
    targets: tuple[float, ...] = (0.90, 0.95)
    """Mission success targets 1 - alpha of the help table."""
    sweep: tuple[float, ...] = (0.5, 0.6, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95)
    """1 - alpha values of the calibration plots."""
    no_help_alpha: float = 0.1
    """KnowNo without help still forms sets (then takes the top decision); at this level."""


FULL = Settings(
    quick=False,
    counts={"easy": 25, "medium": 15, "hard": 71},
    draws=100,
    m=20,
    city_scenarios=30,
    city_m=15,
    granularity_missions=25,
)


def reduced(scenarios: int) -> Settings:
    """The full protocol on ``scenarios`` validation scenarios instead of the paper's 111,
    split across difficulties in the paper's proportions (largest remainders), with the
    city run shrunk alike; for a machine that cannot afford the whole run."""
    paper = FULL.counts
    total = sum(paper.values())
    if scenarios >= total:
        return FULL
    shares = {d: scenarios * n / total for d, n in paper.items()}
    counts = {d: max(1, int(share)) for d, share in shares.items()}
    by_remainder = sorted(paper, key=lambda d: shares[d] - int(shares[d]), reverse=True)
    for d in by_remainder[: max(0, scenarios - sum(counts.values()))]:
        counts[d] += 1
    city = max(3, round(FULL.city_scenarios * scenarios / total))
    grouped = max(3, round(FULL.granularity_missions * scenarios / total))
    return replace(FULL, counts=counts, city_scenarios=city, granularity_missions=grouped)


QUICK = Settings(
    quick=True,
    counts={"easy": 1, "medium": 1, "hard": 1},
    draws=5,
    m=2,
    city_scenarios=2,
    city_m=1,
    granularity_missions=2,
)

SPEC_MISSIONS: tuple[tuple[str, str, tuple[tuple[str, str], ...]], ...] = (
    ("easy", "F pi1", (("water_bottle", "location_A"),)),
    ("medium", "F pi1 & F pi2", (("apple", "location_A"), ("coke_2", "location_B"))),
    (
        "hard",
        "F pi1 & F pi2 & F pi3 & F pi4 & (!pi4 U pi1)",
        (
            ("coke_1", "location_B"),
            ("pen", "location_A"),
            ("tin_can", "table"),
            ("apple", "location_B"),
        ),
    ),
)
"""The paper's specification-length examples, one per difficulty, on kitchen deliveries."""


def delivery_mission(
    scenario: Scenario, mission_id: str, formula: str, deliveries: Sequence[tuple[str, str]]
) -> Mission:
    """A mission whose predicate ``pi<i>`` delivers object ``i`` to its place."""
    predicates = {
        f"pi{i}": Predicate(
            text=f"Deliver {scenario.object(obj).name} to {scenario.location(to).name}",
            goal=Goal(deliver=Deliver(object=obj, to=to)),
        )
        for i, (obj, to) in enumerate(deliveries, start=1)
    }
    return Mission(id=mission_id, formula=formula, predicates=predicates)


def run(
    scorer: CachedBackend, settings: Settings, report: Report, *, workers: int = 1
) -> dict[str, Any]:
    """Every experiment, as the record ``results.json`` holds; the ground truth of ``workers``
    missions is scored at once (:attr:`Bench.workers`), which changes no figure but time."""
    started = time.perf_counter()
    kitchen = load("kitchen")
    bench = Bench(kitchen, scorer, workers=workers)
    missions = kitchen_missions(kitchen, settings.counts, settings.seed)
    cases = bench.cases(missions, progress=lambda d, n: report("ground truth", d, n))
    subsets = calibration_subsets(
        len(cases), range(len(cases)), settings.m, settings.draws, settings.seed
    )
    levels = sorted({*settings.sweep, *settings.targets})
    sweep = _sweep(bench, cases, subsets, levels, report)
    help_rows = [
        row for row in sweep if any(abs(row["target"] - t) < 1e-9 for t in settings.targets)
    ]
    expert = _expert(bench, cases, subsets, settings, report)
    no_help = _no_help(bench, cases, subsets, settings, report)
    modes = _subtask_modes(scorer, missions, help_rows, settings, report, workers=workers)
    city, city_bench = _city(scorer, settings, report, workers)
    granularity = _granularity(bench, settings, report)
    spec = [
        asdict(spec_length.compare(kitchen, d, delivery_mission(kitchen, f"spec_{d}", f, ds)))
        for d, f, ds in SPEC_MISSIONS
    ]
    runtime = _runtime(scorer, (bench, city_bench), cases, no_help, help_rows)
    return {
        "quick": settings.quick,
        "model": scorer.model,
        "validation_scenarios": len(cases),
        "calibration_draws": settings.draws,
        "calibration_m": min(settings.m, len(cases) - 1),
        "seed": settings.seed,
        "difficulties": {d: sum(c.difficulty == d for c in cases) for d in DIFFICULTIES},
        "help": help_rows,
        "sweep": sweep,
        "expert_help": expert,
        "no_help": no_help["rows"],
        "no_help_runtime": no_help["runtime"],
        "no_help_failures": no_help["failures"],
        "subtask_modes": modes,
        "granularity": granularity,
        "spec_length": spec,
        "city": city,
        "runtime": runtime,
        "scores": {"cache_hits": scorer.hits, "model_calls": scorer.misses},
        "wall_seconds": time.perf_counter() - started,
    }


def _rates_row(
    method: str, target: float, mean: Rates, per_draw: Sequence[Rates]
) -> dict[str, Any]:
    return {
        "method": method,
        "target": target,
        "success": mean.success,
        "help_mission": mean.help_mission,
        "help_step": mean.help_step,
        "success_sd": statistics.pstdev(r.success for r in per_draw),
        "rescued_by_help": mean.rescued_by_help,
        "missions": mean.missions,
        "decisions": mean.decisions,
        "llm_seconds_per_plan": mean.llm_seconds,
    }


def _sweep(
    bench: Bench,
    cases: Sequence[Case],
    subsets: Sequence[Sequence[Sequence[int]]],
    levels: Sequence[float],
    report: Report,
) -> list[dict[str, Any]]:
    """Success and help of the planners with prediction sets, with the oracle user at every
    level."""
    rows = []
    helped = _helped()
    total = len(helped) * len(levels)
    for spec in helped:
        scores = [c.nonconformity[spec.prompts] for c in cases]
        for level in levels:
            mean, per_draw = averaged(
                subsets,
                scores,
                round(1.0 - level, 12),
                _with_help(bench, cases, spec.name),
            )
            rows.append(_rates_row(spec.name, level, mean, per_draw))
            report("runs with help", len(rows), total)
    return rows


def _expert(
    bench: Bench,
    cases: Sequence[Case],
    subsets: Sequence[Sequence[Sequence[int]]],
    settings: Settings,
    report: Report,
) -> list[dict[str, Any]]:
    """HERACLEs at each target with the operator who knows the answer (the ``expert`` help
    policy) instead of the oracle user: the same validation scenarios, draws and sets, but
    every request answered with the ground truth from all decisions, so that a set which
    misses it (or is empty) no longer means a halt."""
    scores = [c.nonconformity[PromptStyle.SUBTASKS] for c in cases]
    helped = _with_help(bench, cases, "heracles", HelpPolicy.EXPERT)
    rows = []
    for done, target in enumerate(settings.targets):
        mean, per_draw = averaged(subsets, scores, round(1.0 - target, 12), helped)
        rows.append(_rates_row("heracles", target, mean, per_draw))
        report("runs with the knowing operator", done + 1, len(settings.targets))
    return rows


def _no_help(
    bench: Bench,
    cases: Sequence[Case],
    subsets: Sequence[Sequence[Sequence[int]]],
    settings: Settings,
    report: Report,
) -> dict[str, Any]:
    """Mission success without any help, by difficulty: every registered planner (the scoring
    ones as their variant without help, then the generative ones), with how each generative
    run failed."""
    names = [*(s.without_help.key for s in PLANNERS.values()), *GENERATIVE]
    outcomes: dict[str, list[tuple[str, Any]]] = {name: [] for name in names}
    written: dict[str, list[GenerativeOutcome]] = {name: [] for name in GENERATIVE}
    for done, (i, case) in enumerate(enumerate(cases)):
        for spec in PLANNERS.values():
            calibration = None
            if spec.without_help.sets:
                pool = [cases[j].nonconformity[spec.prompts] for j in subsets[0][i]]
                calibration = calibrate(pool, settings.no_help_alpha)
            outcome = bench.without_help(case.mission, spec.name, calibration)
            outcomes[spec.without_help.key].append((case.difficulty, outcome))
        for name, writer in GENERATIVE.items():
            result = generative.run(bench, case.mission, writer.plan)
            written[name].append(result)
            outcomes[name].append((case.difficulty, generative.as_outcome(result)))
        report("runs without help", done + 1, len(cases))
    rows = []
    for name, found in outcomes.items():
        for difficulty in DIFFICULTIES:
            chosen = [o for d, o in found if d == difficulty]
            if chosen:
                rows.append(
                    {
                        "method": name,
                        "difficulty": difficulty,
                        "accuracy": rates(chosen).success,
                        "missions": len(chosen),
                    }
                )
    runtime = {
        name: statistics.fmean(o.llm_seconds for _, o in found) for name, found in outcomes.items()
    }
    failures = {name: generative.failures(runs) for name, runs in written.items()}
    return {"rows": rows, "runtime": runtime, "failures": failures}


def _subtask_modes(
    scorer: CachedBackend,
    missions: Sequence[tuple[str, Mission]],
    help_rows: Sequence[Mapping[str, Any]],
    settings: Settings,
    report: Report,
    *,
    workers: int = 1,
) -> list[dict[str, Any]]:
    """HERACLEs with the oracle user at each target, its sub-tasks padded to T (the paper's
    runs, table 1's rows) and finished at their goal (the console's default), calibrated the
    same way on the same validation missions and draws."""
    finishing = Bench(load("kitchen"), scorer, padded=False, workers=workers)
    cases = finishing.cases(
        missions, (PromptStyle.SUBTASKS,), lambda d, n: report("finish-at-goal truth", d, n)
    )
    subsets = calibration_subsets(
        len(cases), range(len(cases)), settings.m, settings.draws, settings.seed
    )
    scores = [c.nonconformity[PromptStyle.SUBTASKS] for c in cases]
    rows = [{**row, "mode": "padded"} for row in help_rows if row["method"] == "heracles"]
    for done, target in enumerate(settings.targets):
        alpha = round(1.0 - target, 12)
        mean, per_draw = averaged(subsets, scores, alpha, _with_help(finishing, cases, "heracles"))
        rows.append({**_rates_row("heracles", target, mean, per_draw), "mode": "finish_at_goal"})
        report("finish-at-goal runs", done + 1, len(settings.targets))
    return rows


def _city(
    scorer: CachedBackend, settings: Settings, report: Report, workers: int
) -> tuple[dict[str, Any], Bench]:
    """HERACLEs with the oracle user where unknown obstacles block some sub-tasks."""
    city = load("city")
    bench = Bench(city, scorer, workers=workers)
    missions = feasible_missions(city, settings.city_scenarios, settings.seed)
    cases = bench.cases(
        missions, (PromptStyle.SUBTASKS,), lambda d, n: report("city ground truth", d, n)
    )
    mean, per_draw = _heracles_with_help(bench, cases, settings.city_m, settings)
    report("city runs", 1, 1)
    return {
        "scenarios": len(cases),
        "difficulties": {d: sum(c.difficulty == d for c in cases) for d in DIFFICULTIES},
        "calibration_m": min(settings.city_m, len(cases) - 1),
        "target": settings.targets[0],
        "success": mean.success,
        "help_mission": mean.help_mission,
        "help_step": mean.help_step,
        "rescued": mean.rescued,
        "success_sd": statistics.pstdev(r.success for r in per_draw),
    }, bench


def _granularity(bench: Bench, settings: Settings, report: Report) -> list[dict[str, Any]]:
    """Table 3: HERACLEs' help on the same deliveries cut into coarser and coarser predicates."""
    rows = []
    for done, (formula, grouping) in enumerate(GRANULARITY.items()):
        missions = [
            (formula, sample(bench.scenario, formula, settings.seed, i).mission)
            for i in range(settings.granularity_missions)
        ]
        cases = bench.cases(
            missions, (PromptStyle.SUBTASKS,), partial(report, f"{formula} ground truth")
        )
        mean, per_draw = _heracles_with_help(bench, cases, settings.m, settings)
        rows.append(
            {
                "formula": formula,
                "grouping": "+".join(str(size) for size in grouping),
                "predicates": len(grouping),
                "target": settings.targets[0],
                "success": mean.success,
                "help_mission": mean.help_mission,
                "help_step": mean.help_step,
                "missions": len(cases),
                "help_mission_sd": statistics.pstdev(r.help_mission for r in per_draw),
            }
        )
        report("granularity", done + 1, len(GRANULARITY))
    return rows


def _heracles_with_help(
    bench: Bench, cases: Sequence[Case], m: int, settings: Settings
) -> tuple[Rates, list[Rates]]:
    """HERACLEs with the oracle user at the first target, calibrated leave-one-out on cases."""
    subsets = calibration_subsets(len(cases), range(len(cases)), m, settings.draws, settings.seed)
    scores = [c.nonconformity[PromptStyle.SUBTASKS] for c in cases]
    alpha = round(1.0 - settings.targets[0], 12)
    return averaged(subsets, scores, alpha, _with_help(bench, cases, "heracles"))


def _helped() -> list[ScoringPlanner]:
    """The registered planners with prediction sets, which the tables with help compare."""
    return [spec for spec in PLANNERS.values() if spec.conformal]


def _with_help(
    bench: Bench, cases: Sequence[Case], planner: str, policy: Knowing = HelpPolicy.ORACLE
) -> Callable[[int, float], Outcome]:
    """Case ``i``'s run of ``planner`` with the oracle user (or ``policy``) at threshold
    ``q``, as :func:`averaged` wants."""
    return lambda i, q: bench.with_help(cases[i].mission, planner, q, policy)


def _runtime(
    scorer: CachedBackend,
    benches: Sequence[Bench],
    cases: Sequence[Case],
    no_help: Mapping[str, Any],
    help_rows: Sequence[Mapping[str, Any]],
) -> dict[str, Any]:
    """Model load, decision latency, LLM time per plan and symbolic planner time."""
    latencies = [s for b in benches for s in b.seconds.values()]
    return {
        "model_load_seconds": scorer.load_seconds,
        "decision_seconds_median": statistics.median(latencies) if latencies else None,
        "decisions_timed": len(latencies),
        "llm_seconds_per_plan": dict(no_help["runtime"]),
        "llm_seconds_per_plan_with_help": {
            f"{row['method']}@{row['target']:.2f}": row["llm_seconds_per_plan"] for row in help_rows
        },
        "planner_seconds_per_subtask": _planner_seconds(cases),
    }


def _planner_seconds(cases: Sequence[Case]) -> float:
    """Mean time of one symbolic planner query, over every DFA state of every mission."""
    elapsed, queries = 0.0, 0
    for case in cases:
        planner = SymbolicPlanner(build_dfa(parse(case.mission.formula)))
        states = list(planner.dfa.states)
        start = time.perf_counter()
        for state in states:
            planner.plan(state)
        elapsed += time.perf_counter() - start
        queries += len(states)
    return elapsed / queries
