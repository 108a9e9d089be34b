"""The plan panel: decisions carried out so far, numbered, with perception feedback."""

from __future__ import annotations

from rich.console import RenderableType
from rich.table import Table
from rich.text import Text
from textual.app import ComposeResult
from textual.containers import VerticalScroll
from textual.reactive import reactive
from textual.widgets import Static

from core.operation.run_view import PlanStep
from core.terminal_text import printable


class PlanPanel(VerticalScroll):
    """The executed plan, newest at the bottom; it scrolls, and follows the newest step
    unless scrolled back."""

    plan: reactive[tuple[PlanStep, ...]] = reactive(())
    """The steps so far."""

    def compose(self) -> ComposeResult:
        yield Static(plan_table(self.plan, self.size.width), id="plan-steps")

    def watch_plan(self) -> None:
        if self.is_mounted:
            self._draw()

    def on_resize(self) -> None:
        self._draw()

    def _draw(self) -> None:
        following = self.scroll_y >= self.max_scroll_y
        self.query_one("#plan-steps", Static).update(plan_table(self.plan, self.size.width))
        if following:
            self.call_after_refresh(self.scroll_end, animate=False)


def plan_table(plan: tuple[PlanStep, ...], width: int) -> RenderableType:
    """Every step: its mission step number, the decision, what followed it."""
    if not plan:
        return Text("Nothing done yet.", style="dim")
    rows = [_row(step) for step in plan]
    widest = max(what.cell_len for what, _ in rows)
    table = Table.grid(padding=(0, 1), expand=True)
    table.add_column(justify="right", no_wrap=True, style="dim", min_width=len(str(plan[-1].t)))
    table.add_column(no_wrap=True, min_width=min(widest, width // 2))
    table.add_column(overflow="ellipsis", no_wrap=True, ratio=1)
    for step, (what, note) in zip(plan, rows, strict=True):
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
