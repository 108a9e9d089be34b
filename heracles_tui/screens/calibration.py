"""The calibration screen (``c``): the run's M, alpha, q_bar and threshold, its draw, which
file it came from and whose that file is, and the calibration missions' scores as a
histogram with the threshold marked.

What it says is computed in :mod:`core.calibration_summary`; this screen lays it out. It
opens over the run and over a help request alike (which waits underneath), and scrolls on a
small terminal.
"""

from __future__ import annotations

from typing import ClassVar

from rich.console import Group, RenderableType
from rich.table import Table
from rich.text import Text
from textual.app import ComposeResult
from textual.binding import BindingType
from textual.containers import VerticalScroll
from textual.screen import ModalScreen
from textual.widgets import Static

from core.calibration_summary import CalibrationSummary, bar_length, facts, histogram
from core.terminal_text import printable
from heracles_tui.key_table import KeyTable, bindings, key

BAR = 30
"""Cells of the longest bar: with the bin's range, its count and the threshold's mark it
fits an 80-column terminal's box."""


def summary_table(summary: CalibrationSummary) -> Table:
    """Each fact of the calibration on its row, the text wrapping under its own text."""
    table = Table.grid(padding=(0, 2))
    table.add_column(style="bold cyan", no_wrap=True)
    table.add_column(ratio=1)
    for label, text in facts(summary):
        table.add_row(label, Text(printable(text), overflow="fold"))
    return table


def score_histogram(summary: CalibrationSummary) -> RenderableType:
    """The missions' scores in bins, lowest first, each a bar and a count; bins under the
    threshold in yellow, the bin that holds it marked."""
    threshold = summary.calibration.threshold
    shown = histogram(summary.scores)
    most = max(b.count for b in shown.bins)
    rows = Table.grid(padding=(0, 1))
    rows.add_column(no_wrap=True)
    rows.add_column(no_wrap=True, min_width=BAR)
    rows.add_column(justify="right", no_wrap=True)
    rows.add_column(no_wrap=True)
    marked = shown.index(threshold)
    for at, item in enumerate(shown.bins):  # the threshold's end first: in sight at 80 x 24
        below = marked is not None and at < marked
        bar = Text("█" * bar_length(item.count, most, BAR), "yellow" if below else "green")
        mark = Text(f"◀ 1-q̄ {threshold:.4f}", "bold yellow") if at == marked else ""
        rows.add_row(shown.label(item), bar, str(item.count) if item.count else "", mark)
    m, covered = summary.calibration.m, summary.covered
    heading = Text.assemble(
        ("Each mission's score, the lowest its right decision got: ", "bold"),
        f"{covered} of {m} at or above the threshold, {m - covered} below",
    )
    return Group(heading, rows)


class CalibrationScreen(ModalScreen[None]):
    """The run's calibration, or what it still waits for."""

    KEYS: ClassVar[KeyTable] = (
        key("c,escape,q,enter", "close", "close this screen", "close", names="c Esc q Enter"),
    )
    BINDINGS: ClassVar[list[BindingType]] = bindings(KEYS)

    def __init__(self, summary: CalibrationSummary | None, waiting: str) -> None:
        super().__init__()
        self.summary = summary
        self.waiting = waiting
        """What to say instead while there is no calibration (yet, or in this run)."""

    def compose(self) -> ComposeResult:
        with VerticalScroll(id="calibration-dialog") as dialog:
            dialog.border_title = "Calibration"
            closing = "   ".join(f"{row.names}: {row.meaning}" for row in self.KEYS)
            dialog.border_subtitle = f"{closing}   ↑↓: scroll"
            if self.summary is None:
                yield Static(self.waiting, id="calibration-facts")
                return
            yield Static(summary_table(self.summary), id="calibration-facts")
            yield Static(score_histogram(self.summary), id="calibration-scores")

    def on_mount(self) -> None:
        self.query_one("#calibration-dialog").focus()

    def action_close(self) -> None:
        """Back to the mission (or the help request)."""
        self.dismiss(None)
