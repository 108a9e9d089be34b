"""The key bindings, explained: ``?`` opens this list, any of ``?``, ``q``, Escape or Enter
closes it (and nothing underneath moves meanwhile); on a small terminal it scrolls.

Each screen names its own keys (a live run and a replay have different ones), in its key
table (:mod:`heracles_tui.key_table`); this list is made from the tables.
"""

from __future__ import annotations

from typing import ClassVar

from rich.table import Table
from textual.app import ComposeResult
from textual.binding import BindingType
from textual.containers import VerticalScroll
from textual.screen import ModalScreen
from textual.widgets import Static

from heracles_tui.key_table import Key, KeyTable, bindings, key


def _table(keys: tuple[Key, ...]) -> Table:
    table = Table.grid(padding=(0, 2))
    table.add_column(style="bold cyan", no_wrap=True, min_width=9)
    table.add_column()
    for row in keys:
        table.add_row(row.names, row.meaning)
    return table


class KeysScreen(ModalScreen[None]):
    """What each key does, on the main screen and, if it asks any, in a help request."""

    KEYS: ClassVar[KeyTable] = (
        key(
            "question_mark,escape,enter,q",
            "close",
            "close this list",
            "close",
            names="? Esc Enter q",
        ),
    )
    BINDINGS: ClassVar[list[BindingType]] = bindings(KEYS)

    def __init__(self, keys: tuple[Key, ...], help_keys: tuple[Key, ...] = ()) -> None:
        super().__init__()
        self.keys = keys
        self.help_keys = help_keys

    def compose(self) -> ComposeResult:
        with VerticalScroll(id="keys-dialog") as dialog:
            dialog.border_title = "Keys"
            closing = "   ".join(f"{row.names}: {row.meaning}" for row in self.KEYS)
            dialog.border_subtitle = f"{closing}   ↑↓: scroll"
            yield Static(_table(self.keys))
            if self.help_keys:
                yield Static("\nWhen the robot asks for help:", classes="keys-heading")
                yield Static(_table(self.help_keys))

    def on_mount(self) -> None:
        self.query_one("#keys-dialog").focus()

    def action_close(self) -> None:
        """Back to the mission."""
        self.dismiss(None)
