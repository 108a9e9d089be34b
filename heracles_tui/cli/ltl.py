"""``heracles ltl``: the DFA of a mission and the planner's next sub-task, as JSON or tables.

The JSON shapes are a contract other tools rely on (issue 2): keep the keys as they are.
"""

from __future__ import annotations

import csv
import json

import typer

from core.errors import UserError
from core.ltl.dfa import DEFAULT_MAX_APS, DEFAULT_MAX_STATES, MAX_APS, MAX_STATES, Dfa, build_dfa
from core.ltl.printer import atom_to_string, to_string

ltl_app = typer.Typer(
    name="ltl",
    help="Translate co-safe LTL missions into automata and ask the symbolic planner.",
    no_args_is_help=True,
)

_FORMULA = typer.Argument(..., help="A co-safe LTL formula, e.g. 'F \"deliver the coke\" & F b'.")
_JSON = typer.Option(False, "--json", help="Print JSON instead of a table.")
_MAX_STATES = typer.Option(
    DEFAULT_MAX_STATES,
    "--max-states",
    min=1,
    max=MAX_STATES,
    help="Give up past this many states.",
)
_MAX_APS = typer.Option(
    DEFAULT_MAX_APS, "--max-aps", min=0, max=MAX_APS, help="Refuse formulas with more atoms."
)


def _build(text: str, max_states: int, max_aps: int) -> tuple[str, Dfa]:
    from core.ltl.parser import parse

    formula = parse(text)
    return to_string(formula), build_dfa(formula, max_states=max_states, max_aps=max_aps)


@ltl_app.command("dfa")
def dfa_command(
    formula: str = _FORMULA,
    *,
    as_json: bool = _JSON,
    max_states: int = _MAX_STATES,
    max_aps: int = _MAX_APS,
) -> None:
    """Print the minimal DFA of the good prefixes of FORMULA."""
    text, dfa = _build(formula, max_states, max_aps)
    if as_json:
        transitions = [
            {"source": source, "target": target, "guard": to_string(guard)}
            for source in dfa.states
            for target, guard in dfa.edges(source).items()
        ]
        document = {
            "formula": text,
            "aps": list(dfa.aps),
            "states": list(dfa.states),
            "initial": dfa.initial,
            "accepting": sorted(dfa.accepting, key=int),
            "transitions": transitions,
        }
        typer.echo(json.dumps(document, ensure_ascii=False))
    else:
        from rich.console import Console

        from heracles_tui.cli.ltl_render import dfa_table

        Console().print(dfa_table(dfa, title=f"DFA of {text}"))


@ltl_app.command("next")
def next_command(
    formula: str = _FORMULA,
    *,
    trace: list[str] = typer.Option(  # noqa: B008
        [],
        "--trace",
        help='Atoms completed at one step, comma-separated ("" for none); repeat per step.',
    ),
    unc: list[str] = typer.Option(  # noqa: B008
        [], "--unc", help="An atom the planner may not propose now (Sigma_unc); repeatable."
    ),
    as_json: bool = _JSON,
    max_states: int = _MAX_STATES,
    max_aps: int = _MAX_APS,
) -> None:
    """Run the DFA of FORMULA over the trace and print the planner's next sub-task."""
    from core.ltl.planner import SymbolicPlanner

    _, dfa = _build(formula, max_states, max_aps)
    letters = [_letter(dfa, step, index) for index, step in enumerate(trace, start=1)]
    uncertain = frozenset(_known(dfa, name.strip(), "--unc") for name in unc)
    state = dfa.run(letters)
    task = SymbolicPlanner(dfa).plan(state, uncertain)
    if as_json:
        document = {
            "state": state,
            "accepting": dfa.is_accepting(state),
            "next": task.next,
            "unsafe": [atom for atom in dfa.aps if atom in task.unsafe],
            "candidates": list(task.candidates),
            "distance": task.distance,
        }
        typer.echo(json.dumps(document, ensure_ascii=False))
    else:
        from rich.console import Console

        from heracles_tui.cli.ltl_render import subtask_table

        Console().print(subtask_table(dfa, state, task))


def _letter(dfa: Dfa, step: str, index: int) -> frozenset[str]:
    """The atoms of one ``--trace`` value; quoted atoms may contain commas."""
    fields = next(csv.reader([step], skipinitialspace=True))
    where = f"--trace step {index}"
    return frozenset(_known(dfa, field.strip(), where) for field in fields if field.strip())


def _known(dfa: Dfa, name: str, where: str) -> str:
    if len(name) >= 2 and name[0] == name[-1] == '"':
        name = name[1:-1]
    if name not in dfa.aps:
        atoms = ", ".join(f"`{atom_to_string(atom)}`" for atom in dfa.aps) or "none"
        raise UserError(
            f"Unknown atom `{atom_to_string(name)}` in {where}: the formula's atoms are "
            f"{atoms}. Use one of those names exactly as in the formula."
        )
    return name
