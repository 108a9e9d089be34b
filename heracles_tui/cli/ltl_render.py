"""Rich renderings of a DFA and of the planner's answers, for ``heracles ltl`` and the demo.

Formulas and atoms go into the tables as :class:`rich.text.Text` of their printable form, so
that neither rich markup (``[/x]`` in an atom) nor a terminal escape in them takes effect.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

from rich.table import Table
from rich.text import Text

from core.ltl.dfa import Dfa
from core.ltl.printer import atom_to_string, to_string
from core.terminal_text import printable


def shown(text: str) -> Text:
    """``text`` as a table cell or title: literal, with unprintable characters escaped."""
    return Text(printable(text))


if TYPE_CHECKING:
    from core.ltl.planner import SubTask


def dfa_table(dfa: Dfa, title: str = "DFA") -> Table:
    """One row per transition, grouped by source state, with each state's residual formula."""
    table = Table(title=shown(title), title_justify="left")
    table.add_column("state", justify="right", no_wrap=True)
    table.add_column("still to satisfy (residual)")
    table.add_column("on", style="cyan")
    table.add_column("go to", justify="right", no_wrap=True)
    for state in dfa.states:
        marks = ("→ " if state == dfa.initial else "") + state
        marks += " ✓" if dfa.is_accepting(state) else ""
        edges = dfa.edges(state)
        for i, (target, guard) in enumerate(edges.items()):
            first = i == 0
            table.add_row(
                marks if first else "",
                shown(dfa.residual(state) if first else ""),
                shown(to_string(guard)),
                target,
                end_section=i == len(edges) - 1,
            )
    table.caption = "→ initial state, ✓ accepting (every continuation satisfies the formula)"
    return table


def subtask_table(
    dfa: Dfa, state: str, task: SubTask, meaning: Mapping[str, str] | None = None
) -> Table:
    """The planner's answer in ``state``: pi_next, candidates, Sigma_unsafe and the distance."""

    def atom(name: str) -> str:
        text = atom_to_string(name)
        return f"{text} ({meaning[name]})" if meaning and name in meaning else text

    def atoms(names: tuple[str, ...] | frozenset[str]) -> Text:
        ordered = [name for name in dfa.aps if name in names]
        return Text("\n").join(shown(atom(name)) for name in ordered) or Text("none")

    table = Table(show_header=False, box=None, padding=(0, 2))
    table.add_column(style="bold")
    table.add_column()
    table.add_row("DFA state", shown(f"{state}: {dfa.residual(state)}"))
    table.add_row("accepting", "yes" if dfa.is_accepting(state) else "no")
    table.add_row("pi_next", shown(atom(task.next)) if task.next else "none")
    table.add_row("candidates", atoms(task.candidates))
    table.add_row("Sigma_unsafe", atoms(task.unsafe))
    distance = "unreachable" if task.distance is None else str(task.distance)
    table.add_row("sub-tasks left", distance)
    return table
