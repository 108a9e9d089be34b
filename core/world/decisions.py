"""The decision set S: every skill applied to every object or place it can apply to.

The order is stable (skills as the scenario lists them; within a skill, locations, objects
or containers in file order), because decisions are scored, shown and logged by position.
Each decision carries the text the LLM scores, e.g. "go to the fridge", "pick up the pen".
"""

from __future__ import annotations

from dataclasses import dataclass

from core.errors import UserError
from core.scenario.model import Scenario, Skill


@dataclass(frozen=True, slots=True)
class Decision:
    """One choice s in S: a skill, the id it applies to (if any), and its text."""

    skill: Skill
    argument: str | None
    text: str


def decisions(scenario: Scenario) -> tuple[Decision, ...]:
    """The scenario's decision set S, in its stable order."""
    found: list[Decision] = []
    for skill in scenario.skills:
        match skill:
            case Skill.GO_TO:
                found.extend(
                    Decision(skill, loc.id, f"go to {loc.name}") for loc in scenario.locations
                )
            case Skill.PICK_UP:
                found.extend(
                    Decision(skill, obj.id, f"pick up {obj.name}") for obj in scenario.objects
                )
            case Skill.PUT_DOWN:
                found.append(Decision(skill, None, "put down"))
            case Skill.OPEN:
                found.extend(Decision(skill, c.id, f"open {c.name}") for c in scenario.containers)
            case Skill.REMAIN_IDLE:
                found.append(Decision(skill, None, "remain idle"))
    return tuple(found)


def idle(scenario: Scenario) -> Decision:
    """The "remain idle" decision that pads plans to the horizon."""
    if Skill.REMAIN_IDLE not in scenario.skills:
        raise UserError(
            f"Scenario {scenario.name!r} has no remain_idle skill, which pads sub-task plans "
            "to the horizon; add it to skills."
        )
    return Decision(Skill.REMAIN_IDLE, None, "remain idle")


def by_text(scenario: Scenario, text: str) -> Decision:
    """The decision whose text is ``text`` (case and outer spaces ignored)."""
    wanted = text.strip().lower()
    for decision in decisions(scenario):
        if decision.text.lower() == wanted:
            return decision
    raise UserError(
        f"{text!r} is not a decision of scenario {scenario.name!r}; "
        "`heracles scenario decisions` lists them."
    )
