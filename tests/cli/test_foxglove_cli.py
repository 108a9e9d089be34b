"""``--foxglove [HOST:]PORT`` and ``--mcap FILE`` on ``heracles run`` and ``replay``: bad
values refused before anything loads, the live run recorded as it goes, and a replay that
draws several views from one rebuild of the world (the stand-in world, in milliseconds)."""

from __future__ import annotations

import json
import socket
import subprocess
import sys
from collections import Counter
from contextlib import AbstractContextManager
from pathlib import Path

import pytest
from mcap.reader import make_reader
from typer.testing import CliRunner

from core.errors import UserError
from core.events import ActionBlocked, ActionExecuted
from core.foxglove.publisher import MISSION_TOPICS, WORLD_TOPICS
from core.operation.timeline import read_timeline
from core.operation.worlds import OpenWorld
from core.scenario.model import Scenario
from core.simulation.snapshot import WorldPicture
from heracles_tui.cli import app
from heracles_tui.cli.session_views import session_pictures
from tests.foxglove.standin import stand_in_world
from tests.foxglove.ws_client import released
from tests.planner.scripted import ScriptedBackend
from tests.tui.console import APPLE, APPLE_TASK, TORN, session


def _invoke(*args: str) -> tuple[int, str, BaseException | None]:
    result = CliRunner().invoke(app, list(args))
    return result.exit_code, result.output, result.exception


@pytest.fixture
def never_loaded(monkeypatch: pytest.MonkeyPatch) -> None:
    """Fail the test if a command gets as far as choosing its model."""

    def chosen(*_: object, **__: object) -> None:
        raise AssertionError("the model was chosen before the options were checked")

    monkeypatch.setattr("core.llm.choice.backend_for", chosen)


@pytest.mark.parametrize(
    ("given", "message"),
    [
        ("abc", "--foxglove abc: give a port, or HOST:PORT, such as 8765"),
        (":8765", "--foxglove :8765: give a port, or HOST:PORT"),
        ("0.0.0.0:", "--foxglove 0.0.0.0:: give a port, or HOST:PORT"),
        ("99999", "--foxglove 99999: a port is a number from 1 to 65535"),
        ("no-such-host.invalid:8765", "--foxglove no-such-host.invalid:8765: no such host ("),
        ("[::1]:8765", "--foxglove [::1]:8765: the server listens on IPv4 addresses only"),
        ("192.0.2.1:8765", "--foxglove 192.0.2.1:8765: cannot listen there ("),
        ("{taken}", "--foxglove {taken}: another program is already listening on 127.0.0.1:"),
    ],
)
@pytest.mark.parametrize("command", ["run", "replay"])
def test_a_bad_foxglove_address_is_refused_before_anything_loads(
    never_loaded: None, example_1_log: Path, command: str, given: str, message: str
) -> None:
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = str(taken.getsockname()[1])
        first = (
            ["run", "kitchen", "--headless"] if command == "run" else ["replay", str(example_1_log)]
        )
        _, _, error = _invoke(*first, "--foxglove", given.format(taken=port))
    assert isinstance(error, UserError), error
    assert message.format(taken=port) in str(error)


def test_a_live_view_beyond_loopback_is_warned_of_and_a_recording_needs_a_folder(
    never_loaded: None, tmp_path: Path
) -> None:
    _, output, error = _invoke("run", "kitchen", "--headless", "--foxglove", "0.0.0.0:0")
    assert isinstance(error, AssertionError)  # it went on to choose the model
    assert "heracles: warning: the live view listens on 0.0.0.0, beyond this machine" in output
    missing = tmp_path / "missing" / "run.mcap"
    _, _, error = _invoke("run", "kitchen", "--headless", "--mcap", str(missing))
    assert isinstance(error, UserError) and "missing does not exist; create it first" in str(error)


def _channels(path: Path) -> tuple[dict[str, str], Counter[str], list[int]]:
    """A recording's channels (topic to schema name), its messages a topic, their times."""
    with path.open("rb") as stream:
        read = list(make_reader(stream).iter_messages())
    topics = {channel.topic: schema.name if schema else "" for schema, channel, _ in read}
    return topics, Counter(c.topic for _, c, _ in read), [m.log_time for _, _, m in read]


