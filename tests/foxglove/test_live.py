"""The live view: a run streamed to Foxglove's WebSocket server as it goes, and a recorded
session played to it, received by a WebSocket client in the test as the Foxglove app would
receive them (the stand-in world draws the world in milliseconds)."""

from __future__ import annotations

import json
import logging
import socket
import threading
from collections import Counter
from dataclasses import replace
from pathlib import Path

import pytest
from foxglove import Context
from mcap.reader import make_reader

from core.choices import HelpPolicy, WorldKind
from core.events import MissionEnded, PredictionSetFormed
from core.foxglove.live import RunObserver, play
from core.foxglove.publisher import MISSION_TOPICS, WORLD_TOPICS, SessionChannels, SessionPublisher
from core.foxglove.request import ViewRequest
from core.foxglove.server import SDK_LOGGERS
from core.foxglove.view import opened_view
from core.operation.driver import MissionSession, drive
from core.operation.stages import Happening, WorldOpening, WorldPictured
from core.operation.timeline import read_timeline
from core.session import automatic_helper
from heracles_tui.cli.live_view import play_live
from heracles_tui.cli.session_views import session_pictures
from tests.foxglove.standin import stand_in_world
from tests.foxglove.ws_client import FoxgloveClient, MessageData, released
from tests.tui.console import APPLE, APPLE_TASK, TORN, session

ADVERTISED = {**WORLD_TOPICS, **{t: f"heracles.{kind}" for t, kind in MISSION_TOPICS.items()}}
"""Every channel and the schema name a viewer is told it carries."""


def _run(folder: Path) -> MissionSession:
    """The kitchen's apple run in the stand-in world, torn at its first step between two
    decisions, so that the oracle is asked for help."""
    run = session(folder, {APPLE_TASK: TORN + APPLE[1:]})
    config = run.config
    helper = automatic_helper(HelpPolicy.ORACLE, config.scenario, config.mission, config.planner)
    return replace(run, open_world=stand_in_world, helper=helper)


def _subscribed(client: FoxgloveClient) -> dict[int, str]:
    """Read the server's greeting and its channels, subscribe to every one; the topic of
    each subscription."""
    info = client.receive()
    assert info["op"] == "serverInfo" and info["name"] == "heracles", info
    advertise = client.receive()
    assert advertise["op"] == "advertise", advertise
    channels = advertise["channels"]
    assert {c["topic"]: c["schemaName"] for c in channels} == ADVERTISED
    client.send(
        {
            "op": "subscribe",
            "subscriptions": [{"id": n, "channelId": c["id"]} for n, c in enumerate(channels)],
        }
    )
    return {n: c["topic"] for n, c in enumerate(channels)}


def _until_the_end(client: FoxgloveClient, topics: dict[int, str]) -> list[tuple[str, bytes]]:
    """Every message received, topic and payload, up to the mission's end."""
    received: list[tuple[str, bytes]] = []
    while not received or received[-1][0] != "/mission/end":
        message = client.receive()
        assert isinstance(message, MessageData), message
        received.append((topics[message.subscription], message.payload))
    return received


def test_a_viewer_of_the_live_run_gets_the_channels_the_world_and_the_prediction_sets(
    tmp_path: Path,
) -> None:
    run = _run(tmp_path)
    with opened_view(ViewRequest(live=("127.0.0.1", 0)), {}) as view:
        assert view.server is not None
        client = FoxgloveClient(view.server.port)
        try:
            assert (client.status, client.protocol) == (101, "foxglove.sdk.v1")
            topics = _subscribed(client)
            view.server.wait_for_viewer(len(topics))
            watched = replace(run, observers=(RunObserver(view),))
            assert run.helper is not None
            summary = drive(watched, run.helper, [])
            received = _until_the_end(client, topics)
        finally:
            client.close()
    assert summary.end is not None and summary.end.success
    seen = {topic for topic, _ in received}
    assert {"/scene", "/map", "/robot/pose", "/mission/help", "/mission/prediction_set"} <= seen
    logged = read_timeline(run.log).events
    formed = [e for e in logged if isinstance(e, PredictionSetFormed)]
    assert len([t for t, _ in received if t == "/mission/events"]) == len(logged)
    sets = [json.loads(p) for t, p in received if t == "/mission/prediction_set"]
    assert len(sets) == len(formed) > 0
    assert [s["threshold"] for s in sets] == [e.threshold for e in formed]
    assert len(sets[0]["members"]) == 2  # the torn first step


def test_the_server_stops_and_a_kept_recording_is_finished_when_the_block_raises(
    tmp_path: Path,
) -> None:
    out, dropped = tmp_path / "kept.mcap", tmp_path / "dropped.mcap"
    for keep, path in ((True, out), (False, dropped)):
        request = ViewRequest(live=("127.0.0.1", 0), mcap=path)
        with pytest.raises(KeyboardInterrupt), opened_view(request, {}, keep=keep) as view:
            assert view.server is not None
            port = view.server.port
            assert view.recording is not None
            view.recording.mission["/mission/end"].log({"step": 1}, log_time=1)
            raise KeyboardInterrupt
        assert released(port)
    with out.open("rb") as stream:
        (message,) = [m for _, _, m in make_reader(stream).iter_messages()]
    assert message.data == b'{"step": 1}'
    assert not dropped.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["kept.mcap"]


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port: int = probe.getsockname()[1]
        return port


