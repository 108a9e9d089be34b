"""Scoring which candidate goal a text means, and the conformal prediction set of goals.

The prompt (``grounding.txt``: the room's objects, places and containers, then the text) is
followed by each candidate's canonical sentence, scored by the same option likelihood as
decisions (:data:`core.llm.backend.DEFAULT_MODE`); the softmax over the candidates is the
model's confidence g(goal | text). The prediction set is every candidate with
g >= 1 - q_bar (:func:`core.conformal.prediction_set`): one goal is proposed, several or none
are the operator's to choose from.

The template is the model's own ``grounding.txt`` when its template directory has one (a
model trained on grounding), else the shipped one; it is not one of the planning templates'
parts, so their digest, and every calibration and log made with them, is unchanged.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from string import Template

from core.conformal import Calibration, prediction_set
from core.errors import UserError
from core.goal_grounding.candidates import Candidate, candidates_of, same_goal
from core.llm.backend import DEFAULT_MODE, ScoringBackend
from core.scenario.model import Goal, Scenario

TEMPLATE_FILE = "grounding.txt"

OFFERED_WHEN_EMPTY = 8
"""How many of the best-scored candidates the operator is offered when none is confident
enough to be in the set."""


@dataclass(frozen=True, slots=True)
class GroundingTemplate:
    """The grounding prompt's template text and its digest."""

    text: str
    digest: str


def load_grounding_template(directory: Path | None = None) -> GroundingTemplate:
    """``grounding.txt`` of a model's template ``directory`` if it has one, else the
    shipped one."""
    own = None if directory is None else directory / TEMPLATE_FILE
    source = (
        own
        if own is not None and own.is_file()
        else resources.files("core.prompt") / "templates" / TEMPLATE_FILE
    )
    try:
        text = source.read_text(encoding="utf-8")
    except OSError as error:
        raise UserError(
            f"{source}: the grounding prompt template cannot be read ({error.strerror}); "
            "reinstall heracles, or give the model's template directory a readable "
            f"{TEMPLATE_FILE}."
        ) from None
    return GroundingTemplate(text, hashlib.sha256(f"grounding\0{text}\0".encode()).hexdigest())


def grounding_prompt(scenario: Scenario, text: str, template: GroundingTemplate) -> str:
    """The prompt a text's candidates are scored after."""
    values = {
        "objects": ", ".join(o.name for o in scenario.objects) or "none",
        "places": ", ".join(loc.name for loc in scenario.locations),
        "containers": ", ".join(c.name for c in scenario.containers) or "none",
        "text": " ".join(text.split()),
    }
    try:
        return Template(template.text).substitute(values)
    except (KeyError, ValueError) as error:
        raise UserError(
            f"The grounding prompt template uses a placeholder that is not available "
            f"({error}); it may use only {', '.join('$' + v for v in values)}."
        ) from None


@dataclass(frozen=True, slots=True)
class TextScores:
    """A text's candidate goals and the model's confidence in each."""

    text: str
    candidates: tuple[Candidate, ...]
    probabilities: tuple[float, ...]

    @property
    def top(self) -> int:
        """The index of the best-scored candidate, the first on ties."""
        p = self.probabilities
        return max(range(len(p)), key=lambda i: (p[i], -i))

    def best_is(self, goal: Goal) -> bool:
        """Whether the best-scored candidate is ``goal`` (a group's deliveries in any order)."""
        return same_goal(self.candidates[self.top].goal, goal)

    def probability_of(self, goal: Goal) -> float:
        """The model's confidence in ``goal``; 0 when it is not a candidate of the text."""
        return next(
            (
                p
                for c, p in zip(self.candidates, self.probabilities, strict=True)
                if same_goal(c.goal, goal)
            ),
            0.0,
        )


def score_text(
    scenario: Scenario, text: str, scorer: ScoringBackend, template: GroundingTemplate
) -> TextScores:
    """The candidates of ``text`` and their confidences; a :class:`UserError` for a text that
    names something the scenario lacks, or nothing of it (the scorer must be loaded)."""
    found = candidates_of(scenario, text)
    if len(found) == 1:
        return TextScores(text, found, (1.0,))
    prompt = grounding_prompt(scenario, text, template)
    score = scorer.score(prompt, [" " + c.sentence for c in found], DEFAULT_MODE)
    return TextScores(text, found, score.probabilities)


@dataclass(frozen=True, slots=True)
class GoalGrounding:
    """A text's scores and its prediction set of goals at the calibration's level."""

    scores: TextScores
    calibration: Calibration
    members: tuple[int, ...]
    """Indices of the candidates in the set, best first."""

    @property
    def proposed(self) -> Candidate | None:
        """The set's goal when it holds exactly one."""
        if len(self.members) != 1:
            return None
        return self.scores.candidates[self.members[0]]

    def holds(self, goal: Goal) -> bool:
        """Whether the set holds ``goal`` (a group's deliveries in any order)."""
        return any(same_goal(self.scores.candidates[i].goal, goal) for i in self.members)

    @property
    def offered(self) -> tuple[int, ...]:
        """What the operator chooses from: the set, or the best candidates when it is empty."""
        if self.members:
            return self.members
        p = self.scores.probabilities
        ranked = sorted(range(len(p)), key=lambda i: (-p[i], i))
        return tuple(ranked[:OFFERED_WHEN_EMPTY])


def ground_text(
    scenario: Scenario,
    text: str,
    scorer: ScoringBackend,
    template: GroundingTemplate,
    calibration: Calibration,
) -> GoalGrounding:
    """``text`` grounded in ``scenario``: its scores and prediction set."""
    scores = score_text(scenario, text, scorer, template)
    return GoalGrounding(scores, calibration, prediction_set(scores.probabilities, calibration))
