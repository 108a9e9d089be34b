"""Views of a recorded session drawn from its log alone, no model loaded: an MCAP recording
for Foxglove (``heracles replay LOG --mcap FILE``) and a top-down picture of one step
(``heracles replay LOG --snapshot FILE [--step N]``).

Both need the world after each step, rebuilt by carrying the logged decisions out again in
the physical world (:mod:`core.operation.map_rebuild`). A session run in the symbolic world
kept no map, so its decisions are carried out in the physical world to draw one; if the
physical world comes out otherwise at some step, the rebuild stops there with a sentence.
"""

from __future__ import annotations

from collections.abc import Generator, Iterator
from itertools import islice
from pathlib import Path

from core.choices import WorldKind
from core.errors import UserError
from core.events import ActionBlocked, ActionExecuted
from core.operation.map_rebuild import rebuilt_pictures, recorded_scenario
from core.operation.timeline import Timeline
from core.operation.worlds import WorldOpener, physical_world
from core.simulation.snapshot import WorldPicture


def session_pictures(
    timeline: Timeline, open_world: WorldOpener = physical_world
) -> Generator[WorldPicture, None, None]:
    """The world before the first step and after each step of the recorded session."""
    scenario = recorded_scenario(timeline.header, timeline.log.path)
    return rebuilt_pictures(scenario, timeline.events, open_world)


def world_note(timeline: Timeline) -> str | None:
    """What to tell of the pictures of a session that ran without a map; None for one
    that ran in the physical world."""
    world = timeline.header.world
    if world is WorldKind.PHYSICAL:
        return None
    return (
        f"{timeline.log.path.name} ran in the {world} world, which keeps no map; drawing its "
        "decisions carried out again in the physical world."
    )


def session_metadata(timeline: Timeline) -> dict[str, str]:
    """What a recording's ``session`` metadata record says of the recorded session."""
    header = timeline.header
    return {
        "log": timeline.log.path.name,
        "scenario": header.scenario,
        "mission": header.mission.id,
        "formula": header.mission.formula,
        "planner": str(header.planner),
        "model": header.model,
        "started": header.started,
    }


def write_recording(timeline: Timeline, out: Path, pictures: Iterator[WorldPicture]) -> None:
    """Write the recorded session to the MCAP file ``out``, with the world's ``pictures``
    (:func:`session_pictures`)."""
    from core.foxglove.recording import write_mcap

    started = timeline.header.started
    write_mcap(out, timeline.events, pictures, started=started, metadata=session_metadata(timeline))


def steps_of(timeline: Timeline) -> tuple[ActionExecuted | ActionBlocked, ...]:
    """The session's steps: each decision carried out or blocked, in order."""
    return tuple(e for e in timeline.events if isinstance(e, ActionExecuted | ActionBlocked))


def write_snapshot(
    timeline: Timeline, out: Path, step: int | None, pictures: Iterator[WorldPicture]
) -> int:
    """Draw the world at ``step`` (0: before the first; None: after the last) into the PNG
    file ``out``, taking it from the world's ``pictures`` (:func:`session_pictures`, read
    only as far as the step, and only once the step and the path are found good); the step
    drawn."""
    from core.simulation.snapshot import check_snapshot_path, draw_png

    steps = steps_of(timeline)
    if step is None:
        step = len(steps)
    if step > len(steps):
        raise UserError(
            f"{timeline.log.path.name} has {len(steps)} steps; --step takes 0 (before the "
            f"first) to {len(steps)} (after the last), not {step}."
        )
    check_snapshot_path(out)
    picture = next(islice(pictures, step, None))
    draw_png(picture, out, _title(timeline, steps, step, picture.scans))
    return step


def _title(
    timeline: Timeline, steps: tuple[ActionExecuted | ActionBlocked, ...], step: int, scans: int
) -> str:
    """What the picture shows: the session, the step and its decision, the map's scans."""
    header = timeline.header
    session = f"{header.scenario}, mission {header.mission.id}"
    if step == 0:
        done = "before the first step"
    else:
        last = steps[step - 1]
        outcome = " (blocked)" if isinstance(last, ActionBlocked) else ""
        done = f"after step {step} of {len(steps)}: {last.text}{outcome}"
    return f"{session}, {done}\n(the robot's map after {scans} depth scans)"