def test_a_replay_plays_to_the_first_viewer_and_stops_when_it_leaves(
    example_1_log: Path,
) -> None:
    timeline = read_timeline(example_1_log)
    port = _free_port()
    player = threading.Thread(
        target=play_live,
        args=(timeline, session_pictures(timeline, stand_in_world), ("127.0.0.1", port), 500.0),
    )
    player.start()
    try:
        client = _connected(port)
        topics = _subscribed(client)
        received = _until_the_end(client, topics)
        client.close()
        player.join(timeout=5)
        assert not player.is_alive()
    finally:
        player.join(timeout=5)
    events = [p for t, p in received if t == "/mission/events"]
    assert len(events) == timeline.size
    assert [json.loads(p) for p in events] == [
        json.loads(json.dumps(e.to_record())) for e in timeline.events
    ]


def _connected(port: int) -> FoxgloveClient:
    """A client of the server about to listen on ``port``."""
    for _ in range(100):
        try:
            return FoxgloveClient(port)
        except ConnectionRefusedError:
            threading.Event().wait(0.02)
    raise AssertionError(f"nothing listened on port {port}")


def test_playback_waits_as_the_recording_spaces_its_events() -> None:
    logged: list[int] = []
    slept: list[float] = []

    class Publisher(SessionPublisher):
        def happening(self, happening: Happening, nanoseconds: int) -> None:
            logged.append(nanoseconds)

    now = [100.0]

    def sleep(seconds: float) -> None:
        slept.append(seconds)
        now[0] += seconds

    times = [7_000_000_000, 8_000_000_000, 8_000_000_000, 10_000_000_000]
    opening = WorldOpening(WorldKind.SYMBOLIC)
    publisher = Publisher(SessionChannels.on(Context()))
    play(((t, opening) for t in times), publisher, 2.0, clock=lambda: now[0], sleep=sleep)
    assert logged == times
    assert slept == [0.5, 1.0]


def test_a_viewer_who_comes_late_is_sent_the_last_world_and_state_but_no_old_events(
    tmp_path: Path,
) -> None:
    """The world is logged when it opens, long before the first step (the model loads in
    between): a viewer that connects after it still sees the scene and the map at once."""
    run = _run(tmp_path)
    config = run.config
    request = ViewRequest(live=("127.0.0.1", 0), mcap=tmp_path / "run.mcap")
    with opened_view(request, {}) as view:
        assert view.server is not None and run.helper is not None
        observer = RunObserver(view, clock=iter(range(1, 10_000)).__next__)
        with run.open_world(config.scenario) as opened:
            assert opened.picture is not None
            observer(WorldOpening(WorldKind.SYMBOLIC))
            observer(WorldPictured(opened.picture()))
        observer(MissionEnded(t=0, success=False, reason="stopped", steps=0, help_requests=0))
        client = FoxgloveClient(view.server.port)
        try:
            topics = _subscribed(client)
            view.server.wait_for_viewer(len(topics))
            received = {topics[m.subscription]: m for m in _messages(client, 6)}
        finally:
            client.close()
    world = {"/scene", "/tf", "/robot/pose", "/robot/path", "/map"}
    assert set(received) == world | {"/mission/end"}  # the event stream is not repeated
    assert {received[topic].log_time for topic in world} == {2}
    assert json.loads(received["/mission/end"].payload)["reason"] == "stopped"
    with request.mcap.open("rb") as stream:  # the recording holds each message once
        recorded = Counter(c.topic for _, c, _ in make_reader(stream).iter_messages())
    assert recorded == dict.fromkeys([*received, "/mission/events"], 1)


def _messages(client: FoxgloveClient, count: int) -> list[MessageData]:
    """The next ``count`` message-data frames."""
    found = [client.receive() for _ in range(count)]
    assert all(isinstance(m, MessageData) for m in found), found
    return [m for m in found if isinstance(m, MessageData)]


def test_a_client_speaking_only_the_old_subprotocol_is_refused_and_nothing_is_logged(
    caplog: pytest.LogCaptureFixture,
) -> None:
    """SDK 0.30 speaks ``foxglove.sdk.v1`` only; it logs the refusal as an error, which
    would draw over the console, so nothing of the SDK's log reaches Python's handlers."""
    caplog.set_level(logging.DEBUG)
    with opened_view(ViewRequest(live=("127.0.0.1", 0)), {}) as view:
        assert view.server is not None
        client = FoxgloveClient(view.server.port, ("foxglove.websocket.v1",))
        assert (client.status, client.protocol) == (400, None)
        client.close()
        threading.Event().wait(0.2)  # the SDK logs from its own thread
    assert [r for r in caplog.records if r.name.startswith(SDK_LOGGERS)] == []
