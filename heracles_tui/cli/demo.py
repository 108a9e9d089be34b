"""``heracles demo``: the LTL core on the paper's Example 1, step by step.

This is what ``make run`` shows until the world and the operator console exist: the mission's
DFA, the planner's sub-task and unsafe set, what happens when the LLM is unsure about the
proposed sub-task, and how the DFA moves as sub-tasks are completed.
"""

from __future__ import annotations

from rich.console import Console
from rich.panel import Panel
from rich.table import Table

from core.ltl.dfa import build_dfa
from core.ltl.examples import EXAMPLE_1, EXAMPLE_1_SUBTASKS
from core.ltl.parser import parse
from core.ltl.planner import SymbolicPlanner
from heracles_tui.cli.ltl_render import dfa_table, subtask_table


def demo() -> None:
    """Walk through the paper's Example 1 with the DFA and the symbolic planner."""
    console = Console()
    dfa = build_dfa(parse(EXAMPLE_1))
    planner = SymbolicPlanner(dfa)
    meaning = dict(EXAMPLE_1_SUBTASKS)

    legend = Table(show_header=False, box=None, padding=(0, 2))
    for atom, text in meaning.items():
        legend.add_row(atom, text)
    console.print(
        Panel(
            legend,
            title=f"Mission (Example 1): {EXAMPLE_1}",
            subtitle="deliver one traffic cone to A, and only then the fire hydrant to B",
        )
    )
    console.print(dfa_table(dfa, title="1. The mission as a DFA over completed sub-tasks"))

    def show(title: str, state: str, unc: frozenset[str] = frozenset()) -> None:
        console.print(f"\n[bold]{title}[/bold]")
        console.print(subtask_table(dfa, state, planner.plan(state, unc), meaning))

    start = dfa.initial
    show("2. At the start the planner proposes a cone and forbids the hydrant", start)
    show(
        "3. The LLM is unsure how to do pi1, so pi1 joins Sigma_unc: another cone instead",
        start,
        frozenset({"pi1"}),
    )
    after_cone = dfa.step(start, frozenset({"pi2"}))
    show("4. The robot delivers cone 2 (pi2): now only the hydrant is left", after_cone)
    done = dfa.step(after_cone, frozenset({"pi4"}))
    show("5. The robot delivers the hydrant (pi4): the mission is accomplished", done)
    too_early = dfa.step(start, frozenset({"pi4"}))
    show("6. Had it delivered the hydrant first, no plan could succeed any more", too_early)
