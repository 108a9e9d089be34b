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
from typing import Any, get_args

from pydantic import ValidationError

from core.calibration import finite_number, scenario_digest
from core.conformal import Calibration, inconsistency
from core.errors import UserError
from core.events import Event, HelpAnswered, MissionEnded, Scored, event_from_record
from core.help import HelpAnswer
from core.llm import adapter
from core.llm.backend import ScoringBackend
from core.prompt.builder import load_templates
from core.scenario.model import Mission, Scenario
from core.session import HelpPolicy, Planner, RunConfig, WorldKind
from core.session_log import Record, SessionLog

FIRST_EVENT_LINE = 2
"""Line 1 of a log is its header; event ``i`` (from 0) is on line ``i + 2``."""

_REQUIRED = (
    "scenario_model",
    "scenario_digest",
    "mission",
    "planner",
    "alpha",
    "q_bar",
    "nonconformity",
    "model",
    "mode",
    "templates",
    "world",
    "help",
    "seed",
)


@dataclass(frozen=True, slots=True)
class Recording:
    """What a log recorded: the run's configuration, its calibration and its events."""

    path: Path
    config: RunConfig
    calibration: Calibration | None
    """The conformal calibration the run used; None: no prediction sets."""
    model: str
    mode: str
    templates: Path | None
    """The template directory whose digest the log records (None: the shipped templates)."""
    help_policy: HelpPolicy
    records: tuple[Record, ...]
    """The event records as logged, for field-by-field comparison."""
    events: tuple[Event, ...]
    truncated_tail: bool
    """Whether the log's last line was cut (a crash mid-write) and dropped."""
    chained: bool = True
    """Whether the log has the hash chain (an older one cannot be checked for edits)."""

    @property
    def finished(self) -> bool:
        """Whether the log reaches the mission's end."""
        return bool(self.events) and isinstance(self.events[-1], MissionEnded)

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
    header = log.header
    missing = [key for key in _REQUIRED if key not in header]
    if missing:
        raise UserError(
            f"{log.path}, line 1: the header lacks {', '.join(missing)}; the log was written "
            "by an older heracles and cannot be replayed or resumed."
        )
    scenario = embedded_scenario(log.path, header)
    if header.get("scenario", scenario.name) != scenario.name:
        raise UserError(
            f"{log.path}, line 1: the header names scenario {header['scenario']!r}, but the "
            f"scenario it embeds is {scenario.name!r}; the header was edited or damaged."
        )
    try:
        mission = Mission.model_validate(header["mission"])
    except ValidationError as error:
        raise UserError(
            f"{log.path}, line 1: the recorded mission is not valid ({error})."
        ) from None
    known = {load_templates(d).digest: d for d in (None, adapter.shipped() / adapter.TEMPLATES)}
    recorded = header["templates"]
    if not isinstance(recorded, str) or recorded not in known:
        raise UserError(
            f"{log.path}, line 1: the log was made with other prompt templates (digest "
            f"{str(recorded)[:12]}, this heracles has "
            f"{' and '.join(d[:12] for d in known)}), so its prompts cannot be rebuilt; replay "
            "it with the heracles version that wrote it "
            f"({header.get('program_version', 'unknown')})."
        )
    calibration = _calibration(log.path, header)
    config = RunConfig(
        scenario=scenario,
        mission=mission,
        planner=_choice(log.path, header, "planner", Planner),
        alpha=_number(log.path, "alpha", header["alpha"]),
        seed=_whole(log.path, "seed", header["seed"]),
        use_conformal=calibration is not None,
        world=_choice(log.path, header, "world", WorldKind),
        padded=_flag(log.path, "padded", header.get("padded", True)),
    )
    recording = Recording(
        path=log.path,
        config=config,
        calibration=calibration,
        model=str(header["model"]),
        mode=str(header["mode"]),
        templates=known[recorded],
        help_policy=_choice(log.path, header, "help", HelpPolicy),
        records=log.events,
        events=recorded_events(log),
        truncated_tail=log.truncated_tail,
        chained=log.chained,
    )
    _check_events_against_header(recording)
    return recording


