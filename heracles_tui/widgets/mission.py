"""The mission panel: the LTL-NL formula, each predicate's text, alpha, model, threshold,
and the session log's path (``l`` copies it)."""

from __future__ import annotations

from dataclasses import dataclass

from rich.console import RenderableType
from rich.table import Table
from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget

from core.operation.digits import threshold_text
from core.terminal_text import printable


@dataclass(frozen=True, slots=True)
class MissionInfo:
    """What the run plans for and with."""

    formula: str
    predicates: tuple[tuple[str, str], ...]
    """Each predicate's name and natural-language text."""
    planner: str
    alpha: float
    model: str
    threshold: float | None = None
    """1 - q_bar once calibrated; None before, or when the run forms no prediction sets."""
    calibrated: bool = False
    calibrating: str = ""
    """What the threshold waits for while not calibrated: reading a calibration (which one,
    shipped or not) or calibrating; empty before either began."""
    padded: bool = False
    """Whether sub-tasks run out their T steps (the paper's) or end at their goal."""
    log: str = ""
    """The session log's path (written, or replayed)."""


class MissionPanel(Widget):
    """The mission, as given: formula, predicates and the conformal settings, each wrapped
    under its own text; only the log's path is cut, at its start."""

    info: reactive[MissionInfo | None] = reactive(None, layout=True)
    """The mission to show."""

    def render(self) -> RenderableType:
        info = self.info
        if info is None:
            return ""
        table = Table.grid(padding=(0, 1), expand=True)
        table.add_column(style="bold cyan", no_wrap=True)
        table.add_column(ratio=1)
        table.add_row("φ", Text(printable(info.formula), style="bold"))
        for name, text in info.predicates:
            table.add_row(Text(printable(name)), Text(printable(text)))
        if not info.calibrated:
            threshold = f"{info.calibrating or 'not calibrated yet'} ..."
        elif info.threshold is None:
            threshold = "none (no prediction sets)"
        else:
            threshold = threshold_text(info.threshold)
        settings = Text.assemble(f"{info.alpha:g}", ("   threshold 1-q̄ ", "dim"), threshold)
        table.add_row("alpha", settings)
        ending = "padded to T" if info.padded else "ends at goal"
        planner = Text.assemble(
            printable(info.model), ("   planner ", "dim"), info.planner, f" ({ending})"
        )
        table.add_row("LLM", planner)
        if info.log:
            room = max(8, self.size.width - len("alpha "))
            log = printable(info.log)
            shown = log if len(log) <= room else "…" + log[-(room - 1) :]
            table.add_row("log", Text(shown, no_wrap=True, overflow="crop"))
        return table
