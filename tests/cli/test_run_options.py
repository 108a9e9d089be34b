"""Options of heracles run that are checked before anything runs, and how a run ends."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from core.errors import UserError
from heracles_tui.cli.run import log_named_on_exit, named_predicates


def test_pred_options_are_name_equals_text() -> None:
    assert named_predicates(["a=Open the fridge", " b = x=y "]) == {
        "a": "Open the fridge",
        "b": "x=y",
    }
    for bad in ("a", "=text", "a= "):
        with pytest.raises(UserError, match="write NAME=TEXT"):
            named_predicates([bad])
    with pytest.raises(UserError, match="names a twice"):
        named_predicates(["a=x", "a=y"])


@pytest.mark.parametrize("stop", [KeyboardInterrupt, UserError])
def test_a_run_that_stops_early_names_its_log_for_resume(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], stop: type[BaseException]
) -> None:
    log = tmp_path / "run.jsonl"
    log.write_text("{}\n")
    with pytest.raises(stop), log_named_on_exit(log):
        raise stop("stopped") if stop is UserError else stop()
    assert (
        f"Session log: {log} (heracles run --resume {log} continues it)" in capsys.readouterr().err
    )


def test_a_run_that_stops_before_its_log_exists_names_none(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(KeyboardInterrupt), log_named_on_exit(tmp_path / "never.jsonl"):
        raise KeyboardInterrupt
    assert capsys.readouterr().err == ""


def test_the_console_refuses_to_draw_without_a_terminal(tmp_path: Path) -> None:
    script = (
        "import sys\n"
        "from heracles_tui.cli import main\n"
        f"sys.argv = ['heracles', 'run', 'kitchen', '--world', 'symbolic', '--log', "
        f"{str(tmp_path / 'x.jsonl')!r}]\n"
        "main()\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=120, check=False
    )
    assert done.returncode == 2, done.stderr
    assert "needs a terminal" in done.stderr and "--headless" in done.stderr
    assert "Traceback" not in done.stderr