def _check_events_against_header(recording: Recording) -> None:
    """Refuse a log whose events contradict its header: a help answer from someone else
    than the recorded help policy, or scores from another model or mode."""
    for index, event in enumerate(recording.events):
        where = f"{recording.path}, line {recording.line(index)}"
        if isinstance(event, HelpAnswered) and event.who != recording.help_policy:
            raise UserError(
                f"{where}: this help answer came from {event.who!r}, but the header says the "
                f"help policy was {recording.help_policy!r}; the log was edited or damaged."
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
    """The back end to re-score a recording with: ``model``, or else the recorded one.

    Without ``model`` the embedded model is meant, adapted or pre-trained as the log says; a
    log scored by another model is refused, since its scores would not be repeated.
    (Imported here: a model back end pulls in torch, which a replay on the recorded scores
    does without.)
    """
    from core.llm.choice import EMBEDDED, EMBEDDED_BASE, backend_for

    if model is not None:
        return backend_for(model, server_model=server_model)
    embedded = [backend_for(name) for name in (EMBEDDED, EMBEDDED_BASE)]
    for scorer in embedded:
        if scorer.model == recording.model:
            return scorer
    raise UserError(
        f"{recording.path}: the log was scored by {recording.model}, not by the embedded "
        f"model ({' or '.join(s.model for s in embedded)}); pass --model with that model's "
        "path or server URL (or use --recorded, which needs no model)."
    )


def embedded_scenario(path: Path, header: Record) -> Scenario:
    """The scenario embedded in the header of the log at ``path``, checked against its
    recorded digest."""
    try:
        scenario = Scenario.model_validate(header["scenario_model"])
    except (ValidationError, ValueError) as error:
        raise UserError(f"{path}, line 1: the embedded scenario is not valid ({error}).") from None
    if scenario_digest(scenario) != header["scenario_digest"]:
        raise UserError(
            f"{path}, line 1: the embedded scenario does not match its recorded digest; the "
            "header was edited or damaged."
        )
    return scenario


def _calibration(path: Path, header: Record) -> Calibration | None:
    """The header's calibration, which must be what its scores give at its alpha."""
    if header["q_bar"] is None:
        return None
    scores = header["nonconformity"]
    if not isinstance(scores, list):
        raise UserError(f"{path}, line 1: the header's 'nonconformity' is not a list of scores.")
    calibration = Calibration(
        alpha=_number(path, "alpha", header["alpha"]),
        nonconformity=tuple(_number(path, "nonconformity", r) for r in scores),
        q_bar=_number(path, "q_bar", header["q_bar"]),
    )
    problem = inconsistency(calibration)
    if problem is not None:
        raise UserError(
            f"{path}, line 1: the header's calibration contradicts itself ({problem}); the "
            "header was edited or damaged."
        )
    return calibration


def _number(path: Path, key: str, value: Any) -> float:
    """A header field's value that must be a finite number."""
    number = finite_number(value)
    if number is None:
        raise UserError(f"{path}, line 1: the header's {key!r} is {value!r:.40}, not a number.")
    return number


def _flag(path: Path, key: str, value: Any) -> bool:
    """A header field's value that must be true or false."""
    if not isinstance(value, bool):
        raise UserError(
            f"{path}, line 1: the header's {key!r} is {value!r:.40}, not true or false."
        )
    return value


def _whole(path: Path, key: str, value: Any) -> int:
    """A header field's value that must be an integer."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise UserError(f"{path}, line 1: the header's {key!r} is {value!r:.40}, not an integer.")
    return value


def _choice(path: Path, header: Record, key: str, kind: Any) -> Any:
    """A header field that must be one of a Literal's values."""
    allowed = get_args(kind)
    if header[key] not in allowed:
        raise UserError(
            f"{path}, line 1: the header's {key!r} is {header[key]!r}, not one of "
            f"{', '.join(allowed)}."
        )
    return header[key]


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
