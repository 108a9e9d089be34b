"""The one summary the console and the headless run print when a run ends, and its exit status."""

from __future__ import annotations

from pathlib import Path

import pytest
import typer

from core.events import MissionEnded
from core.operation.summary import RunSummary
from heracles_tui.cli.run import summarise


def _said(summary: RunSummary, capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    with pytest.raises(typer.Exit) as ended:
        summarise(summary)
    return ended.value.exit_code, capsys.readouterr().out


def test_an_accomplished_mission_exits_0_and_a_timed_run_says_how_long(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "run.jsonl"
    end = MissionEnded(t=4, success=True, reason="", steps=4, help_requests=1)
    assert _said(RunSummary(log, end, 4, 2.5), capsys) == (
        0,
        f"Mission accomplished: the DFA accepted. 4 steps, 1 help request, 2.5 s.\n"
        f"Session log: {log}\n",
    )
    why = "Sigma_unc holds every sub-task."
    failed = MissionEnded(t=1, success=False, reason=why, steps=1, help_requests=0)
    code, out = _said(RunSummary(log, failed, 1), capsys)
    assert code == 1
    assert out.startswith("Mission failed: Σ_unc holds every sub-task. 1 step, 0 help requests.\n")


def test_a_run_stopped_before_its_end_names_the_log_that_resumes_it_or_says_there_is_none(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "run.jsonl"
    assert _said(RunSummary(log, None, 0), capsys) == (
        1,
        "Quit before the mission started; no session log was written.\n",
    )
    log.write_text("{}\n")
    code, out = _said(RunSummary(log, None, 2, 9.0), capsys)
    assert code == 1
    assert out == (
        f"Mission not finished: quit after 2 steps.\n"
        f"Session log: {log} (heracles run --resume {log} continues it)\n"
    )


def test_the_headless_run_warns_of_sub_tasks_outside_its_calibration(tmp_path: Path) -> None:
    from core.operation.stages import Prepared
    from heracles_tui.cli.run import HeadlessPrinter
    from tests.tui.console import session

    printer = HeadlessPrinter(session(tmp_path, {}, "open_fridge_before_pen"))
    warned = printer.stage_text(Prepared("m", 0.9, 0.1, uncovered="pi1 is outside."))
    assert warned == "heracles: warning: pi1 is outside."
    assert printer.stage_text(Prepared("m", 0.9, 0.1)) == ""
