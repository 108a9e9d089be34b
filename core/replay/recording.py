"""A session log read back as a recording: the run's configuration and its typed events.

The header says everything the run was made with (the embedded scenario, the mission, the
planner, the calibration, model, scoring mode, templates, world and help policy), so a
replay or a resume rebuilds the run from the log alone. Anything missing or inconsistent is
a :class:`UserError` naming the log and line: the header is checked against itself and the
events wherever they overlap (the scenario's name against the embedded scenario, q_bar
against alpha and the calibration scores, the help policy against who answered, the model
and scoring mode against the recorded scores).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from core.choices import HelpPolicy
from core.conformal import Calibration
from core.errors import Setting, UserError
from core.events import Event, HelpAnswered, Scored, event_from_record, reaches_end
from core.help import HelpAnswer
from core.llm import adapter
from core.llm.backend import ScoringBackend
from core.prompt.builder import (
    OPTIONAL_PARTS,
    PARTS,
    PromptTemplates,
    load_templates,
    templates_of,
)
from core.session import RunConfig
from core.session_header import (
    SessionHeader,
    embedded_scenario,
    header_calibration,
    read_header,
)
from core.session_log import Record, SessionLog
from core.signing import UNSIGNED, Signature

FIRST_EVENT_LINE = 2
"""Line 1 of a log is its header; event ``i`` (from 0) is on line ``i + 2``."""


@dataclass(frozen=True, slots=True)
class Recording:
    """What a log recorded: the run's configuration, its calibration and its events."""

    path: Path
    config: RunConfig
    calibration: Calibration | None
    """The conformal calibration the run used; None: no prediction sets."""
    model: str
    mode: str
    templates: PromptTemplates
    """The prompt templates the run's prompts were built from."""
    help_policy: HelpPolicy
    records: tuple[Record, ...]
    """The event records as logged, for field-by-field comparison."""
    events: tuple[Event, ...]
    truncated_tail: bool
    """Whether the log's last line was cut (a crash mid-write) and dropped."""
    chained: bool = True
    """Whether the log has the hash chain (an older one cannot be checked for edits)."""
    signature: Signature = UNSIGNED
    """Whose key signed the log (its signatures verified when it was read), if any."""

    @property
    def finished(self) -> bool:
        """Whether the log reaches the mission's end."""
        return reaches_end(self.events)

    def line(self, index: int) -> int:
        """The log line of event ``index``."""
        return index + FIRST_EVENT_LINE

    def help_answers(self) -> tuple[HelpAnswer, ...]:
        """The recorded help answers, in order."""
        return tuple(
            HelpAnswer(e.decision, e.who, e.seconds)
            for e in self.events
            if isinstance(e, HelpAnswered)
        )


def recording_of(log: SessionLog) -> Recording:
    """The recording a session log holds; a log that cannot be rebuilt is a UserError."""
    header = read_header(log)
    scenario = embedded_scenario(log.path, header)
    templates = recorded_templates(log.path, header)
    calibration = header_calibration(log.path, header)
    config = RunConfig(
        scenario=scenario,
        mission=header.mission,
        planner=header.planner,
        alpha=header.alpha,
        seed=header.seed,
        use_conformal=calibration is not None,
        world=header.world,
        padded=header.padded,
    )
    recording = Recording(
        path=log.path,
        config=config,
        calibration=calibration,
        model=header.model,
        mode=header.mode,
        templates=templates,
        help_policy=header.help,
        records=log.events,
        events=recorded_events(log),
        truncated_tail=log.truncated_tail,
        chained=log.chained,
        signature=log.signature,
    )
    _check_events_against_header(recording)
    return recording


def recorded_templates(path: Path, header: SessionHeader) -> PromptTemplates:
    """The prompt templates of the log at ``path``: those its header embeds, checked against
    its recorded digest; for a log older than that, shipped templates of that digest."""
    if header.template_texts is not None:
        texts = header.template_texts
        parts = set(texts)
        if not set(PARTS) <= parts <= {*PARTS, *OPTIONAL_PARTS} or (
            templates_of(texts).digest != header.templates
        ):
            raise UserError(
                f"{path}, line 1: the prompt templates the header embeds do not match their "
                "recorded digest; the header was edited or damaged."
            )
        return templates_of(texts)
    shipped = [load_templates(d) for d in (None, adapter.shipped() / adapter.TEMPLATES)]
    for templates in shipped:
        if templates.digest == header.templates:
            return templates
    raise UserError(
        f"{path}, line 1: the log was made with other prompt templates (digest "
        f"{header.templates[:12]}; this heracles ships "
        f"{' and '.join(t.digest[:12] for t in shipped)}), and it is older than logs that "
        "embed their templates, so its prompts cannot be rebuilt. Replay it with the heracles "
        f"that wrote it ({header.program_version}), and the adapter it ran with, if any."
    )


def _check_events_against_header(recording: Recording) -> None:
    """Refuse a log whose events contradict its header: a help answer from someone else
    than the recorded help policy, or scores from another model or mode."""
    for index, event in enumerate(recording.events):
        where = f"{recording.path}, line {recording.line(index)}"
        if isinstance(event, HelpAnswered) and event.who != recording.help_policy:
            raise UserError(
                f"{where}: this help answer came from {event.who!r}, but the header says the "
                f"help policy was '{recording.help_policy}'; the log was edited or damaged."
            )
        if isinstance(event, Scored) and (event.model, event.mode) != (
            recording.model,
            recording.mode,
        ):
            raise UserError(
                f"{where}: these scores are from {event.model} ({event.mode}), but the header "
                f"says {recording.model} ({recording.mode}); the log was edited or damaged."
            )


def model_backend(recording: Recording, model: str | None, server_model: str) -> ScoringBackend:
    """The back end to re-score a recording with: ``model``, or else the recorded one, in
    the dtype the log was scored in.

    Without ``model`` the embedded model is meant, adapted or pre-trained as the log says; a
    log scored by another model is refused, since its scores would not be repeated.
    (Imported here: a model back end pulls in torch, which a replay on the recorded scores
    does without.)
    """
    from core.llm.choice import EMBEDDED, EMBEDDED_BASE, backend_for, is_server
    from core.llm.dtype import DTYPES

    if model is not None and is_server(model):
        return backend_for(model, server_model=server_model)
    names = (EMBEDDED, EMBEDDED_BASE) if model is None else (model,)
    candidates = [backend_for(name, dtype=dtype) for name in names for dtype in DTYPES]
    for scorer in candidates:
        if scorer.model == recording.model:
            return scorer
    if model is not None:
        return candidates[0]
    raise UserError(
        f"{recording.path}: the log was scored by {recording.model}, not by the embedded "
        f"model ({' or '.join(s.model for s in candidates[:: len(DTYPES)])}); choose as the "
        "model that model's path or server URL (or replay on the recorded scores, which "
        "needs no model).",
        [Setting.MODEL, Setting.RECORDED],
    )


def recorded_events(log: SessionLog) -> tuple[Event, ...]:
    """The log's events rebuilt from their records; a damaged record is a UserError naming
    its line. Needs nothing else from the header, so a replay that only shows a log uses it."""
    events = []
    for index, record in enumerate(log.events):
        try:
            events.append(event_from_record(record))
        except UserError as error:
            raise UserError(
                f"{log.path}, line {index + FIRST_EVENT_LINE}: {error.message}"
            ) from None
        except (TypeError, ValueError) as error:
            raise UserError(
                f"{log.path}, line {index + FIRST_EVENT_LINE}: a {record['type']!r} event has a "
                f"field of the wrong kind ({error})."
            ) from None
    return tuple(events)
