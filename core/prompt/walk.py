"""The prompts along a mission's ground-truth plan, as the planner would build them.

HERACLEs prompts sub-task by sub-task: one prompt per executed sub-task (pi_next and
Sigma_unsafe), each starting from the state the earlier sub-tasks left, its plan padded with
"remain idle" to T as the paper's runs go, or (``padded=False``) cut at its goal as runs that
finish at the goal go. The whole-mission baselines (KnowNo, SayCan) get one
prompt with the mission in English over the sub-tasks' plans back to back, without padding:
their runs go on to the next sub-task at once and stop when the DFA accepts, and
calibration must score the sequences runs make. After every decision but the last, the decision
and its perception feedback are appended, l(t+k+1) = l(t+k) + s(t+k) + p(t+k), so a scorer
extends one session per prompt. Calibration, the accuracy benchmark and the scoring benchmark
all score these prompts.
"""

from __future__ import annotations

from dataclasses import dataclass

from core.errors import UserError
from core.ltl.natural import to_english
from core.ltl.parser import parse
from core.prompt.builder import PromptBuilder
from core.prompt.style import PromptStyle
from core.scenario.model import Goal, Mission, Scenario
from core.truth.ground_truth import MissionTruth, mission_truth
from core.world.decisions import Decision
from core.world.state import SymbolicState, initial_state
from core.world.symbolic import attempt


@dataclass(frozen=True, slots=True)
class PromptedPlan:
    """A first prompt, the state it was built in, the decisions taken from it, and what each
    one appends.

    ``appended[k]`` follows ``plan[k]``; the last decision appends nothing, so there is one
    entry fewer than there are decisions.
    """

    prompt: str
    start: SymbolicState
    plan: tuple[Decision, ...]
    appended: tuple[str, ...]
    goal: Goal | None
    """The sub-task's goal, whose progress the feedback reports; None for the whole mission."""


def ground_truth_prompts(
    scenario: Scenario,
    mission: Mission,
    builder: PromptBuilder,
    *,
    method: PromptStyle = PromptStyle.SUBTASKS,
    truth: MissionTruth | None = None,
    padded: bool = True,
) -> tuple[PromptedPlan, ...]:
    """The prompts of the mission's ground-truth plan: one per sub-task, or one in all.

    ``padded`` keeps each HERACLEs sub-task's plan padded to T; without it the plan ends
    with the decision that completes the sub-task. The whole-mission plan is never padded.
    """
    truth = mission_truth(scenario, mission) if truth is None else truth
    if not truth.accepted:
        raise UserError(
            f"Mission {mission.id} has no ground-truth plan in scenario {scenario.name!r} "
            "(its sub-tasks cannot all be completed), so it cannot calibrate."
        )
    state = initial_state(scenario)
    if method == PromptStyle.MISSION:
        english = to_english(
            parse(mission.formula), {n: p.text for n, p in mission.predicates.items()}
        )
        plan = tuple(
            d for step in truth.steps if step.executed for d in step.executed[: step.truth.length]
        )
        prompted, _ = walk_plan(
            scenario, builder, builder.mission_prompt(state, english), plan, state, goal=None
        )
        return (prompted,)
    walked: list[PromptedPlan] = []
    for step in truth.steps:
        if step.executed:
            texts = [mission.predicates[a].text for a in sorted(step.truth.unsafe)]
            task = mission.predicates[step.truth.target]
            prompt = builder.subtask_prompt(state, task.text, texts)
            plan = step.executed if padded else step.executed[: step.truth.length]
            prompted, state = walk_plan(scenario, builder, prompt, plan, state, goal=task.goal)
            walked.append(prompted)
    return tuple(walked)


def walk_plan(
    scenario: Scenario,
    builder: PromptBuilder,
    prompt: str,
    plan: tuple[Decision, ...],
    state: SymbolicState,
    *,
    goal: Goal | None,
) -> tuple[PromptedPlan, SymbolicState]:
    """Carry the plan out from ``state`` as a world would (a decision whose preconditions fail
    is a no-op with the reason as its perception); the text each step appends, and the state
    after."""
    appended = []
    start = state
    for k, decision in enumerate(plan):
        outcome = attempt(scenario, state, decision)
        if k + 1 < len(plan):
            step = builder.step_text(
                k, decision, outcome.perception, state, outcome.state, goal=goal
            )
            appended.append(step)
        state = outcome.state
    return PromptedPlan(prompt, start, plan, tuple(appended), goal), state
