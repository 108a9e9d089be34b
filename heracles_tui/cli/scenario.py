"""``heracles scenario``: check scenario files, list decisions, sample missions, ground truth."""

from __future__ import annotations

import json
import sys
import warnings

import typer

from core.scenario.loader import OperatorJudgedWarning, load
from core.scenario.model import Scenario
from core.scenario.schema import schema_text
from core.world.decisions import decisions as decision_set

scenario_app = typer.Typer(
    name="scenario",
    help="Check scenario files, list their decisions, sample missions, compute ground truth.",
    no_args_is_help=True,
)

FILE = typer.Argument(..., help="A scenario YAML file, or a shipped scenario's name (kitchen).")
JSON = typer.Option(False, "--json", help="Print JSON instead of text.")


def _load(source: str) -> Scenario:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", OperatorJudgedWarning)
        scenario = load(source)
    for warning in caught:
        print(f"heracles: warning: {warning.message}", file=sys.stderr)
    return scenario


@scenario_app.command()
def validate(file: str = FILE) -> None:
    """Check a scenario file and summarise it; problems are listed with file, line and field."""
    scenario = _load(file)
    typer.echo(
        f"{file}: scenario {scenario.name!r} is valid: {len(scenario.locations)} locations, "
        f"{len(scenario.objects)} objects, {len(scenario.containers)} containers, "
        f"{len(scenario.obstacles)} obstacles, {len(decision_set(scenario))} decisions, "
        f"{len(scenario.missions)} missions, horizon {scenario.horizon}."
    )


@scenario_app.command()
def decisions(file: str = FILE, as_json: bool = JSON) -> None:
    """List the decision set S in its stable order, with the texts the LLM scores."""
    found = decision_set(_load(file))
    if as_json:
        rows = [
            {"index": i, "skill": d.skill.value, "argument": d.argument, "text": d.text}
            for i, d in enumerate(found)
        ]
        typer.echo(json.dumps(rows, indent=2))
        return
    for index, decision in enumerate(found):
        typer.echo(f"{index:3d}  {decision.text}")


@scenario_app.command()
def schema() -> None:
    """Print the JSON Schema of scenario files (checked in as scenarios/scenario.schema.json)."""
    typer.echo(schema_text(), nl=False)
