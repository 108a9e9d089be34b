"""The event log pane: one line per event, re-wrapped to the pane's width on a resize.

Textual's :class:`RichLog` wraps a line once, when it is written; this one keeps the lines
it was given and writes them again when its width changes. :meth:`EventLog.show` replaces
the whole log (a replay moving backwards), appending only what is new when it can.
"""

from __future__ import annotations

from collections.abc import Sequence

from rich.text import Text
from textual.events import Resize
from textual.widgets import RichLog

MAX_LINES = 2000


class EventLog(RichLog):
    """A wrapped, scrolling log of event lines, newest at the bottom."""

    def __init__(self, *, id: str | None = None, classes: str | None = None) -> None:
        super().__init__(id=id, classes=classes, wrap=True, min_width=20, max_lines=MAX_LINES)
        self.texts: list[Text] = []
        """The lines shown, as given (at most :data:`MAX_LINES`, the newest)."""
        self._wrapped_at: int | None = None

    def add(self, line: Text) -> None:
        """Append one line."""
        self.texts = [*self.texts[-(MAX_LINES - 1) :], line]
        self.write(line)

    def show(self, lines: Sequence[Text]) -> None:
        """Show exactly ``lines`` (the newest :data:`MAX_LINES` of them)."""
        lines = list(lines[-MAX_LINES:])
        known = len(self.texts)
        if known <= len(lines) and lines[:known] == self.texts:
            for line in lines[known:]:
                self.add(line)
            return
        self.texts = lines
        self._rewrite()

    def on_resize(self, event: Resize) -> None:
        width = event.size.width
        if width != self._wrapped_at and self.texts:
            # After RichLog's own handler, which learns the size. Lines written while the
            # pane was hidden (a small terminal shows it on v) were wrapped at min_width.
            self.call_after_refresh(self._rewrite)
        self._wrapped_at = width

    def _rewrite(self) -> None:
        self.clear()
        for line in self.texts:
            self.write(line)
