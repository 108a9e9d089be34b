"""The plan panel: decisions carried out so far, numbered, with perception feedback."""

from __future__ import annotations

from rich.console import RenderableType
from rich.table import Table
from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget

from core.terminal_text import printable
from heracles_tui.run_view import PlanStep


class PlanPanel(Widget):
    """The executed plan, newest at the bottom, cut to the panel's height."""

    plan: reactive[tuple[PlanStep, ...]] = reactive(())
    """The steps so far."""

    def render(self) -> RenderableType:
        if not self.plan:
            return Text("Nothing done yet.", style="dim")
        shown = self.plan[-max(1, self.size.height) :]
        rows = [_row(step) for step in shown]
        widest = max(what.cell_len for what, _ in rows)
        table = Table.grid(padding=(0, 1), expand=True)
        table.add_column(
            justify="right", no_wrap=True, style="dim", min_width=len(str(shown[-1].t))
        )
        table.add_column(no_wrap=True, min_width=min(widest, self.size.width // 2))
        table.add_column(overflow="ellipsis", no_wrap=True, ratio=1)
        for step, (what, note) in zip(shown, rows, strict=True):
            table.add_row(str(step.t), what, note)
        return table


def _row(step: PlanStep) -> tuple[Text, Text]:
    """The decision (marked when blocked or picked by a helper) and what followed it."""
    if step.blocked is not None:
        what = Text(f"✗ {printable(step.text)}", style="bold red")
        note = Text(f"blocked: {printable(step.blocked)}", style="red")
    else:
        what = Text(printable(step.text))
        note = Text(printable(step.perception), style="italic")
        if step.completed:
            note = Text.assemble(
                (printable(f"✓ {', '.join(sorted(step.completed))} "), "bold green"), note
            )
    if step.helped is not None:
        what.append(f" [{step.helped}]", style="yellow")
    return what, note
