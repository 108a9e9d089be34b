"""The prompt l(t) of the LLM action planner, in the paper's parts A-E, from template files.

(A) the system description: the robot's skills and the LLM's objective; (B) the environment:
where every object initially is; (C) the task: the sub-task pi_next and the constraints from
Sigma_unsafe ("do not ..."), or, for the baselines, the whole mission in natural language;
(E) a worked example of the response structure; (D) the actions taken for this sub-task with
the perception feedback p(t) after each. Part D comes last so that a prompt only grows:
``build_prompt(..., steps + [step]) == build_prompt(..., steps) + step_text(len(steps) + 1,
step)``, which is l(t+k+1) = l(t+k) + s(t+k) + p(t+k) and lets a scoring session be extended
instead of re-encoded. The prompt ends with the next action's number (``"1."``), and
:func:`option_texts` starts every decision with a space, so options begin at a token
boundary. The texts live in ``core/llm/templates/``; the built string is exactly what is
scored and logged.
"""

from __future__ import annotations

import string
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from importlib import resources

from core.scenario.model import Scenario
from core.world.decisions import decisions
from core.world.symbolic import initial_state, where_is


@dataclass(frozen=True)
class TaskDescription:
    """Part C: what to accomplish and what to avoid, as natural-language sub-task texts."""

    task: str
    avoid: tuple[str, ...] = ()


@dataclass(frozen=True)
class Step:
    """A decision taken for the current sub-task and the perception text it produced."""

    decision: str
    perception: str = ""


@cache
def _template(name: str) -> str:
    return resources.files("core.llm").joinpath("templates", name).read_text()


def _skill_lines() -> dict[str, str]:
    lines = (line.split(":", 1) for line in _template("skills.txt").splitlines() if line)
    return {key.strip(): text.strip() for key, text in lines}


def system_part(scenario: Scenario) -> str:
    """Part A: the skills this scenario's robot has, and the objective."""
    described = _skill_lines()
    skills = "\n".join(f"- {described[skill.value]}" for skill in scenario.skills)
    return string.Template(_template("system.txt")).substitute(skills=skills).rstrip()


def environment_part(scenario: Scenario) -> str:
    """Part B: one sentence per object saying where it is at the start."""
    state = initial_state(scenario)
    return "\n".join(where_is(scenario, state, obj.id) for obj in scenario.objects)


def task_part(task: TaskDescription) -> str:
    """Part C: the task sentence and its constraints (``"none"`` without any)."""
    constraints = "; ".join(f"do not {text.rstrip('.')}" for text in task.avoid) or "none"
    filled = string.Template(_template("task.txt")).substitute(
        task=task.task.rstrip("."), constraints=constraints
    )
    return filled.rstrip()


def build_prompt(scenario: Scenario, task: TaskDescription, steps: Sequence[Step] = ()) -> str:
    """The whole prompt for the next decision after ``steps`` of this sub-task."""
    head = string.Template(_template("prompt.txt")).substitute(
        system=system_part(scenario),
        environment=environment_part(scenario),
        task=task_part(task),
        example=_template("example.txt").rstrip(),
    )
    prompt = head.rstrip()
    for number, step in enumerate(steps, start=1):
        prompt += step_text(number, step)
    return prompt


def step_text(number: int, step: Step) -> str:
    """What decision ``number`` of a sub-task appends: the action, its feedback, the next number.

    The text starts with a space, as the decision did when it was scored.
    """
    feedback = f"\n{step.perception.strip()}" if step.perception.strip() else ""
    return f" {step.decision.strip()}{feedback}\n{number + 1}."


def option_texts(scenario: Scenario) -> tuple[str, ...]:
    """The decision set S as scored after a prompt: each text with a leading space."""
    return tuple(f" {decision.text}" for decision in decisions(scenario))
