"""``heracles replay LOG [--verify | --recorded | --mcap FILE | --snapshot FILE | --foxglove
[HOST:]PORT]``: look through a session log, check it, or draw it.

Without a flag the log opens on the operator screen, stepping through its events with no
model loaded (the map of a physical-world session is rebuilt from the log). ``--verify``
re-scores with the log's model (loaded from disk); ``--recorded`` uses the scores the log
recorded and needs no model. A log older than the hash chain (schema version 1) replays only
with ``--allow-unsigned``, since nothing shows whether it was edited. Either way the run is
rebuilt from the log's header, with its recorded help answers, in the world it names. Exit
status: 0 every event matched, 1 the re-run diverged (the first divergence names the log
line), 2 bad input. ``--mcap`` writes the session as an MCAP recording for Foxglove,
``--snapshot`` a picture of the world at ``--step`` (:mod:`heracles_tui.cli.session_views`),
and ``--foxglove`` plays it to a live Foxglove view (:mod:`heracles_tui.cli.live_view`), all
from one rebuild of the world.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from heracles_tui.cli.live_view import FoxgloveOption, view_request
from heracles_tui.cli.options import ModelOption, ServerModelOption
from heracles_tui.cli.run import report_log

if TYPE_CHECKING:
    from core.foxglove.request import ViewRequest


def replay(
    log: Annotated[Path, typer.Argument(help="A session log (JSON Lines) written by a run.")],
    verify: Annotated[
        bool, typer.Option("--verify", help="Re-score with the log's model and compare.")
    ] = False,
    recorded: Annotated[
        bool,
        typer.Option("--recorded", help="Re-run on the recorded scores (no model) and compare."),
    ] = False,
    model: ModelOption = None,
    server_model: ServerModelOption = "default",
    allow_unsigned: Annotated[
        bool,
        typer.Option(
            "--allow-unsigned",
            help="Replay a log from before session logs were chained (schema version 1), "
            "whose edits nothing can detect.",
        ),
    ] = False,
    mcap: Annotated[
        Path | None,
        typer.Option(
            "--mcap",
            help="Write the session as an MCAP recording for Foxglove (docs/foxglove.md).",
        ),
    ] = None,
    snapshot: Annotated[
        Path | None,
        typer.Option("--snapshot", help="Draw the world and the robot's map as a PNG file."),
    ] = None,
    step: Annotated[
        int | None,
        typer.Option(
            "--step",
            min=0,
            help="With --snapshot: the world after this many decisions carried out or "
            "blocked (0: before the first; default: after the last).",
        ),
    ] = None,
    foxglove: FoxgloveOption = None,
    speed: Annotated[
        float | None,
        typer.Option(
            "--speed",
            min=0.01,
            help="With --foxglove: play this many times as fast as recorded (default 1: one "
            "event a second).",
        ),
    ] = None,
) -> None:
    """Step through a session log on the operator screen (→ ← one event, n p one decision);
    with --verify or --recorded, re-run it and check that every event matches; with --mcap,
    --snapshot or --foxglove, draw it."""
    from core.errors import UserError
    from core.llm.backend import ScoringBackend
    from core.operation.worlds import world_opener
    from core.replay.recording import model_backend, recording_of
    from core.replay.scorer import RecordedScorer
    from core.replay.verify import verify as verify_run
    from core.session_log import read_session_log

    if verify and recorded:
        raise UserError("Pass one of --verify and --recorded, not both.")
    drawn = mcap or snapshot or foxglove
    if drawn and (verify or recorded):
        raise UserError(
            "--mcap, --snapshot and --foxglove draw a log, --verify and --recorded check one; "
            "pass one kind."
        )
    if step is not None and snapshot is None:
        raise UserError("--step chooses the step --snapshot draws; pass --snapshot FILE with it.")
    if speed is not None and foxglove is None:
        raise UserError(
            "--speed sets how fast --foxglove plays the log; pass --foxglove [HOST:]PORT with it."
        )
    if not read_session_log(log).chained and not allow_unsigned:
        raise UserError(
            f"{log}: this log was written before session logs were hash-chained (schema "
            "version 1), so nothing shows whether it was changed since the run; pass "
            "--allow-unsigned to replay it anyway."
        )
    if drawn:
        _draw(log, view_request(foxglove, mcap), snapshot, step, speed or 1.0)
        return
    if not (verify or recorded):
        from core.simulation.quiet import terminal_reserved
        from heracles_tui.replay_app import replay_app

        app = replay_app(log)
        with terminal_reserved():
            app.run()
        report_log(log, app.timeline.log.chained, app.timeline.log.signature)
        return
    recording = recording_of(read_session_log(log))
    report_log(log, recording.chained, recording.signature)
    if recording.truncated_tail:
        typer.echo(f"{log}: the last line was cut (a crash mid-write); checking the rest.")
    scorer: ScoringBackend
    if recorded:
        scorer = RecordedScorer(recording)
    else:
        scorer = model_backend(recording, model, server_model)
        typer.echo(f"Loading {scorer.model} ...", err=True)
        scorer.load()
    with world_opener(recording.config.world)(recording.config.scenario) as opened:
        verdict = verify_run(recording, scorer, opened.executor)
    how = "on the recorded scores" if recorded else f"with {scorer.model}"
    if verdict.divergence is not None:
        typer.echo(f"Diverged after {verdict.checked} matching events {how}: {verdict.divergence}")
        raise typer.Exit(1)
    ending = "" if verdict.finished else " The log stops before the mission's end."
    typer.echo(f"Replay matches: {verdict.checked} events checked {how}.{ending}")


def _draw(
    log: Path, view: ViewRequest, snapshot: Path | None, step: int | None, speed: float
) -> None:
    """Draw the picture, write the recording and play the live view the options ask for,
    saying what was done, from one rebuild of the world."""
    from contextlib import closing
    from itertools import tee

    from core.operation.timeline import read_timeline
    from heracles_tui.cli.live_view import play_live
    from heracles_tui.cli.session_views import (
        session_pictures,
        world_note,
        write_recording,
        write_snapshot,
    )

    timeline = read_timeline(log)
    report_log(log, timeline.log.chained, timeline.log.signature)
    note = world_note(timeline)
    if note is not None:
        typer.echo(note, err=True)
    views = sum(wanted is not None for wanted in (snapshot, view.mcap, view.live))
    with closing(session_pictures(timeline)) as rebuilt:
        # One rebuild for every view: each copy replays what the rebuild gave the first.
        copies = iter(tee(rebuilt, views))
        if snapshot is not None:
            drawn = write_snapshot(timeline, snapshot, step, next(copies))
            typer.echo(f"wrote {snapshot}: the world after step {drawn}")
        if view.mcap is not None:
            write_recording(timeline, view.mcap, next(copies))
            typer.echo(f"wrote {view.mcap}: {timeline.size} events, the world after every step")
        if view.live is not None:
            play_live(timeline, next(copies), view.live, speed)
