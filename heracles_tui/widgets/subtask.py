"""The sub-task panel: pi_next, Sigma_unsafe and Sigma_unc, each with its text and why."""

from __future__ import annotations

from collections.abc import Mapping

from rich.console import RenderableType
from rich.table import Table
from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget

from core.events import UncReason
from core.operation.run_view import RunView
from core.terminal_text import printable

_WHY = {
    UncReason.HALT: "halted at a help request, until another sub-task completes",
    UncReason.BLOCKED: "blocked by the world, for the rest of the mission",
}


class SubtaskPanel(Widget):
    """What the symbolic planner asks for now, and what it keeps out."""

    view: reactive[RunView | None] = reactive(None, layout=True)
    """The run so far."""
    whole_mission: reactive[bool] = reactive(False, layout=True)
    """Whether the planner plans the whole mission with one prompt (KnowNo, SayCan): it
    has no sub-task, no Sigma_unsafe and no Sigma_unc to show."""

    def __init__(
        self, predicates: Mapping[str, str], *, id: str | None = None, classes: str | None = None
    ) -> None:
        super().__init__(id=id, classes=classes)
        self.predicates = dict(predicates)

    def render(self) -> RenderableType:
        view = self.view
        table = Table.grid(padding=(0, 1))
        table.add_column(style="bold", no_wrap=True)
        table.add_column()
        if self.whole_mission:
            over = view is not None and view.end is not None
            why = "the mission is over" if over else "this planner plans the whole mission at once"
            table.add_row("π_next", Text(f"none: {why}", style="dim"))
            table.add_row("Σ_unsafe", Text("none: no sub-tasks to keep out", style="dim"))
            table.add_row("Σ_unc", Text("none: a halt ends the mission", style="dim"))
            return table
        subtask = view.subtask if view is not None else None
        if subtask is None:
            over = view is not None and view.end is not None
            table.add_row(
                "π_next", Text("none: the mission is over" if over else "none yet", style="dim")
            )
        else:
            table.add_row(
                "π_next",
                Text.assemble(
                    (printable(subtask.next), "bold green"), " ", printable(subtask.text)
                ),
            )
        unsafe = sorted(subtask.unsafe) if subtask is not None else []
        if not unsafe:
            table.add_row("Σ_unsafe", Text("none", style="dim"))
        for i, atom in enumerate(unsafe):
            line = Text.assemble(
                (printable(atom), "bold red"), " ", printable(self.predicates.get(atom, ""))
            )
            table.add_row("Σ_unsafe" if i == 0 else "", line)
        unc = view.unc if view is not None else ()
        if not unc:
            table.add_row("Σ_unc", Text("none", style="dim"))
        for i, (atom, why) in enumerate(unc):
            line = Text.assemble((printable(atom), "bold yellow"), " ", (_WHY[why], "dim"))
            table.add_row("Σ_unc" if i == 0 else "", line)
        return table
