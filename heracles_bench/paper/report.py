"""The evaluation record as Markdown tables, and written out with the figures.

Every table and figure is drawn from the record alone, so a ``results.json`` can be
rendered again without running anything. A quick run says QUICK in every output.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from core import atomic_file
from core.planners import look
from heracles_bench.paper.plots import draw_all

PAPER_SCENARIOS = 111
"""Validation scenarios of the paper's protocol (25 easy, 15 medium, 71 hard)."""


def banner(results: Mapping[str, Any]) -> str:
    """The line that opens every output: what run this is."""
    kind = "QUICK run (few scenarios and draws; a test of the pipeline, not a result)"
    if not results["quick"]:
        n = results["validation_scenarios"]
        kind = (
            "Full run"
            if n >= PAPER_SCENARIOS
            else (
                f"Reduced run ({n} of the paper's {PAPER_SCENARIOS} validation scenarios, in its "
                "proportions of easy, medium and hard)"
            )
        )
    return (
        f"{kind}: model {results['model']}, {results['validation_scenarios']} kitchen "
        f"validation scenarios, {results['calibration_draws']} calibration draws of "
        f"{results['calibration_m']} sequences."
    )


def _pct(value: float | None) -> str:
    return "n/a" if value is None else f"{value:.1%}"


def help_table(results: Mapping[str, Any]) -> str:
    """Table 1: success and both help rates with the oracle user at each target."""
    lines = [
        "| method | 1 - alpha | success | help: missions that asked | help: decisions that asked |",
        "|---|---:|---:|---:|---:|",
    ]
    lines.extend(
        f"| {look(r['method']).label} | {r['target']:.2f} | {_pct(r['success'])} | "
        f"{_pct(r['help_mission'])} | {_pct(r['help_step'])} |"
        for r in results["help"]
    )
    return "\n".join(lines)


def _rescued(row: Mapping[str, Any]) -> str:
    """The share of missions that asked for help and succeeded, and their mean count."""
    share = row.get("rescued_by_help")
    if share is None:
        return "n/a"
    return f"{share:.1%} ({share * row['missions']:.1f} of {row['missions']})"


def expert_table(results: Mapping[str, Any]) -> str:
    """HERACLEs helped by the oracle user (from the set) and by the operator who knows the
    answer (from every decision), on the same scenarios, draws and sets."""
    lines = [
        "| 1 - alpha | success, oracle user | rescued by help, oracle user | success, operator "
        "who knows the answer | help: missions that asked | help: decisions that asked | "
        "rescued by help |",
        "|---:|---:|---:|---:|---:|---:|---:|",
    ]
    oracle = {r["target"]: r for r in results["help"] if r["method"] == "heracles"}
    for r in results.get("expert_help", ()):
        paper = oracle[r["target"]]
        lines.append(
            f"| {r['target']:.2f} | {_pct(paper['success'])} | {_rescued(paper)} | "
            f"{_pct(r['success'])} | {_pct(r['help_mission'])} | {_pct(r['help_step'])} | "
            f"{_rescued(r)} |"
        )
    return "\n".join(lines)


