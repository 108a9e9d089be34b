"""Event log lines: a text from an edited log is shown escaped, never acted on."""

from __future__ import annotations

from core.events import ActionExecuted, SubtaskAssigned
from core.terminal_text import first_unsafe
from heracles_tui.event_text import log_line


def test_a_line_with_terminal_escapes_is_shown_escaped() -> None:
    event = ActionExecuted(3, 0, 1, "go to \x1b[2Jthe \u202etable", "ok", frozenset({"pi1"}))
    line = log_line(event)
    assert first_unsafe(line.plain) is None
    assert "go to \\x1b[2Jthe \\u202etable" in line.plain


def test_an_ordinary_line_keeps_its_style() -> None:
    event = SubtaskAssigned(0, "pi1", "Deliver the apple", frozenset(), ("pi1",), "0", 1)
    line = log_line(event)
    assert line.plain.endswith("sub-task pi1: Deliver the apple (unsafe: none)")
    assert line.spans
