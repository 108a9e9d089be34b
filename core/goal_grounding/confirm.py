"""What a front end needs to have an operator confirm a text's goal, whatever it asks with.

The terminal prompt of ``heracles run --pred`` and the console's new-mission screen ask the
same question the same way: a :class:`Grounder` grounds a text (the scorer loaded, the
grounding template read and its calibration made once per scenario), :func:`offered_goals`
numbers what the operator chooses from with the heading :func:`set_heading` gives it, and
:func:`take` turns the operator's number into the goal and the log header's note of it. The
console's mission, a formula with a text for each atom, is put together by
:func:`written_mission` from the goals taken, as ``--formula`` and ``--pred`` put theirs.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

from core.conformal import Calibration
from core.errors import UserError
from core.goal_grounding.calibration import grounding_calibration
from core.goal_grounding.grounder import (
    GoalGrounding,
    GroundingTemplate,
    ground_text,
    load_grounding_template,
)
from core.goal_grounding.mission import grounded_mission, grounding_note
from core.llm.backend import ScoringBackend
from core.scenario.model import Goal, Mission, Scenario
from core.session import select_mission
from core.session_header import GroundingNote


@dataclass(frozen=True, slots=True)
class Grounder:
    """Grounds texts in one scenario with a loaded scorer, at one calibrated level."""

    scenario: Scenario
    scorer: ScoringBackend
    template: GroundingTemplate
    calibration: Calibration

    def ground(self, text: str) -> GoalGrounding:
        """``text``'s scores and prediction set; a :class:`~core.errors.UserError` with a
        sentence naming the word when the scenario cannot satisfy it."""
        return ground_text(self.scenario, text, self.scorer, self.template, self.calibration)


def prepare_grounder(
    scenario: Scenario,
    scorer: ScoringBackend,
    alpha: float,
    progress: Callable[[int, int], None] | None = None,
) -> Grounder:
    """Load the scorer and read (or make and cache, ``progress`` hearing (pairs scored, M))
    the scenario's grounding calibration at level 1 - ``alpha``: slow, for a worker."""
    scorer.load()
    template = load_grounding_template(scorer.templates)
    calibration = grounding_calibration(scenario, scorer, template, progress=progress)
    return Grounder(scenario, scorer, template, calibration.calibration(alpha))


@dataclass(frozen=True, slots=True)
class OfferedGoal:
    """One goal the operator may take, by its number (from 1)."""

    number: int
    sentence: str
    """The goal's canonical sentence."""
    score: float
    """The model's confidence that the text means this goal."""
    in_set: bool
    """False for the best-scored goals offered when the prediction set is empty."""


def offered_goals(grounding: GoalGrounding) -> tuple[OfferedGoal, ...]:
    """What the operator chooses from: the prediction set, or the best candidates when it is
    empty, numbered from 1, best first."""
    members = set(grounding.members)
    scores = grounding.scores
    return tuple(
        OfferedGoal(number, scores.candidates[i].sentence, scores.probabilities[i], i in members)
        for number, i in enumerate(grounding.offered, start=1)
    )


def set_heading(grounding: GoalGrounding) -> str:
    """What the prediction set is, in words, with its level: it heads the offered goals."""
    size = len(grounding.members)
    if size == 1:
        what = "one goal"
    elif size:
        what = f"{size} goals; the model is unsure which"
    else:
        what = "empty: no goal is confident enough; the best-scored candidates are"
    return f"grounding set at {1 - grounding.calibration.alpha:.0%} is {what}"


@dataclass(frozen=True, slots=True)
class Taken:
    """The goal taken for a predicate, with the header's note of it."""

    goal: Goal
    note: GroundingNote


def take(name: str, grounding: GoalGrounding, number: int, *, by_flag: bool = False) -> Taken:
    """The offered goal ``number`` (from 1) taken for predicate ``name``; ``by_flag``: by
    ``--yes``, not by the operator. A number outside the offer is a ValueError (a front end
    offers only what there is)."""
    offered = grounding.offered
    if not 1 <= number <= len(offered):
        raise ValueError(f"goal {number} is not offered; 1 to {len(offered)} are")
    chosen = grounding.scores.candidates[offered[number - 1]]
    return Taken(chosen.goal, grounding_note(name, grounding, chosen, confirmed_by_flag=by_flag))


WRITTEN_MISSION_ID = "console"
"""The id of a mission written in the console (its session log is named after it)."""


@dataclass(frozen=True, slots=True)
class WrittenMission:
    """A mission the operator wrote, every predicate with its goal, and the header's notes of
    the goals grounding found."""

    mission: Mission
    groundings: tuple[GroundingNote, ...]


def written_mission(
    scenario: Scenario, formula: str, texts: Mapping[str, str], taken: Mapping[str, Taken]
) -> WrittenMission:
    """The mission of ``formula`` whose atoms ``texts`` words (as ``--formula`` with a
    ``--pred`` for each atom): a text of the scenario's takes its goal, any other the goal
    ``taken`` for that text. A :class:`UserError` names an atom without a text, or whose text
    has no goal taken for it yet."""
    empty = [name for name, text in texts.items() if not text.strip()]
    if empty:
        raise UserError(
            f"{', '.join(empty)} has no text; write what the robot should do for it, e.g. "
            "'Deliver the apple to location A'."
        )
    mission = select_mission(scenario, WRITTEN_MISSION_ID, formula, texts)
    free = mission.operator_judged
    untaken = [n for n in free if n not in taken or taken[n].note.text != texts[n]]
    if untaken:
        raise UserError(
            f"{', '.join(untaken)} has no goal yet for its text; ground the text and take "
            "one of the goals offered, or write it anew."
        )
    goals = {name: taken[name].goal for name in free}
    notes = tuple(taken[name].note for name in free)
    return WrittenMission(grounded_mission(scenario, mission, {}, goals), notes)