def test_a_live_run_records_what_a_replay_of_its_log_records(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    """The run's recording, made as it goes, holds the channels and as many messages on each
    as the recording ``replay --mcap`` makes of its log; its messages come in time order;
    the live server it served on let go of its port when the run ended."""
    script = {APPLE_TASK: TORN + APPLE[1:]}
    (tmp_path / "calibration").mkdir()
    calibration = session(tmp_path / "calibration", script).config.calibration
    assert calibration is not None
    monkeypatch.setattr("core.llm.choice.backend_for", lambda *_, **__: ScriptedBackend(script))
    monkeypatch.setattr("core.operation.worlds.world_opener", lambda _kind: stand_in_world)
    log, live, replayed = tmp_path / "run.jsonl", tmp_path / "live.mcap", tmp_path / "replay.mcap"
    code, output, error = _invoke(
        "run", "kitchen", "--mission", "apple_to_A", "--headless", "--world", "symbolic",
        "--help-policy", "oracle", "--calibration", str(calibration), "--log", str(log),
        "--mcap", str(live), "--foxglove", "127.0.0.1:0",
    )  # fmt: skip
    assert code == 0, (output, error)
    (url,) = [line.split()[2] for line in output.splitlines() if line.startswith("Live view:")]
    port = int(url.rsplit(":", 1)[1])
    assert released(port)
    monkeypatch.setattr(
        "heracles_tui.cli.session_views.session_pictures",
        lambda timeline: session_pictures(timeline, stand_in_world),
    )
    code, output, error = _invoke("replay", str(log), "--mcap", str(replayed))
    assert code == 0, (output, error)
    live_topics, live_counts, times = _channels(live)
    replay_topics, replay_counts, _ = _channels(replayed)
    assert live_topics == replay_topics
    # Every channel but Sigma_unc's, since no sub-task left the mission.
    assert set(live_topics) == set(WORLD_TOPICS) | set(MISSION_TOPICS) - {"/mission/unc"}
    assert live_counts == replay_counts and live_counts["/mission/help"] == 2
    assert times == sorted(times)
    with live.open("rb") as stream:
        (metadata,) = list(make_reader(stream).iter_metadata())
    assert metadata.name == "session" and metadata.metadata["log"] == "run.jsonl"
    assert json.loads(log.read_text().splitlines()[0])["help"] == "oracle"


def test_a_snapshot_and_a_recording_come_from_one_rebuild(
    monkeypatch: pytest.MonkeyPatch, example_1_log: Path, tmp_path: Path
) -> None:
    opened: list[Scenario] = []

    def counted(scenario: Scenario) -> AbstractContextManager[OpenWorld]:
        opened.append(scenario)
        return stand_in_world(scenario)

    monkeypatch.setattr(
        "heracles_tui.cli.session_views.session_pictures",
        lambda timeline: session_pictures(timeline, counted),
    )
    drawn: list[WorldPicture] = []
    monkeypatch.setattr(
        "core.simulation.snapshot.draw_png", lambda found, _out, _title: drawn.append(found)
    )
    picture, recording = tmp_path / "step.png", tmp_path / "run.mcap"
    code, output, error = _invoke(
        "replay", str(example_1_log), "--snapshot", str(picture), "--step", "3",
        "--mcap", str(recording),
    )  # fmt: skip
    assert code == 0, (output, error)
    assert len(opened) == 1
    assert f"wrote {picture}: the world after step 3" in output
    assert [p.scans for p in drawn] == [3]  # the stand-in scans once a step
    events = read_timeline(example_1_log).events
    steps = sum(isinstance(e, ActionExecuted | ActionBlocked) for e in events)
    assert _channels(recording)[1]["/scene"] == steps + 1


def test_a_run_without_a_view_never_imports_the_sdk_or_the_views_builders() -> None:
    """A plain ``heracles run`` goes through the same checks with nothing asked: they must
    not cost it the SDK and the scene builders (seconds of imports)."""
    code = (
        "import sys\n"
        "from heracles_tui.cli.live_view import view_request\n"
        "assert not view_request(None, None)\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] == 'foxglove'"
        " or m.startswith('core.foxglove.')))\n"
    )
    found = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    assert found.strip() == "['core.foxglove.request']"