def subtask_modes_table(results: Mapping[str, Any]) -> str:
    """HERACLEs with its sub-tasks padded to T (the paper's) and finished at their goal."""
    lines = [
        "| sub-tasks | 1 - alpha | success | help: missions that asked | "
        "help: decisions that asked | LLM seconds per plan |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    modes = {"padded": "padded to T (the paper's)", "finish_at_goal": "finished at the goal"}
    lines.extend(
        f"| {modes[r['mode']]} | {r['target']:.2f} | {_pct(r['success'])} | "
        f"{_pct(r['help_mission'])} | {_pct(r['help_step'])} | "
        f"{r['llm_seconds_per_plan']:.1f} |"
        for r in results.get("subtask_modes", ())
    )
    return "\n".join(lines)


def no_help_table(results: Mapping[str, Any]) -> str:
    """Table 2: mission success without help, by difficulty, model time per plan, and how the
    generative baselines' runs failed (the scoring methods only ever choose an action of S)."""
    lines = [
        "| method | easy | medium | hard | LLM seconds per plan | failures: hallucinated / "
        "wrong valid actions |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    runtime = results["no_help_runtime"]
    failures = results.get("no_help_failures", {})
    for method, seconds in runtime.items():
        cells = {
            r["difficulty"]: r["accuracy"] for r in results["no_help"] if r["method"] == method
        }
        row = " | ".join(_pct(cells.get(d)) for d in ("easy", "medium", "hard"))
        kinds = failures.get(method)
        failed = "chooses from S" if kinds is None else _failures(kinds)
        lines.append(f"| {look(method).label} | {row} | {seconds:.1f} | {failed} |")
    return "\n".join(lines)


def _failures(kinds: Mapping[str, int]) -> str:
    """Hallucinated / wrong valid, and blocked runs when there were any."""
    text = f"{kinds['hallucinated']} / {kinds['wrong']}"
    return text + (f" (and {kinds['blocked']} blocked)" if kinds.get("blocked") else "")


def granularity_table(results: Mapping[str, Any]) -> str:
    """Table 3: HERACLEs' success and help as the same deliveries get coarser predicates."""
    lines = [
        "| formula | predicates grouped | success | help: missions that asked | "
        "help: decisions that asked |",
        "|---|---|---:|---:|---:|",
    ]
    lines.extend(
        f"| {r['formula']} | {r['grouping']} | {_pct(r['success'])} | "
        f"{_pct(r['help_mission'])} | {_pct(r['help_step'])} |"
        for r in results["granularity"]
    )
    missions = results["granularity"][0]["missions"] if results["granularity"] else 0
    return "\n".join(lines) + (
        f"\n\nEach formula: {missions} missions delivering four objects in any order "
        "(the same deliveries for every formula), calibrated leave-one-out on its own missions."
    )


def spec_table(results: Mapping[str, Any]) -> str:
    """Table 4: length of the LTL-NL formula and of its robot-state expansion."""
    lines = [
        "| difficulty | LTL-NL predicates (distinct) | LTL-NL operators | state-level predicates "
        "(distinct) | state-level operators |",
        "|---|---:|---:|---:|---:|",
    ]
    for r in results["spec_length"]:
        n, s = r["natural_length"], r["state_length"]
        lines.append(
            f"| {r['difficulty']} | {n['occurrences']} ({n['atoms']}) | {n['operators']} | "
            f"{s['occurrences']} ({s['atoms']}) | {s['operators']} |"
        )
    formulas = [
        f"- {r['difficulty']}: `{r['natural']}` becomes `{r['state_level']}`"
        for r in results["spec_length"]
    ]
    return "\n".join([*lines, "", *formulas])


def runtime_table(results: Mapping[str, Any]) -> str:
    """Table 5: where the time goes."""
    r = results["runtime"]
    load = r["model_load_seconds"]
    median = r["decision_seconds_median"]
    lines = [
        "| quantity | value |",
        "|---|---:|",
        "| model load | "
        + ("not loaded (every score was cached)" if load is None else f"{load:.1f} s")
        + " |",
        "| median decision latency (LLM, as computed) | "
        + ("n/a" if median is None else f"{median * 1e3:.0f} ms")
        + f" over {r['decisions_timed']} decisions |",
    ]
    lines.extend(
        f"| LLM time per plan, {look(m).label}, no help | {s:.1f} s |"
        for m, s in r["llm_seconds_per_plan"].items()
    )
    for key, seconds in r["llm_seconds_per_plan_with_help"].items():
        method, target = key.split("@")
        label = look(method).label
        lines.append(f"| LLM time per plan, {label}, oracle user at {target} | {seconds:.1f} s |")
    lines.append(
        f"| symbolic planner per sub-task | {r['planner_seconds_per_subtask'] * 1e6:.1f} µs |"
    )
    return "\n".join(lines)


def city_table(results: Mapping[str, Any]) -> str:
    """The city with unknown obstacles: success, help and rescues by alternative sub-tasks."""
    c = results["city"]
    return "\n".join(
        [
            "| scenarios | 1 - alpha | success | help (missions) | help (decisions) | rescued |",
            "|---:|---:|---:|---:|---:|---:|",
            f"| {c['scenarios']} | {c['target']:.2f} | {_pct(c['success'])} | "
            f"{_pct(c['help_mission'])} | {_pct(c['help_step'])} | {_pct(c['rescued'])} |",
        ]
    )


def markdown(results: Mapping[str, Any]) -> str:
    """Every table, with a heading and what its columns mean."""
    quick = " (QUICK)" if results["quick"] else ""
    sections = [
        f"# HERACLEs paper benchmark{quick}",
        banner(results),
        "Help rates: *missions that asked* is the share of missions in which the robot asked "
        "at least once (the paper's help rate); *decisions that asked* is the share of all "
        "decisions at which it asked. Rates are means over the calibration draws.",
        f"## 1. HERACLEs vs KnowNo with the oracle user{quick}",
        help_table(results),
        f"## 1b. HERACLEs' sub-tasks padded to T or finished at the goal{quick}",
        subtask_modes_table(results),
        "Finished at the goal, a sub-task ends when its predicate holds and the mission when "
        "the DFA accepts; calibration builds the same shorter sequences, so the guarantee is "
        "the same theorem over shorter sequences.",
        f"## 1c. HERACLEs with an operator who knows the answer{quick}",
        expert_table(results),
        "The oracle user (the paper's) picks the ground truth only from the prediction set and "
        "halts when the set misses it or is empty; the operator who knows the answer (help "
        "policy `expert`) sees every decision, as a person at the console does, and halts "
        "only when no decision is correct. *Rescued by help*: missions that asked for help at "
        "least once and succeeded (mean share over draws, and the mean count).",
        f"## 2. Without help: mission success by difficulty{quick}",
        no_help_table(results),
        f"## 3. Predicate granularity, 1 - alpha = 0.9{quick}",
        granularity_table(results),
        f"## 4. Specification length{quick}",
        spec_table(results),
        f"## 5. Runtime{quick}",
        runtime_table(results),
        f"## City with unknown obstacles (HERACLEs, oracle user){quick}",
        city_table(results),
        "*rescued*: missions in which a sub-task was set aside (a halt or a block) and the "
        "mission still succeeded through the symbolic planner's alternatives.",
    ]
    return "\n\n".join(sections) + "\n"


def write(results: Mapping[str, Any], out: Path) -> list[Path]:
    """``results.json``, ``tables.md`` and the figures into ``out``; the paths written."""
    out.mkdir(parents=True, exist_ok=True)
    written = [out / "results.json", out / "tables.md"]
    atomic_file.write_text(written[0], json.dumps(results, indent=1) + "\n")
    atomic_file.write_text(written[1], markdown(results))
    written.extend(draw_all(results, out))
    return written
