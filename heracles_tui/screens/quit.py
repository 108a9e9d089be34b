"""Quitting while a mission runs: asks first, dismissed with True to quit."""

from __future__ import annotations

from typing import ClassVar

from textual.app import ComposeResult
from textual.binding import Binding, BindingType
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.widgets import Static


class QuitScreen(ModalScreen[bool]):
    """Asks whether to quit a running mission: y quits, n or Escape goes back."""

    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("y", "answer(True)", "quit"),
        Binding("n,escape", "answer(False)", "keep running"),
    ]

    def compose(self) -> ComposeResult:
        with Vertical(id="quit-dialog") as dialog:
            dialog.border_title = "Quit?"
            yield Static(
                "The mission is still running. Quit now? The session log keeps every event "
                "so far.\n\ny: quit   n / Esc: keep running"
            )

    def action_answer(self, quit_now: bool) -> None:
        """Close the question with the operator's answer."""
        self.dismiss(quit_now)
