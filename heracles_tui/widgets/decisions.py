"""The prediction-set panel: every decision's score, sorted, C marked, the threshold drawn."""

from __future__ import annotations

from rich.console import RenderableType
from rich.table import Table
from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget

from core.operation.digits import agreeing_decimals
from core.operation.run_view import Decisions
from core.terminal_text import printable

BAR = 10
SHORT_BAR = 6
WIDE = 44
"""Panels at least this wide draw the full-length bars."""


def score_bar(score: float, width: int = BAR) -> str:
    """A bar of ``width`` cells, filled in proportion to ``score`` in [0, 1]."""
    filled = round(max(0.0, min(1.0, score)) * width)
    return "█" * filled + "░" * (width - filled)


class DecisionsPanel(Widget):
    """The current step's decisions, best first, cut to the panel's height.

    The marks, scores and bars keep their width; a decision's text is what gets cut (with an
    ellipsis) on a narrow screen, and the bars shorten below :data:`WIDE` cells.
    """

    decisions: reactive[Decisions | None] = reactive(None)
    """The step's scores and set; None before the first scoring."""
    titles: reactive[tuple[str, ...]] = reactive((), init=False)
    """The pane's titles, longest first: it shows the longest that fits its width, chosen
    again whenever the pane's own width changes (not only the terminal's)."""

    def watch_titles(self) -> None:
        self._fit_title()

    def on_resize(self) -> None:
        self._fit_title()

    def _fit_title(self) -> None:
        if not self.titles:
            return
        width = self.size.width
        self.border_title = next(
            (t for t in self.titles if len(t) + 4 <= width or not width), self.titles[-1]
        )

    def render(self) -> RenderableType:
        decisions = self.decisions
        if decisions is None:
            return Text("This step is not scored yet.", style="dim")
        members = decisions.members or ()
        bar = BAR if self.size.width >= WIDE else SHORT_BAR
        ranked = decisions.ranked()
        room = max(2, self.size.height)
        line_at = None if decisions.members is None else decisions.threshold
        places = agreeing_decimals(line_at, decisions.scores, members)
        table = Table.grid(padding=(0, 1), expand=True)
        table.add_column(no_wrap=True, width=2)
        table.add_column(justify="right", no_wrap=True, width=places + 2)
        table.add_column(no_wrap=True, width=bar)
        table.add_column(no_wrap=True, overflow="ellipsis", ratio=1)
        shown = 0
        for position, index in enumerate(ranked):
            score = decisions.scores[index]
            if line_at is not None and score < line_at:
                table.add_row(
                    "",
                    Text(f"{line_at:.{places}f}", style="yellow"),
                    Text("─" * bar, style="yellow"),
                    Text("threshold 1-q̄", style="yellow"),
                )
                line_at = None
                shown += 1
            if shown >= room - 1 and position < len(ranked) - 1:
                rest = len(ranked) - position
                table.add_row("", "", "", Text(f"… {rest} more, lower", style="dim"))
                break
            top = position == 0
            marked = index in members
            style = "bold reverse" if top else ("bold" if marked else "dim")
            table.add_row(
                Text(("▶" if top else " ") + ("●" if marked else " "), style="green"),
                Text(f"{score:.{places}f}", style=style),
                Text(score_bar(score, bar), style="green" if marked else "dim"),
                Text(printable(decisions.options[index]), style=style),
            )
            shown += 1
        return table
