"""Quitting while a mission runs: asks first, dismissed with True to quit."""

from __future__ import annotations

from typing import ClassVar

from textual.app import ComposeResult
from textual.binding import BindingType
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.widgets import Static

from heracles_tui.key_table import KeyTable, bindings, key


class QuitScreen(ModalScreen[bool]):
    """Asks whether to quit a running mission: y quits, n or Escape goes back."""

    KEYS: ClassVar[KeyTable] = (
        key("y", "answer(True)", "quit", "quit"),
        key("n,escape", "answer(False)", "keep running", "keep running", names="n / Esc"),
    )
    BINDINGS: ClassVar[list[BindingType]] = bindings(KEYS)

    def compose(self) -> ComposeResult:
        keys = "   ".join(f"{row.names}: {row.meaning}" for row in self.KEYS)
        with Vertical(id="quit-dialog") as dialog:
            dialog.border_title = "Quit?"
            yield Static(
                "The mission is still running. Quit now? The session log keeps every event "
                f"so far.\n\n{keys}"
            )

    def action_answer(self, quit_now: bool) -> None:
        """Close the question with the operator's answer."""
        self.dismiss(quit_now)
