"""``heracles scenario``: check scenario files, list decisions, sample missions, ground truth."""

from __future__ import annotations

import json
import sys
import warnings
from typing import TYPE_CHECKING

import typer

from core.errors import UserError
from core.terminal_text import printable
from heracles_tui.cli.options import ScenarioArgument

if TYPE_CHECKING:
    from core.scenario.model import Scenario
    from core.truth.distributions import Draw
    from core.truth.ground_truth import MissionTruth

scenario_app = typer.Typer(
    name="scenario",
    help="Check scenario files, list their decisions, sample missions, compute ground truth.",
    no_args_is_help=True,
)

JSON = typer.Option(False, "--json", help="Print JSON instead of text.")


def _load(source: str) -> Scenario:
    """The scenario, its operator-judged warnings on stderr. (The scenario model and the
    planning code are imported in the commands, so that help starts at once.)"""
    from core.scenario.loader import OperatorJudgedWarning, load

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", OperatorJudgedWarning)
        scenario = load(source)
    for warning in caught:
        print(f"heracles: warning: {printable(str(warning.message))}", file=sys.stderr)
    return scenario


@scenario_app.command()
def validate(file: ScenarioArgument) -> None:
    """Check a scenario file and summarise it; problems are listed with file, line and field.

    The summary names the locations that no path reaches once the obstacles unknown to the
    robot are included (the city's location C), which is how a scenario author spots a
    place walled in by mistake.
    """
    from core.truth.reachability import unreachable_locations
    from core.world.decisions import decisions as decision_set

    scenario = _load(file)
    blocked = ", ".join(sorted(unreachable_locations(scenario))) or "none"
    typer.echo(
        f"{file}: scenario {scenario.name!r} is valid: {len(scenario.locations)} locations, "
        f"{len(scenario.objects)} objects, {len(scenario.containers)} containers, "
        f"{len(scenario.obstacles)} obstacles, {len(decision_set(scenario))} decisions, "
        f"{len(scenario.missions)} missions, horizon {scenario.horizon}; "
        f"unreachable on the true map: {blocked}."
    )


@scenario_app.command()
def decisions(file: ScenarioArgument, as_json: bool = JSON) -> None:
    """List the decision set S in its stable order, with the texts the LLM scores."""
    from core.world.decisions import decisions as decision_set

    found = decision_set(_load(file))
    if as_json:
        rows = [
            {"index": i, "skill": d.skill.value, "argument": d.argument, "text": d.text}
            for i, d in enumerate(found)
        ]
        typer.echo(json.dumps(rows, indent=2))
        return
    for index, decision in enumerate(found):
        typer.echo(f"{index:3d}  {printable(decision.text)}")


@scenario_app.command()
def schema() -> None:
    """Print the JSON Schema of scenario files (checked in as scenarios/scenario.schema.json)."""
    from core.scenario.schema import schema_text

    typer.echo(schema_text(), nl=False)


@scenario_app.command()
def missions(
    file: ScenarioArgument,
    *,
    distribution: str | None = typer.Option(
        None,
        "--distribution",
        help="Sample missions from a distribution instead of listing the file's own: paper "
        "(the paper's mix of easy, medium and hard missions), easy, medium, hard, mixed (the "
        "paper's mix with predicates of every kind) or phi_1, phi_2, phi_3, phi_4 "
        "(granularity).",
    ),
    n: int = typer.Option(
        10, "--n", min=1, max=10_000, help="How many missions to sample (with --distribution)."
    ),
    seed: int = typer.Option(0, "--seed", help="Seed; with the index it fixes each sample."),
    unique_only: bool = typer.Option(
        False, "--unique-only", help="Sample only missions with a unique feasible plan."
    ),
    as_json: bool = JSON,
) -> None:
    """List the file's missions (id, difficulty, formula, description, predicates); with
    --distribution, sample missions instead, each with its count of feasible sequences."""
    from core.truth.distributions import draw

    scenario = _load(file)
    if distribution is None:
        if unique_only:
            raise UserError(
                "--unique-only keeps sampled missions only; pass --distribution too, or leave "
                "--unique-only out to list the file's own missions."
            )
        _own_missions(file, scenario, as_json)
        return
    drawn = draw(scenario, distribution, seed, n, unique_only=unique_only)
    if as_json:
        typer.echo(json.dumps([_draw_json(d) for d in drawn], indent=2))
        return
    for item in drawn:
        sample, count = item.sample, item.sequences
        verdict = {0: "infeasible", 1: "unique" if count.unique else "1 sequence, tied plans"}
        typer.echo(
            f"{sample.index:4d}  {sample.category.value}/{sample.template}  "
            f"{verdict.get(count.count, f'{count.count}+ sequences')}  "
            f"{printable(sample.mission.formula)}"
        )
        for name, predicate in sample.mission.predicates.items():
            typer.echo(f"        {name}: {printable(predicate.text)}")


