"""What ``heracles`` prints when it stops: one message, and nothing that acts on a terminal."""

from __future__ import annotations

import pytest

from core.errors import UserError
from heracles_tui import cli


def _fail_with(error: Exception) -> None:
    raise error


@pytest.mark.parametrize(
    ("error", "status"),
    [(UserError("bad \x1b[2J input\n    F \x1b\n    ^"), 2), (ValueError("lone \ud800 half"), 70)],
)
def test_messages_are_printed_escaped(
    error: Exception,
    status: int,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.setattr(cli, "app", lambda: _fail_with(error))
    with pytest.raises(SystemExit) as stopped:
        cli.main()
    assert stopped.value.code == status
    printed = capsys.readouterr().err
    assert all(char.isprintable() for char in printed.replace("\n", ""))
    assert "\\x1b" in printed or "\\ud800" in printed
