"""A session log converted to MCAP and read back with the mcap library's reader, as Foxglove
or any other MCAP tool would read it."""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader

from core.errors import UserError
from core.events import (
    ActionBlocked,
    ActionExecuted,
    HelpAnswered,
    HelpRequested,
    PredictionSetFormed,
    SubtaskAssigned,
    UncChanged,
)
from core.foxglove.publisher import MISSION_TOPICS, WORLD_TOPICS
from core.foxglove.recording import TICK, start_time, write_mcap
from core.foxglove.scene import MAP_RGBA, OCCUPANCY_VALUES
from core.operation.timeline import Timeline, read_timeline
from core.world.decisions import Decision
from core.world.outcome import Blocked, Outcome
from heracles_tui.cli.session_views import session_pictures, write_recording
from tests.foxglove.standin import Counting, map_after, opener, stand_in_world
from tests.foxglove.wire import fields

GRID_DATA = 9
"""The field number of ``data`` in foxglove.Grid."""


@pytest.fixture(scope="module")
def timeline(example_1_log: Path) -> Timeline:
    return read_timeline(example_1_log)


@pytest.fixture(scope="module")
def recording(timeline: Timeline, tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("mcap") / "example_1.mcap"
    write_recording(timeline, out, session_pictures(timeline, stand_in_world))
    return out


def _messages(path: Path) -> list[tuple[str, str, int, bytes]]:
    """Every message of the file in log order: topic, schema name, log time, data."""
    with path.open("rb") as stream:
        return [
            (channel.topic, schema.name if schema else "", message.log_time, message.data)
            for schema, channel, message in make_reader(stream).iter_messages(log_time_order=True)
        ]


def test_every_channel_is_there_with_its_schema(recording: Path) -> None:
    with recording.open("rb") as stream:
        summary = make_reader(stream).get_summary()
    assert summary is not None
    channels = {c.topic: c for c in summary.channels.values()}
    assert set(channels) == set(WORLD_TOPICS) | set(MISSION_TOPICS)
    for topic, schema in WORLD_TOPICS.items():
        assert summary.schemas[channels[topic].schema_id].name == schema
        assert summary.schemas[channels[topic].schema_id].encoding == "protobuf"
    for topic, kind in MISSION_TOPICS.items():
        declared = summary.schemas[channels[topic].schema_id]
        assert channels[topic].message_encoding == "json"
        assert declared.encoding == "jsonschema"
        assert json.loads(declared.data)["title"] == f"heracles.{kind}"


def test_message_counts_match_the_logs_events(recording: Path, timeline: Timeline) -> None:
    events = timeline.events
    kinds = Counter(type(e) for e in events)
    steps = kinds[ActionExecuted] + kinds[ActionBlocked]
    counts = Counter(topic for topic, *_ in _messages(recording))
    assert steps > 4 and kinds[HelpRequested] > 0
    assert counts["/mission/events"] == len(events)
    assert counts["/mission/subtask"] == kinds[SubtaskAssigned]
    assert counts["/mission/unc"] == kinds[UncChanged]
    assert counts["/mission/prediction_set"] == kinds[PredictionSetFormed]
    assert counts["/mission/help"] == kinds[HelpRequested] + kinds[HelpAnswered]
    assert counts["/mission/end"] == 1
    for topic in ("/scene", "/robot/pose", "/robot/path", "/tf"):
        assert counts[topic] == steps + 1
    # The stand-in's map changes every second step: logged at the start and at each change.
    assert counts["/map"] == steps // 2 + 1


def test_timestamps_increase_one_tick_an_event(recording: Path, timeline: Timeline) -> None:
    messages = _messages(recording)
    times = [time for _, _, time, _ in messages]
    assert times == sorted(times)
    start = start_time(timeline.header.started)
    assert start > 0 and times[0] == start
    logged = [time for topic, _, time, _ in messages if topic == "/mission/events"]
    assert logged == [start + n * TICK for n in range(1, timeline.size + 1)]


def test_the_events_and_the_prediction_sets_read_back_as_logged(
    recording: Path, timeline: Timeline
) -> None:
    messages = _messages(recording)
    records = [json.loads(data) for topic, _, _, data in messages if topic == "/mission/events"]
    assert records == [json.loads(json.dumps(e.to_record())) for e in timeline.events]
    sets = [json.loads(d) for topic, _, _, d in messages if topic == "/mission/prediction_set"]
    formed = [e for e in timeline.events if isinstance(e, PredictionSetFormed)]
    first, event = sets[0], formed[0]
    assert first["threshold"] == event.threshold
    assert [d["index"] for d in first["decisions"] if d["in_set"]] == sorted(event.members)
    assert first["members"] == [first["decisions"][i]["text"] for i in event.members]


def test_the_last_map_is_the_rebuilt_worlds_final_map(recording: Path, timeline: Timeline) -> None:
    steps = sum(isinstance(e, ActionExecuted | ActionBlocked) for e in timeline.events)
    last = next(d for topic, _, _, d in reversed(_messages(recording)) if topic == "/map")
    (data,) = fields(last)[GRID_DATA]
    assert isinstance(data, bytes)
    cells = map_after(steps).cells
    read = np.frombuffer(data, dtype=np.uint8).reshape((*cells.shape, 5))
    occupancy = read[..., 0].astype(np.int8)
    for state, value in OCCUPANCY_VALUES.items():
        assert (occupancy[cells == state] == value).all()
        assert (read[cells == state, 1:] == MAP_RGBA[state]).all()
    assert (occupancy == 100).sum() == steps // 2 > 0


def test_bad_paths_get_a_sentence(timeline: Timeline, tmp_path: Path) -> None:
    with pytest.raises(UserError, match=r"the folder .*nowhere does not exist; create it first"):
        write_recording(
            timeline, tmp_path / "nowhere" / "x.mcap", session_pictures(timeline, stand_in_world)
        )
    with pytest.raises(UserError, match=r"cannot write the file \(Is a directory\)"):
        write_recording(timeline, tmp_path, session_pictures(timeline, stand_in_world))


def test_a_rebuild_that_disagrees_with_the_log_leaves_the_old_file(
    timeline: Timeline, tmp_path: Path
) -> None:
    out = tmp_path / "kept.mcap"
    out.write_bytes(b"old")

    class Blocking(Counting):
        def execute(self, decision: Decision) -> Outcome:
            return Blocked("a wall")

    with pytest.raises(UserError, match=r"The map stops at step .*was carried out"):
        write_recording(timeline, out, session_pictures(timeline, opener(Blocking)))
    assert out.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["kept.mcap"]


@pytest.mark.slow
def test_in_the_physical_world_the_last_map_is_the_replays_final_map(
    timeline: Timeline, tmp_path: Path
) -> None:
    """The city's log rebuilt once in the physical world (about half a minute): the map
    grows as the camera finds obstacles, and the recording's last grid is the final map."""
    pictures = list(session_pictures(timeline))
    out = tmp_path / "physical.mcap"
    write_mcap(out, timeline.events, iter(pictures), started="", metadata={})
    grids = [d for topic, _, _, d in _messages(out) if topic == "/map"]
    assert 1 < len(grids) <= len(pictures)
    (data,) = fields(grids[-1])[GRID_DATA]
    assert isinstance(data, bytes)
    final = pictures[-1].grid.cells
    occupancy = np.frombuffer(data, dtype=np.uint8).reshape((*final.shape, 5))[..., 0]
    for state, value in OCCUPANCY_VALUES.items():
        assert (occupancy.astype(np.int8)[final == state] == value).all()
    assert pictures[-1].discovered
