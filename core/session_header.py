"""The session log's header: what a run was made with, as one typed model.

The writer (:func:`core.session.session_header`) builds a :class:`SessionHeader` and every
reader turns a log's first line back into one with :func:`read_header`: replay, resume and
verify (:mod:`core.replay`), and the replay viewer and its map (:mod:`heracles_tui`). Its
version is the log's schema version (:data:`core.session_log.SCHEMA_VERSION`), which the
log reader checks first. A field that is missing or of the wrong kind is a
:class:`UserError` naming the log, line 1 and the field; so is a header that contradicts
itself (the embedded scenario against its digest and name, q_bar against alpha and the
calibration scores).

Fields added after the first logs read with what those logs meant: ``padded`` true (every
run was padded to T), no calibration file, no embedded templates (the shipped ones of that
digest are used). ``scenario_model`` (the embedded scenario) is None in logs from before it
was embedded: the viewer then finds the shipped scenario by name, and a rebuild refuses the
log.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    StrictBool,
    StrictInt,
    StrictStr,
)
from pydantic import ValidationError as PydanticError

from core.calibration import finite_number, scenario_digest
from core.choices import HelpPolicy, WorldKind
from core.conformal import Calibration, inconsistency
from core.errors import UserError
from core.planners import PLANNERS
from core.scenario.model import Goal, Mission, Scenario
from core.session_log import SessionLog


def _finite(value: Any) -> float:
    number = finite_number(value)
    if number is None:
        raise ValueError("not a finite number")
    return number


Finite = Annotated[float, BeforeValidator(_finite)]


def _registered(name: str) -> str:
    if name not in PLANNERS:
        raise ValueError("not a registered planner")
    return name


RegisteredPlanner = Annotated[StrictStr, AfterValidator(_registered)]
"""A scoring planner's name (:data:`core.planners.PLANNERS`)."""

STARTED_FORMAT = "%Y-%m-%dT%H:%M:%S%z"
"""How a header writes when its run started: local time with its UTC offset."""


class GroundingNote(BaseModel):
    """How a predicate's goal was found from its text by goal grounding
    (:mod:`core.goal_grounding`); the goal itself is the mission's, so a replay uses it and
    never grounds again."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    predicate: StrictStr
    text: StrictStr
    goal: Goal
    alpha: Finite
    """The grounding's level: the set holds the meant goal with probability 1 - alpha."""
    q_bar: Finite
    offered: tuple[StrictStr, ...]
    """The canonical sentences of the goals offered: the prediction set, or the best-scored
    candidates when the set was empty."""
    confirmed: Literal["operator", "yes"]
    """Who accepted the goal: the operator at the prompt, or ``--yes`` for a set of one."""


