"""The DFA panel: states with the current one marked, distances, transitions taken."""

from __future__ import annotations

from rich.console import Group, RenderableType
from rich.table import Table
from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget

from core.events import UncReason
from core.ltl.dfa import Dfa
from core.ltl.planner import SymbolicPlanner
from core.operation.run_view import RunView
from core.terminal_text import printable


def distance_label(distance: int | None) -> str:
    """Sub-tasks still needed, or ``∞`` when acceptance cannot be reached."""
    return "∞" if distance is None else str(distance)


class DfaPanel(Widget):
    """Every DFA state with its distance to acceptance under the current Sigma_unc.

    Distances are the symbolic planner's, avoiding halted sub-tasks where possible and
    blocked ones always, as the runner plans.
    """

    view: reactive[RunView | None] = reactive(None, layout=True)
    """The run so far."""

    def __init__(self, dfa: Dfa, *, id: str | None = None, classes: str | None = None) -> None:
        super().__init__(id=id, classes=classes)
        self.dfa = dfa
        self.planner = SymbolicPlanner(dfa)

    def render(self) -> RenderableType:
        view = self.view
        if view is None:
            return ""
        unc = frozenset(a for a, _ in view.unc)
        blocked = frozenset(a for a, why in view.unc if why is UncReason.BLOCKED)
        table = Table.grid(padding=(0, 1), expand=True)
        table.add_column(no_wrap=True, min_width=len("state"))
        table.add_column(justify="right", no_wrap=True, min_width=len("to go"))
        table.add_column(no_wrap=True, overflow="ellipsis", ratio=1)
        table.add_row(
            Text("state", style="dim"),
            Text("to go", style="dim"),
            Text("still to satisfy", style="dim"),
        )
        for state in self.dfa.states:
            here = state == view.dfa_state
            distance = self.planner.plan(state, unc, impossible=blocked).distance
            mark = ("▶ " if here else "  ") + state + (" ✓" if self.dfa.is_accepting(state) else "")
            style = "bold reverse" if here else ""
            table.add_row(
                Text(mark, style=style),
                Text(distance_label(distance), style=style),
                Text(printable(self.dfa.graph.nodes[state]["formula"]), style=style or "dim"),
            )
        path = Text("taken ", style="dim")
        if view.transitions:
            path.append(self.dfa.initial)
            for move in view.transitions:
                path.append(f" -{{{','.join(sorted(move.letter))}}}-> ", style="cyan")
                path.append(move.target)
        else:
            path.append("none yet")
        done = Text("done  ", style="dim")
        done.append(", ".join(printable(a) for a in view.done_order) or "nothing yet")
        return Group(table, path, done)
