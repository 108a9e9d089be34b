"""The subscriber that logs a run on Foxglove channels: the world after each step, the
mission's state after each event.

:class:`SessionChannels` are the channels, made on one Foxglove context; every sink opened on
that context (an MCAP file, a WebSocket server) receives what is logged on them.
:class:`SessionPublisher` is told the world's picture before the first step and after each
one, and every event of the run, in order, each with the time to log it at (as the run's
driver tells its subscribers, :meth:`SessionPublisher.happening`); it turns them
into messages with the pure builders of :mod:`core.foxglove.scene` and
:mod:`core.foxglove.mission`.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial

import numpy as np
from foxglove import Channel, Context
from foxglove.channels import (
    FrameTransformsChannel,
    GridChannel,
    PoseInFrameChannel,
    PosesInFrameChannel,
    SceneUpdateChannel,
)

from core.events import (
    DfaTransition,
    Event,
    HelpAnswered,
    HelpRequested,
    MissionEnded,
    PredictionSetFormed,
    Scored,
    SubtaskAssigned,
    UncChanged,
    UncReason,
)
from core.foxglove.mission import (
    SCHEMAS,
    Json,
    dfa_message,
    end_message,
    help_message,
    prediction_set_message,
    subtask_message,
    unc_message,
)
from core.foxglove.scene import (
    occupancy_grid,
    robot_path,
    robot_pose,
    robot_transform,
    scene_update,
)
from core.operation.run_view import unc_after
from core.operation.stages import Happening, WorldPictured
from core.simulation.grid import OccupancyGrid
from core.simulation.snapshot import WorldPicture

WORLD_TOPICS = {
    "/scene": "foxglove.SceneUpdate",
    "/robot/pose": "foxglove.PoseInFrame",
    "/robot/path": "foxglove.PosesInFrame",
    "/tf": "foxglove.FrameTransforms",
    "/map": "foxglove.Grid",
}
"""The world's channels and the Foxglove schema each carries."""
EVENTS_TOPIC = "/mission/events"
"""The channel of every event, a stream rather than a state: :meth:`SessionPublisher.repeat`
does not repeat it."""
MISSION_TOPICS = {
    "/mission/subtask": "subtask",
    "/mission/dfa": "dfa",
    "/mission/unc": "unc",
    "/mission/prediction_set": "prediction_set",
    "/mission/help": "help",
    "/mission/end": "end",
    EVENTS_TOPIC: "event",
}
"""The mission's JSON channels and the kind of message (:data:`SCHEMAS`) each carries."""


@dataclass(frozen=True, slots=True)
class SessionChannels:
    """One channel per topic of :data:`WORLD_TOPICS` and :data:`MISSION_TOPICS`."""

    scene: SceneUpdateChannel
    pose: PoseInFrameChannel
    path: PosesInFrameChannel
    tf: FrameTransformsChannel
    map: GridChannel
    mission: dict[str, Channel]

    @classmethod
    def on(cls, context: Context) -> SessionChannels:
        """The channels, made on ``context``."""
        return cls(
            scene=SceneUpdateChannel("/scene", context=context),
            pose=PoseInFrameChannel("/robot/pose", context=context),
            path=PosesInFrameChannel("/robot/path", context=context),
            tf=FrameTransformsChannel("/tf", context=context),
            map=GridChannel("/map", context=context),
            mission={
                topic: Channel(
                    topic,
                    schema={"title": f"heracles.{kind}", **SCHEMAS[kind]},
                    context=context,
                )
                for topic, kind in MISSION_TOPICS.items()
            },
        )


class SessionPublisher:
    """Logs a run on :class:`SessionChannels`, one picture or event at a time.

    It keeps what later messages need of earlier events: the last scores (a prediction
    set and a help request name their decisions by the scored options), Sigma_unc, and
    the last map logged (the map is logged only when it changed). It also keeps the last
    message of each channel but the event stream, which :meth:`repeat` logs again for a
    viewer that subscribed late. Its methods may be called from several threads.
    """

    def __init__(self, channels: SessionChannels) -> None:
        self.channels = channels
        self._scored: Scored | None = None
        self._unc: tuple[tuple[str, UncReason], ...] = ()
        self._grid: OccupancyGrid | None = None
        self._latest: dict[str, Callable[[], None]] = {}
        self._lock = threading.Lock()

    def picture(self, picture: WorldPicture, nanoseconds: int) -> None:
        """The world as it is now: the scene, the robot, and the map when it changed."""
        channels, at = self.channels, nanoseconds
        with self._lock:
            self._log("/scene", partial(channels.scene.log, scene_update(picture, at), log_time=at))
            self._log("/tf", partial(channels.tf.log, robot_transform(picture, at), log_time=at))
            self._log(
                "/robot/pose", partial(channels.pose.log, robot_pose(picture, at), log_time=at)
            )
            self._log(
                "/robot/path", partial(channels.path.log, robot_path(picture, at), log_time=at)
            )
            grid = picture.grid
            if self._grid is None or not np.array_equal(self._grid.cells, grid.cells):
                self._log("/map", partial(channels.map.log, occupancy_grid(grid, at), log_time=at))
                self._grid = grid

    def happening(self, happening: Happening, nanoseconds: int) -> None:
        """What a run's driver tells its subscribers: an event, or a new picture of the
        world, logged; the stages of preparation are not."""
        if isinstance(happening, WorldPictured):
            self.picture(happening.picture, nanoseconds)
        elif isinstance(happening, Event):
            self.event(happening, nanoseconds)

    def event(self, event: Event, nanoseconds: int) -> None:
        """One event of the run: its log record, and the mission message it makes."""
        mission = self.channels.mission
        with self._lock:
            mission[EVENTS_TOPIC].log(event.to_record(), log_time=nanoseconds)
            made = self._message(event)
            if made is not None:
                topic, message = made
                self._log(topic, partial(mission[topic].log, message, log_time=nanoseconds))

    def repeat(self, topic: str) -> None:
        """Log the last message of ``topic`` again, as it was (the event stream's are not
        kept); nothing before its first."""
        with self._lock:
            log = self._latest.get(topic)
            if log is not None:
                log()

    def _log(self, topic: str, log: Callable[[], None]) -> None:
        """Log a message on ``topic`` by calling ``log``, kept for :meth:`repeat`."""
        log()
        self._latest[topic] = log

    def _message(self, event: Event) -> tuple[str, Json] | None:
        """The mission channel ``event`` goes to and its message; None for an event that
        only the event channel carries (a prompt, the scores before their set)."""
        options = self._scored.options if self._scored is not None else ()
        match event:
            case SubtaskAssigned():
                return "/mission/subtask", subtask_message(event)
            case DfaTransition():
                return "/mission/dfa", dfa_message(event)
            case UncChanged():
                self._unc = unc_after(self._unc, event)
                return "/mission/unc", unc_message(self._unc, event)
            case Scored():
                self._scored = event
            case PredictionSetFormed() if self._scored is not None:
                return "/mission/prediction_set", prediction_set_message(self._scored, event)
            case HelpRequested() | HelpAnswered():
                return "/mission/help", help_message(options, event)
            case MissionEnded():
                return "/mission/end", end_message(event)
        return None