def _own_missions(file: str, scenario: Scenario, as_json: bool) -> None:
    """Print the missions the scenario file states, in its order."""
    from core.scenario.model import DIFFICULTIES

    if as_json:
        rows = [
            {"difficulty": m.difficulty, "mission": m.model_dump(mode="json")}
            for m in scenario.missions
        ]
        typer.echo(json.dumps(rows, indent=2))
        return
    if not scenario.missions:
        typer.echo(f"{file}: the scenario states no missions; pass --distribution to sample some.")
        return
    width = max(len(m.id) for m in scenario.missions)
    column = max(map(len, DIFFICULTIES))
    for mission in scenario.missions:
        difficulty = (mission.difficulty or "").ljust(column)
        typer.echo(f"{mission.id.ljust(width)}  {difficulty}  {printable(mission.formula)}")
        if mission.description:
            typer.echo(f"        {printable(mission.description)}")
        for name, predicate in mission.predicates.items():
            typer.echo(f"        {name}: {printable(predicate.text)}")


def _draw_json(item: Draw) -> dict[str, object]:
    return {
        "index": item.sample.index,
        "distribution": item.sample.distribution,
        "seed": item.sample.seed,
        "category": item.sample.category.value,
        "template": item.sample.template,
        "sequences": item.sequences.count,
        "unique": item.sequences.unique,
        "first_sequence": item.sequences.first,
        "mission": item.sample.mission.model_dump(mode="json"),
    }


@scenario_app.command("ground-truth")
def ground_truth(
    file: ScenarioArgument,
    mission: str = typer.Option(..., "--mission", help="The id of a mission in the file."),
    as_json: bool = JSON,
) -> None:
    """The ground-truth plan of a mission along the symbolic planner's sub-tasks."""
    from core.truth.ground_truth import Feasibility, mission_truth

    scenario = _load(file)
    spec = scenario.mission(mission)
    truth = mission_truth(scenario, spec)
    if as_json:
        typer.echo(json.dumps(_truth_json(truth), indent=2))
        return
    outcome = "accepted" if truth.accepted else "NOT completed"
    aside = ", ".join(sorted(truth.unc)) or "none"
    typer.echo(f"Mission {spec.id!r} on {scenario.name!r}: {outcome}; set aside (unc): {aside}.")
    for step in truth.steps:
        sub = step.truth
        unsafe = ", ".join(sorted(sub.unsafe)) or "none"
        head = f"[{step.dfa_state}] {sub.target} {spec.predicates[sub.target].text!r}"
        typer.echo(f"{head} (unsafe: {unsafe}): {sub.describe()}")
        if sub.status is Feasibility.FEASIBLE:
            for number, decision in enumerate(sub.canonical, 1):
                typer.echo(f"    {number}. {printable(decision.text)}")


def _truth_json(truth: MissionTruth) -> dict[str, object]:
    return {
        "mission": truth.mission,
        "accepted": truth.accepted,
        "unc": sorted(truth.unc),
        "plan": [d.text for d in truth.plan],
        "subtasks": [
            {
                "dfa_state": step.dfa_state,
                "target": step.truth.target,
                "unsafe": sorted(step.truth.unsafe),
                "status": step.truth.status.value,
                "length": step.truth.length,
                "plans": [[d.text for d in plan] for plan in step.truth.plans],
                "letters": [sorted(letter) for letter in step.letters],
                "perceptions": list(step.perceptions),
            }
            for step in truth.steps
        ],
    }