class SessionHeader(BaseModel):
    """Everything a replay needs to rebuild a run without guessing."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    program_version: StrictStr = "unknown"
    scenario: StrictStr
    scenario_digest: StrictStr
    scenario_model: Scenario | None = None
    """The scenario, embedded whole, so a log replays where its file is gone or changed."""
    mission: Mission
    planner: RegisteredPlanner
    alpha: Finite
    q_bar: Finite | None
    """None: the run made no prediction sets."""
    nonconformity: tuple[Finite, ...] | None
    calibration: StrictStr | None = None
    """The calibration file the run read or wrote."""
    calibration_digest: StrictStr | None = None
    model: StrictStr
    mode: StrictStr
    templates: StrictStr
    """The digest of the prompt templates."""
    template_texts: dict[StrictStr, StrictStr] | None = None
    """The prompt templates' texts by part, so a log replays without their files (those of an
    adapter trained with templates of its own are nowhere else); None in older logs, which
    replay only with templates this heracles ships."""
    world: WorldKind
    padded: StrictBool = True
    help: HelpPolicy
    seed: StrictInt
    started: StrictStr = ""
    """When the run started, in :data:`STARTED_FORMAT` (empty in logs older than the field)."""
    groundings: tuple[GroundingNote, ...] = ()
    """The predicates whose goals goal grounding found (none in logs older than the field)."""

    def record(self) -> dict[str, Any]:
        """The header as the log's first line holds it (the log writer adds its version); a
        header read from a log older than the embedded templates writes back without them,
        and a run that grounded nothing has no groundings field, as logs before it."""
        record = self.model_dump(mode="json")
        if record["template_texts"] is None:
            del record["template_texts"]
        if not record["groundings"]:
            del record["groundings"]
        return record


_KIND = {
    "alpha": "a number",
    "q_bar": "a number",
    "seed": "an integer",
    "padded": "true or false",
    "world": f"one of {', '.join(WorldKind)}",
    "help": f"one of {', '.join(HelpPolicy)}",
}


def read_header(log: SessionLog, *, rebuild: bool = True) -> SessionHeader:
    """The typed header of ``log``; a missing or ill-typed field is a UserError.

    ``rebuild``: the header must have all a replay or resume rebuilds the run from, the
    embedded scenario included; without it, a log from before the scenario was embedded
    reads too (to be shown, not re-run).
    """
    record = {k: v for k, v in log.header.items() if k not in ("type", "schema_version")}
    needed = [
        name
        for name, field in SessionHeader.model_fields.items()
        if (field.is_required() or (rebuild and name == "scenario_model")) and name not in record
    ]
    if needed:
        raise UserError(
            f"{log.path}, line 1: the header lacks {', '.join(needed)}; the log was written by "
            "an older heracles and cannot be replayed or resumed."
        )
    try:
        header = SessionHeader.model_validate(record)
    except PydanticError as error:
        raise UserError(f"{log.path}, line 1: {_problem(error, record)}") from None
    for note in header.groundings:
        predicate = header.mission.predicates.get(note.predicate)
        if predicate is None or predicate.goal != note.goal:
            raise UserError(
                f"{log.path}, line 1: the header says goal grounding gave {note.predicate!r} a "
                "goal that the recorded mission does not give it; the header was edited or "
                "damaged."
            )
    return header


def _problem(error: PydanticError, record: dict[str, Any]) -> str:
    """What is wrong with a header, in the first field that is wrong."""
    first = error.errors()[0]
    key = str(first["loc"][0])
    if first["type"] == "extra_forbidden":
        return (
            f"the header has a field {key!r} this heracles does not know; the log was written "
            "by a newer heracles, or edited."
        )
    if key == "scenario_model":
        return f"the embedded scenario is not valid ({first['msg']} at {_where(first)})."
    if key == "mission":
        return f"the recorded mission is not valid ({first['msg']} at {_where(first)})."
    if key == "nonconformity":
        return "the header's 'nonconformity' is not a list of scores."
    if key == "groundings":
        return f"a recorded goal grounding is not valid ({first['msg']} at {_where(first)})."
    kind = f"one of {', '.join(PLANNERS)}" if key == "planner" else _KIND.get(key, "a text")
    return f"the header's {key!r} is {record[key]!r:.40}, not {kind}."


def _where(problem: Any) -> str:
    return ".".join(str(part) for part in problem["loc"])


def embedded_scenario(path: Path, header: SessionHeader) -> Scenario:
    """The scenario embedded in ``header`` (of the log at ``path``), checked against its
    recorded digest and name."""
    scenario = header.scenario_model
    if scenario is None:
        raise UserError(f"{path}, line 1: the embedded scenario is not valid (it is null).")
    if scenario_digest(scenario) != header.scenario_digest:
        raise UserError(
            f"{path}, line 1: the embedded scenario does not match its recorded digest; the "
            "header was edited or damaged."
        )
    if header.scenario != scenario.name:
        raise UserError(
            f"{path}, line 1: the header names scenario {header.scenario!r}, but the "
            f"scenario it embeds is {scenario.name!r}; the header was edited or damaged."
        )
    return scenario


def header_calibration(path: Path, header: SessionHeader) -> Calibration | None:
    """The header's calibration, which must be what its scores give at its alpha."""
    if header.q_bar is None:
        return None
    if header.nonconformity is None:
        raise UserError(f"{path}, line 1: the header's 'nonconformity' is not a list of scores.")
    calibration = Calibration(
        alpha=header.alpha, nonconformity=header.nonconformity, q_bar=header.q_bar
    )
    problem = inconsistency(calibration)
    if problem is not None:
        raise UserError(
            f"{path}, line 1: the header's calibration contradicts itself ({problem}); the "
            "header was edited or damaged."
        )
    return calibration
