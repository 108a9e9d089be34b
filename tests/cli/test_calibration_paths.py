"""A new scenario's first run: the console calibrates as ``heracles calibrate`` does, and
says so from the start.

Both front ends are driven from their command lines, with a fixed fake scorer, on a copy of
the kitchen under a name no shipped or cached calibration has.
"""

from __future__ import annotations

import threading
from pathlib import Path

import pytest
from textual.message import Message
from typer.testing import CliRunner

from core.calibration import CalibrationFile
from core.calibration_cache import calibration_for
from core.grounding import ground
from core.llm.backend import ScoringBackend, ScoringSession
from core.operation.driver import Audience, MissionSession, prepared_calibration
from core.operation.gate import DecisionGate
from core.scenario.loader import load
from core.session import RunConfig, calibration_request, prompt_builder
from heracles_tui.app import operator_app
from heracles_tui.cli import app
from heracles_tui.messages import StageChanged
from heracles_tui.mission_run import posting
from heracles_tui.widgets.status import Phase
from tests.llm.deterministic import DeterministicTestBackend
from tests.tui.console import until

KITCHEN = Path(__file__).parents[2] / "scenarios" / "kitchen.yaml"
M = 3


@pytest.fixture
def own_scenario(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """The kitchen renamed, so that it is a scenario of one's own; an empty cache."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    text = KITCHEN.read_text(encoding="utf-8").replace("name: kitchen\n", "name: my_room\n", 1)
    path = tmp_path / "my_room.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def _console_session(
    scenario: Path, log: Path, scorer: ScoringBackend, monkeypatch: pytest.MonkeyPatch
) -> MissionSession:
    """The session ``heracles run SCENARIO`` hands the console (caught instead of run)."""
    caught: list[MissionSession] = []

    def catch(session: MissionSession, **_: object) -> None:
        caught.append(session)
        raise SystemExit(0)

    monkeypatch.setattr("core.llm.choice.backend_for", lambda *_, **__: scorer)
    monkeypatch.setattr("heracles_tui.cli.run.require_terminal", lambda: None)
    monkeypatch.setattr("heracles_tui.cli.run.operate", catch)
    args = ["run", str(scenario), "--m", str(M), "--help-policy", "oracle", "--log", str(log)]
    result = CliRunner().invoke(app, args)
    assert caught, result.output
    return caught[0]


def test_the_console_and_heracles_calibrate_build_the_same_calibration(
    own_scenario: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    scorer = DeterministicTestBackend()
    monkeypatch.setattr("core.llm.choice.backend_for", lambda *_, **__: scorer)
    out = tmp_path / "calibrated.json"
    made = CliRunner().invoke(app, ["calibrate", str(own_scenario), "--out", str(out), "--m", "3"])
    assert made.exit_code == 0, made.output
    by_command = CalibrationFile.read(out)

    session = _console_session(own_scenario, tmp_path / "run.jsonl", scorer, monkeypatch)
    posted: list[Message] = []
    config = session.config
    summary = prepared_calibration(
        session,
        ground(config.scenario, config.mission),
        Audience([posting(posted.append)], DecisionGate()),
    )
    assert summary is not None and summary.file is not None
    by_console = summary.file
    assert by_console.provenance == by_command.provenance
    assert (by_console.distribution, by_console.seed) == (by_command.distribution, 0)
    assert by_console.missions == by_command.missions
    assert by_console.scores == by_command.scores
    assert by_console.calibration == by_command.calibration
    counts = [(m.done, m.total) for m in posted if isinstance(m, StageChanged)]
    assert counts == [(k, M) for k in range(M + 1)]


class _Watched(DeterministicTestBackend):
    """The fake scorer, noting how many progress reports came before each scoring."""

    def __init__(self, reports: list[tuple[int, int]]) -> None:
        super().__init__()
        self.reports = reports
        self.seen_before_scoring: list[int] = []

    def open_session(self, prompt: str, *, cached: bool = True) -> ScoringSession:
        self.seen_before_scoring.append(len(self.reports))
        return super().open_session(prompt, cached=cached)


def test_progress_is_reported_before_the_first_mission_is_scored(own_scenario: Path) -> None:
    scenario = load(own_scenario)
    config = RunConfig(scenario=scenario, mission=scenario.missions[0], calibration_m=M)
    reports: list[tuple[int, int]] = []
    scorer = _Watched(reports)
    builder = prompt_builder(config, scorer)
    calibration_for(
        calibration_request(config, scorer, builder.digest),
        scorer,
        builder,
        progress=lambda done, total: reports.append((done, total)),
    )
    assert scorer.seen_before_scoring[0] == 1 and reports[0] == (0, M)
    assert reports == [(k, M) for k in range(M + 1)]


class _Held(DeterministicTestBackend):
    """The fake scorer, holding its first scoring until the test lets it go."""

    def __init__(self) -> None:
        super().__init__()
        self.scoring = threading.Event()
        self.go_on = threading.Event()

    def open_session(self, prompt: str, *, cached: bool = True) -> ScoringSession:
        self.scoring.set()
        if not self.go_on.wait(20):
            raise AssertionError("the test never let the scoring go on")
        return super().open_session(prompt, cached=cached)


@pytest.mark.anyio
async def test_the_console_counts_and_its_clock_ticks_while_the_first_mission_scores(
    own_scenario: Path, tmp_path: Path
) -> None:
    scenario = load(own_scenario)
    config = RunConfig(
        scenario=scenario, mission=scenario.missions[0], calibration_m=M, padded=False
    )
    scorer = _Held()
    now = [0.0]
    console = operator_app(MissionSession(config, scorer, tmp_path / "run.jsonl"), lambda: now[0])
    async with console.run_test(size=(100, 30)) as pilot:
        await until(pilot, scorer.scoring.is_set)
        await until(pilot, lambda: console.status.total == M)
        assert console.status.done == 0 and "elapsed 00:00" in console.status.timings
        now[0] = 7.0
        await until(pilot, lambda: "elapsed 00:07" in console.status.timings, seconds=3)
        assert console.status.phase is Phase.LOADING and console.status.done == 0
        scorer.go_on.set()
        await until(pilot, lambda: console.info is not None and console.info.calibrated)
