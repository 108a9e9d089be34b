"""The key bindings, explained: ``?`` opens this list, any of ``?``, Escape or Enter closes it."""

from __future__ import annotations

from typing import ClassVar

from rich.table import Table
from textual.app import ComposeResult
from textual.binding import Binding, BindingType
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.widgets import Static

MAIN_KEYS = (
    ("space, s", "step: let one decision through, then pause"),
    ("a", "auto-run until the robot next asks for help"),
    ("p", "pause before the next decision"),
    ("q", "quit (asks first while a mission runs)"),
    ("?", "show this list (Escape closes it)"),
)
HELP_KEYS = (
    ("1-9", "pick the decision with that number"),
    ("↑ ↓ Enter", "pick the highlighted decision"),
    ("h", "halt: the sub-task goes to Σ_unc, the planner proposes another"),
)


def _table(keys: tuple[tuple[str, str], ...]) -> Table:
    table = Table.grid(padding=(0, 2))
    table.add_column(style="bold cyan", no_wrap=True, min_width=9)
    table.add_column()
    for key, meaning in keys:
        table.add_row(key, meaning)
    return table


class KeysScreen(ModalScreen[None]):
    """What each key does, on the main screen and in a help request."""

    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("question_mark,escape,enter", "close", "close"),
    ]

    def compose(self) -> ComposeResult:
        with Vertical(id="keys-dialog") as dialog:
            dialog.border_title = "Keys"
            yield Static(_table(MAIN_KEYS))
            yield Static("\nWhen the robot asks for help:", classes="keys-heading")
            yield Static(_table(HELP_KEYS))

    def action_close(self) -> None:
        """Back to the mission."""
        self.dismiss(None)
