"""Options of heracles run that are checked before anything runs, and how a run ends."""

from __future__ import annotations

import io
import subprocess
import sys
from pathlib import Path

import pytest

from core.errors import UserError
from core.events import HelpReason
from core.help import HelpRequest
from core.scenario.loader import load
from core.world.decisions import by_text, decisions
from core.world.symbolic import Applied, apply, initial_state
from heracles_tui.cli.run import TerminalOperator, log_named_on_exit, named_predicates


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


def _request(halt_ends_mission: bool) -> HelpRequest:
    kitchen = load("kitchen")
    options = decisions(kitchen)
    texts = tuple(d.text for d in options)
    state = initial_state(kitchen)
    for text in ("go to the table", "pick up the apple", "go to location A"):
        outcome = apply(kitchen, state, by_text(kitchen, text))
        assert isinstance(outcome, Applied)
        state = outcome.state
    members = (texts.index("put down"), texts.index("pick up Coke can 2"))
    return HelpRequest(
        subtask="pi1",
        subtask_text="Deliver Coke can 1 to location B",
        unsafe=frozenset({"pi4"}),
        k=3,
        options=texts,
        probabilities=tuple(0.45 if i in members else 0.1 / 15 for i in range(len(texts))),
        members=members,
        reason=HelpReason.AMBIGUOUS,
        state=state,
        remaining_steps=4,
        completed=False,
        halt_ends_mission=halt_ends_mission,
    )


def test_the_terminal_prompt_marks_doubtful_decisions_and_confirms_a_final_halt(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    kitchen = load("kitchen")
    operator = TerminalOperator(kitchen, kitchen.mission("a_can_then_the_apple"))
    monkeypatch.setattr(sys, "stdin", io.StringIO("h\nn\n2\n"))
    answer = operator.answer(_request(halt_ends_mission=True))
    shown = capsys.readouterr().out
    assert "1. put down (the apple)  0.450  ! completes pi4, which Σ_unsafe forbids now" in shown
    assert "2. pick up Coke can 2  0.450  ! The apple is already in the gripper" in shown
    assert "Halting ends the mission: no other sub-task is left. Halt? [y/N]" in shown
    assert answer.decision == _request(True).members[1]
    monkeypatch.setattr(sys, "stdin", io.StringIO("h\n"))
    assert operator.answer(_request(halt_ends_mission=False)).halted
