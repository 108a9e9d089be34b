"""The plan panel: decisions carried out so far, numbered, with perception feedback."""

from __future__ import annotations

from rich.console import RenderableType
from rich.table import Table
from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget

from heracles_tui.run_view import PlanStep


class PlanPanel(Widget):
    """The executed plan, newest at the bottom, cut to the panel's height."""

    plan: reactive[tuple[PlanStep, ...]] = reactive(())
    """The steps so far."""

    def render(self) -> RenderableType:
        if not self.plan:
            return Text("Nothing done yet.", style="dim")
        table = Table.grid(padding=(0, 1))
        table.add_column(justify="right", no_wrap=True, style="dim")
        table.add_column(no_wrap=True)
        table.add_column(overflow="ellipsis", no_wrap=True)
        for step in self.plan[-max(1, self.size.height) :]:
            if step.blocked is not None:
                what = Text(f"✗ {step.text}", style="bold red")
                note = Text(f"blocked: {step.blocked}", style="red")
            else:
                what = Text(step.text)
                note = Text(step.perception, style="italic")
                if step.completed:
                    note = Text.assemble(
                        (f"✓ {', '.join(sorted(step.completed))} ", "bold green"), note
                    )
            if step.helped is not None:
                what.append(f" [{step.helped}]", style="yellow")
            table.add_row(str(step.t), what, note)
        return table

    def on_resize(self) -> None:
        self.refresh()
