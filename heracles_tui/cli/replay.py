"""``heracles replay LOG [--verify | --recorded]``: look through a session log, or check it.

Without a flag the log opens on the operator screen, stepping through its events with no
model loaded (the map of a physical-world session is rebuilt from the log). ``--verify``
re-scores with the log's model (loaded from disk); ``--recorded`` uses the scores the log
recorded and needs no model. A log older than the hash chain (schema version 1) replays only
with ``--allow-unsigned``, since nothing shows whether it was edited. Either way the run is
rebuilt from the log's header, with its recorded help answers, in the world it names. Exit
status: 0 every event matched, 1 the re-run diverged (the first divergence names the log
line), 2 bad input.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from heracles_tui.cli.run import ModelOption, ServerModelOption, report_log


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
) -> None:
    """Step through a session log on the operator screen (→ ← one event, n p one decision);
    with --verify or --recorded, re-run it and check that every event matches."""
    from core.errors import UserError
    from core.operation.worlds import world_opener
    from core.replay.recording import model_backend, recording_of
    from core.replay.scorer import RecordedScorer
    from core.replay.verify import verify as verify_run
    from core.session_log import read_session_log

    if verify and recorded:
        raise UserError("Pass one of --verify and --recorded, not both.")
    if not read_session_log(log).chained and not allow_unsigned:
        raise UserError(
            f"{log}: this log was written before session logs were hash-chained (schema "
            "version 1), so nothing shows whether it was changed since the run; pass "
            "--allow-unsigned to replay it anyway."
        )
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
