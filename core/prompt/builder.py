"""Prompts in the paper's five parts, built from template files.

(A) ``system.txt``: the robot's actions (the decision set S) and the objective;
(B) ``environment.txt``: where every object is at the start;
(E) ``example.txt``: worked examples of the response structure, in another room and in
    the form of a real sub-task (environment, constraint, status, perception lines);
(C) ``subtask.txt``: the sub-task pi_next and the Sigma_unsafe constraints, or, for the
    whole-mission baselines, ``mission.txt``: the mission in English;
(D) ``status.txt``: the robot's state now, then one line per step taken; with the optional
    ``progress.txt``, a step that changes which parts of the sub-task's goal hold also says
    what is left (:mod:`core.prompt.progress`).

The prompt ends where the next decision goes (``Step k:``), and each step appends the
decision, what the robot perceived and the next cue, so that l(t+k+1) = l(t+k) + s + p holds
textually and a scorer can extend its cache. Options are scored with a leading space.
Templates are read from files; their digest identifies them in calibration files.
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from string import Template

from core.errors import UserError
from core.prompt.progress import progress
from core.scenario.model import Goal, Scenario, Skill
from core.world.decisions import Decision
from core.world.state import Place, SymbolicState, initial_state
from core.world.symbolic import where_is

PARTS = ("system", "environment", "example", "subtask", "mission", "status")
OPTIONAL_PARTS = ("progress",)
"""Parts a template directory may leave out; a missing one is not in the digest, so the
templates written before it existed keep their digest."""


@dataclass(frozen=True, slots=True)
class PromptTemplates:
    """The template texts by part name, and a digest of all of them."""

    texts: Mapping[str, str]
    digest: str


def load_templates(directory: Path | None = None) -> PromptTemplates:
    """Read the templates from ``directory``, by default the ones shipped with the package."""
    root = resources.files("core.prompt") / "templates" if directory is None else directory
    texts: dict[str, str] = {}
    for part in (*PARTS, *OPTIONAL_PARTS):
        source = root / f"{part}.txt"
        if part in OPTIONAL_PARTS and not source.is_file():
            continue
        try:
            texts[part] = source.read_text(encoding="utf-8")
        except OSError:
            raise UserError(
                f"{source}: prompt template missing; a template directory needs the files "
                f"{', '.join(p + '.txt' for p in PARTS)}."
            ) from None
    return templates_of(texts)


def templates_of(texts: Mapping[str, str]) -> PromptTemplates:
    """The templates with these texts (one for each of :data:`PARTS`, and any of
    :data:`OPTIONAL_PARTS`), with their digest; other keys are left out of both."""
    kept = {part: texts[part] for part in (*PARTS, *OPTIONAL_PARTS) if part in texts}
    digest = hashlib.sha256(
        "".join(f"{part}\0{text}\0" for part, text in kept.items()).encode()
    ).hexdigest()
    return PromptTemplates(kept, digest)


def option_text(decision: Decision) -> str:
    """The continuation an option is scored as: its text after one space."""
    return " " + decision.text


class PromptBuilder:
    """Builds the prompts of one scenario and mission for the runner."""

    def __init__(
        self, scenario: Scenario, options: Sequence[Decision], templates: PromptTemplates
    ) -> None:
        self._scenario = scenario
        self._templates = templates
        actions = "\n".join(f"- {d.text}" for d in options)
        start = initial_state(scenario)
        objects = "\n".join(f"- {_initial_place(scenario, start, o.id)}" for o in scenario.objects)
        self._preamble = "\n".join(
            (
                self._fill("system", actions=actions),
                self._fill("environment", objects=objects),
                self._fill("example"),
            )
        )

    @property
    def digest(self) -> str:
        """The templates' digest."""
        return self._templates.digest

    def subtask_prompt(self, state: SymbolicState, task: str, forbidden: Sequence[str]) -> str:
        """l(t) at the start of a sub-task: its text, and the texts of Sigma_unsafe."""
        tasks = [_sentence(text) for text in forbidden]
        constraints = (
            "Forbidden until the task is done: " + "; ".join(tasks) + "."
            if tasks
            else "Nothing else is forbidden."
        )
        task = self._fill("subtask", task=_sentence(task), constraints=constraints)
        return f"{self._preamble}\n{task}{self._status(state)}"

    def mission_prompt(self, state: SymbolicState, mission: str) -> str:
        """l(t) for the whole-mission baselines: the mission in English instead of a sub-task."""
        return f"{self._preamble}\n{self._fill('mission', mission=mission)}{self._status(state)}"

    def step_text(
        self,
        k: int,
        decision: Decision,
        perception: str,
        before: SymbolicState,
        after: SymbolicState,
        *,
        goal: Goal | None,
    ) -> str:
        """What step ``k`` (0-based) appends: the decision, the feedback, the next cue.

        Besides the world's perception p(t), the feedback says where a picked-up or put-down
        object now is (part D's "current environment status") and, with a ``progress``
        template, what is left of the sub-task's ``goal`` (None for the whole mission).
        """
        feedback = [perception] if perception else []
        moved = after.holding if decision.skill is Skill.PICK_UP else before.holding
        if moved is not None and after.holding != before.holding:
            feedback.append(where_is(self._scenario, after, moved))
        left = None if goal is None else progress(self._scenario, goal, before, after)
        if left is not None and "progress" in self._templates.texts:
            feedback.append(self._fill("progress", progress=left).strip())
        lines = "".join(line + "\n" for line in feedback)
        return f"{option_text(decision)}\n{lines}Step {k + 2}:"

    def _status(self, state: SymbolicState) -> str:
        """Part D's state line: ``$status`` names the objects moved so far, ``$full_status``
        every object, marking those at the robot's place (for the adapter's templates)."""
        if state.robot is None:
            where = "The robot is at its start position"
        else:
            where = f"The robot is at {self._scenario.location(state.robot).name}"
        held = (
            f"holds {self._scenario.object(state.holding).name}"
            if state.holding is not None
            else "holds nothing"
        )
        robot = f"{where} and {held}."
        moved = [
            where_is(self._scenario, state, obj)
            for obj, place in state.places
            if place is not None and self._moved(obj, state)
        ]
        every = [
            self._with_robot(state, obj, place) for obj, place in state.places if place is not None
        ]
        beliefs = []
        for container in self._scenario.containers:
            belief = state.belief(container.id)
            if belief is not None:
                beliefs.append(f"{_capital(container.name)} is {belief.value}.")
        return self._fill(
            "status",
            status=" ".join([robot, *moved, *beliefs]),
            full_status=" ".join([robot, *every, *beliefs]),
        ).rstrip("\n")

    def _with_robot(self, state: SymbolicState, obj: str, place: Place) -> str:
        """Where ``obj`` is, and whether that is where the robot stands.

        The adapted model reads the place it must go to from this sentence; the mark lets
        the same lookup tell it that it is there already (docs/finetune.md)."""
        sentence = where_is(self._scenario, state, obj)
        if place.location != state.robot:
            return sentence
        mark = "with the robot" if place.container is None else "at the robot's place"
        return f"{sentence[:-1]}, {mark}."

    def _moved(self, obj: str, state: SymbolicState) -> bool:
        spec = self._scenario.object(obj)
        place = state.place_of(obj)
        return place is None or (place.location, place.container) != (spec.location, spec.inside)

    def _fill(self, part: str, **values: str) -> str:
        try:
            return Template(self._templates.texts[part]).substitute(values)
        except (KeyError, ValueError) as error:
            raise UserError(
                f"Prompt template {part}.txt uses a placeholder that is not available "
                f"({error}); it may use only {', '.join('$' + v for v in values) or 'none'}."
            ) from None


def _initial_place(scenario: Scenario, state: SymbolicState, obj: str) -> str:
    sentence = where_is(scenario, state, obj)
    place = state.place_of(obj)
    if place is not None and place.container is not None:
        name = scenario.container(place.container).name
        return f"{sentence[:-1]}; whether {name} is open is unknown."
    return sentence


def _sentence(text: str) -> str:
    return text.strip().rstrip(".")


def _capital(text: str) -> str:
    return text[:1].upper() + text[1:]
